// primshade._primshade: the compiled half of `import primshade` (docs/python.md).
//
// Bindings over the public C++ API only: style files (core's parser and writer, so that
// Python reports exactly the errors a file would), G-buffers (image), the CPU engine
// (cpu::shade), meshes (geometry) and the headless renderer (render::SceneRenderer).
// Styles cross as JSON text: the Python Style object keeps the canonical JSON of
// serializeStyle and every edit is checked by parseStyle. The pure-Python package
// (python/primshade) builds the user-facing API on these functions.
//
// Threads: shade and render release the GIL. A GBuffer is read-locked while it is shaded
// and write-locked while it is changed; a Renderer is used by one thread at a time.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "primshade/render/render.hpp"
#include "python/src/arrays.hpp"

namespace primshade::python {

namespace {

namespace fs = std::filesystem;
using namespace pybind11::literals;

constexpr std::string_view kBuiltin = "builtin:";

// ---- styles ----------------------------------------------------------------------------

std::string presetNames() {
    std::string names;
    for (const auto& n : presetStyleNames()) {
        names += (names.empty() ? "" : ", ") + n;
    }
    return names;
}

// A style file, or builtin:<preset> as on the command line.
Style loadStyleArg(const std::string& arg) {
    if (arg.starts_with(kBuiltin)) {
        const std::string name = arg.substr(kBuiltin.size());
        const auto json = presetStyleJson(name);
        if (!json) {
            throw Error("unknown preset \"" + name + "\" (presets: " + presetNames() + ")");
        }
        return parseStyle(*json, arg);
    }
    return loadStyle(arg);
}

// ---- G-buffers ---------------------------------------------------------------------------

// A GBuffer shared with Python: read-locked while shaded (without the GIL), write-locked
// while a plane or attribute changes.
struct GBufferHandle {
    GBuffer g;
    mutable std::shared_mutex mutex;
};
using GBufferPtr = std::shared_ptr<GBufferHandle>;

class WriteLock {
public:
    explicit WriteLock(const GBufferHandle& h) {
        py::gil_scoped_release release;  // a shade() in progress may hold the read lock
        lock_ = std::unique_lock(h.mutex);
    }

private:
    std::unique_lock<std::shared_mutex> lock_;
};

void checkSize(int width, int height) {
    if (width < 1 || height < 1 || width > limits::kMaxImageSide || height > limits::kMaxImageSide ||
        static_cast<std::int64_t>(width) * height > limits::kMaxImagePixels) {
        throw py::value_error("size " + std::to_string(width) + "x" + std::to_string(height) +
                              ": each side must be 1 to " + std::to_string(limits::kMaxImageSide) +
                              " and the image at most " + std::to_string(limits::kMaxImagePixels) + " pixels");
    }
}

std::optional<Mat4d> toMatrix(const py::object& value, const char* what) {
    if (value.is_none()) {
        return std::nullopt;
    }
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
        throw py::value_error(std::string(what) + ": expected a 4x4 matrix (row vectors, p' = p M) or None");
    }
    Mat4d m{};
    for (std::size_t r = 0; r < 4; ++r) {
        for (std::size_t c = 0; c < 4; ++c) {
            m[r][c] = a.at(static_cast<py::ssize_t>(r), static_cast<py::ssize_t>(c));
            if (!std::isfinite(m[r][c])) {
                throw py::value_error(std::string(what) + ": matrix entries must be finite");
            }
        }
    }
    return m;
}

py::object fromMatrix(const std::optional<Mat4d>& m) {
    if (!m) {
        return py::none();
    }
    py::array_t<double> a({py::ssize_t{4}, py::ssize_t{4}});
    auto v = a.mutable_unchecked<2>();
    for (py::ssize_t r = 0; r < 4; ++r) {
        for (py::ssize_t c = 0; c < 4; ++c) {
            v(r, c) = (*m)[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
        }
    }
    return a;
}

std::optional<Projection> toProjection(const py::object& value) {
    if (value.is_none()) {
        return std::nullopt;
    }
    const auto s = value.cast<std::string>();
    if (s == "perspective") {
        return Projection::Perspective;
    }
    if (s == "orthographic") {
        return Projection::Orthographic;
    }
    throw py::value_error("projection: \"" + s + "\" is not one of perspective, orthographic (or None)");
}

py::object fromProjection(const std::optional<Projection>& p) {
    if (!p) {
        return py::none();
    }
    return py::str(*p == Projection::Perspective ? "perspective" : "orthographic");
}

std::optional<std::array<double, 2>> toDepthRange(const py::object& value) {
    if (value.is_none()) {
        return std::nullopt;
    }
    const auto v = value.cast<std::vector<double>>();
    if (v.size() != 2 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !(v[0] >= 0 && v[0] < v[1])) {
        throw py::value_error("depth_range: expected (near, far) with 0 <= near < far, or None");
    }
    return std::array<double, 2>{v[0], v[1]};
}

enum class Vec3Plane { Normal, Position, Tangent };

// Replaces planes under the write lock; with `check`, validates the result (as readGBuffer
// checks a file) and restores the old planes when it fails.
template <typename Apply>
void changePlanes(GBufferHandle& h, bool check, std::vector<std::vector<float>*> planes, Apply&& apply) {
    const WriteLock lock(h);
    std::vector<std::vector<float>> old;
    if (check) {
        for (auto* p : planes) {
            old.push_back(*p);
        }
    }
    apply();
    if (check) {
        try {
            py::gil_scoped_release release;
            validateGBuffer(h.g, "GBuffer");
        } catch (const Error&) {
            for (std::size_t i = 0; i < planes.size(); ++i) {
                *planes[i] = std::move(old[i]);
            }
            throw;
        }
    }
}

void setVector(GBufferHandle& h, Vec3Plane which, const py::object& value, bool check = true) {
    GBuffer& g = h.g;
    auto planes = which == Vec3Plane::Normal     ? std::array{&g.nx, &g.ny, &g.nz}
                  : which == Vec3Plane::Position ? std::array{&g.px, &g.py, &g.pz}
                                                 : std::array{&g.tx, &g.ty, &g.tz};
    const char* what = which == Vec3Plane::Normal ? "normal" : which == Vec3Plane::Position ? "position" : "tangent";
    if (value.is_none()) {
        if (which == Vec3Plane::Normal) {
            throw py::value_error("normal is required");
        }
        changePlanes(h, check, {planes[0], planes[1], planes[2]}, [&] {
            for (auto* p : planes) {
                p->clear();
            }
        });
        return;
    }
    const auto array = FloatArray::ensure(value);
    if (!array) {
        throw py::type_error(std::string(what) + ": expected an array of shape (H, W, 3)");
    }
    std::vector<float> x, y, z;
    splitPlanes(array, g.width, g.height, what, x, y, z);
    changePlanes(h, check, {planes[0], planes[1], planes[2]}, [&] {
        *planes[0] = std::move(x);
        *planes[1] = std::move(y);
        *planes[2] = std::move(z);
    });
}

void setScalar(GBufferHandle& h, bool curvature, const py::object& value, bool check = true) {
    const char* what = curvature ? "curvature" : "coverage";
    std::vector<float>& plane = curvature ? h.g.k : h.g.a;
    if (value.is_none()) {
        changePlanes(h, check, {&plane}, [&] { plane.clear(); });
        return;
    }
    const auto array = FloatArray::ensure(value);
    if (!array) {
        throw py::type_error(std::string(what) + ": expected an array of shape (H, W)");
    }
    std::vector<float> v;
    copyPlane(array, h.g.width, h.g.height, what, v);
    changePlanes(h, check, {&plane}, [&] { plane = std::move(v); });
}

py::object getVector(const GBufferHandle& h, Vec3Plane which) {
    const std::shared_lock lock(h.mutex);
    const GBuffer& g = h.g;
    switch (which) {
        case Vec3Plane::Normal: return interleave(g.nx, g.ny, g.nz, g.width, g.height);
        case Vec3Plane::Position:
            return g.hasPosition() ? py::object(interleave(g.px, g.py, g.pz, g.width, g.height)) : py::none();
        case Vec3Plane::Tangent:
            return g.hasTangent() ? py::object(interleave(g.tx, g.ty, g.tz, g.width, g.height)) : py::none();
    }
    return py::none();
}

py::object getScalar(const GBufferHandle& h, bool curvature) {
    const std::shared_lock lock(h.mutex);
    const std::vector<float>& plane = curvature ? h.g.k : h.g.a;
    if (plane.empty()) {
        return py::none();
    }
    std::vector<float> copy = plane;
    return toArray(std::move(copy), h.g.width, h.g.height);
}

GBufferPtr makeGBuffer(const py::object& normal, const py::object& position, const py::object& tangent,
                       const py::object& curvature, const py::object& coverage, const py::object& worldToCamera,
                       const py::object& objectToWorld, const py::object& projection, const py::object& depthRange) {
    const auto n = FloatArray::ensure(normal);
    if (!n || n.ndim() != 3 || n.shape(2) != 3) {
        throw py::value_error("normal: expected an array of shape (H, W, 3)" +
                              (n ? ", got " + shapeText(n) : std::string()));
    }
    if (n.shape(0) > limits::kMaxImageSide || n.shape(1) > limits::kMaxImageSide) {
        checkSize(limits::kMaxImageSide + 1, 1);
    }
    auto h = std::make_shared<GBufferHandle>();
    h->g.width = static_cast<int>(n.shape(1));
    h->g.height = static_cast<int>(n.shape(0));
    checkSize(h->g.width, h->g.height);
    setVector(*h, Vec3Plane::Normal, n, false);
    setVector(*h, Vec3Plane::Position, position, false);
    setVector(*h, Vec3Plane::Tangent, tangent, false);
    setScalar(*h, true, curvature, false);
    setScalar(*h, false, coverage, false);
    h->g.worldToCamera = toMatrix(worldToCamera, "world_to_camera");
    h->g.objectToWorld = toMatrix(objectToWorld, "object_to_world");
    h->g.projection = toProjection(projection);
    h->g.depthRange = toDepthRange(depthRange);
    {
        py::gil_scoped_release release;
        validateGBuffer(h->g, "GBuffer");
    }
    return h;
}

// ---- shading -----------------------------------------------------------------------------

enum class Encoding { Linear, Display, Blend };

Encoding toEncoding(const std::string& s) {
    if (s == "linear") {
        return Encoding::Linear;
    }
    if (s == "display") {
        return Encoding::Display;
    }
    if (s == "blend") {
        return Encoding::Blend;
    }
    throw py::value_error("encoding: \"" + s + "\" is not one of linear, display, blend");
}

// RGBA in the requested encoding (display: RGB + alpha 1 over an opaque background).
ImageF encode(cpu::ShadedImage& shaded, const FrameUniforms& frame, Encoding encoding) {
    switch (encoding) {
        case Encoding::Linear: return cpu::encodeLinear(shaded, frame, 4);
        case Encoding::Display: {
            ImageF d = cpu::encodeDisplay(shaded, frame);
            if (d.channels == 4) {
                return d;
            }
            ImageF rgba(d.width, d.height, 4);
            const std::size_t n = static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height);
            for (std::size_t i = 0; i < n; ++i) {
                rgba.data[4 * i] = d.data[3 * i];
                rgba.data[4 * i + 1] = d.data[3 * i + 1];
                rgba.data[4 * i + 2] = d.data[3 * i + 2];
                rgba.data[4 * i + 3] = 1.0f;
            }
            return rgba;
        }
        case Encoding::Blend: return std::move(shaded.color);
    }
    return {};
}

// What shade and render hand to Python: the image, whether the background is transparent,
// u and I per enabled layer and their indices in Style::layers.
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// `color` is the encoded image (encode, run without the GIL); the AOVs move out of `shaded`.
py::dict shadedResult(ImageF&& color, cpu::ShadedImage&& shaded, const FrameUniforms& frame) {
    py::dict out;
    out["image"] = toArray(std::move(color));
    out["transparent"] = frame.transparent != 0;
    py::list u, intensity, layers;
    for (std::size_t i = 0; i < shaded.u.size(); ++i) {
        u.append(toArray(std::move(shaded.u[i])));
        intensity.append(toArray(std::move(shaded.intensity[i])));
    }
    for (const LayerUniforms& l : frame.layers) {
        layers.append(l.sourceIndex);
    }
    out["u"] = u;
    out["intensity"] = intensity;
    out["layers"] = layers;
    return out;
}

void checkTime(double time) {
    if (!std::isfinite(time)) {
        throw py::value_error("time must be a finite number of seconds");
    }
}

py::dict shadeGBuffer(const GBufferPtr& gbuffer, const std::string& styleJson, double time, bool aovs, int threads,
                      bool smooth, bool reference, const std::string& encodingName) {
    checkTime(time);
    if (threads < 0 || threads > 1024) {
        throw py::value_error("threads must be 0 (every core) to 1024");
    }
    const Encoding encoding = toEncoding(encodingName);
    cpu::ShadedImage shaded;
    FrameUniforms frame;
    ImageF color;
    double frameMs = 0, shadeMs = 0, encodeMs = 0;
    {
        py::gil_scoped_release release;
        auto t = Clock::now();
        const Style style = parseStyle(styleJson);
        const std::shared_lock lock(gbuffer->mutex);
        frame = resolveFrame(style, cpu::frameContextFor(gbuffer->g, time));
        cpu::checkShadeable(gbuffer->g, frame);
        frameMs = msSince(t);
        t = Clock::now();
        cpu::ShadeOptions options;
        options.aovs = aovs;
        options.threads = threads;
        options.smooth = smooth;
        shaded = reference ? cpu::shadeReference(gbuffer->g, frame, options) : cpu::shade(gbuffer->g, frame, options);
        shadeMs = msSince(t);
        t = Clock::now();
        color = encode(shaded, frame, encoding);
        encodeMs = msSince(t);
    }
    py::dict out = shadedResult(std::move(color), std::move(shaded), frame);
    // Where the call's time went, measured here in C++: parseStyle + resolveFrame, cpu::shade
    // itself, the encoding.
    out["timings"] = py::dict("frame_ms"_a = frameMs, "shade_ms"_a = shadeMs, "encode_ms"_a = encodeMs);
    return out;
}

// ---- meshes and rendering ------------------------------------------------------------------

using MeshPtr = std::shared_ptr<Mesh>;

MeshPtr meshFromArrays(const py::object& positions, const py::object& indices, const py::object& normals) {
    const auto p = FloatArray::ensure(positions);
    if (!p || p.ndim() != 2 || p.shape(1) != 3) {
        throw py::value_error("positions: expected an array of shape (N, 3)");
    }
    const auto i = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(indices);
    if (!i || i.ndim() != 2 || i.shape(1) != 3) {
        throw py::value_error("triangles: expected an integer array of shape (M, 3)");
    }
    auto mesh = std::make_shared<Mesh>();
    mesh->positions.assign(p.data(), p.data() + p.size());
    const auto vertices = static_cast<std::int64_t>(p.shape(0));
    mesh->indices.reserve(static_cast<std::size_t>(i.size()));
    for (py::ssize_t k = 0; k < i.size(); ++k) {
        const std::int64_t v = i.data()[k];
        if (v < 0 || v >= vertices) {
            throw Error("mesh: triangle index " + std::to_string(v) + " is outside [0, " + std::to_string(vertices) +
                        ")");
        }
        mesh->indices.push_back(static_cast<std::uint32_t>(v));
    }
    if (!normals.is_none()) {
        const auto n = FloatArray::ensure(normals);
        if (!n || n.ndim() != 2 || n.shape(0) != p.shape(0) || n.shape(1) != 3) {
            throw py::value_error("normals: expected an array of shape (N, 3) like positions");
        }
        mesh->normals.assign(n.data(), n.data() + n.size());
    }
    validateMesh(*mesh, "mesh");
    {
        py::gil_scoped_release release;
        prepareMesh(*mesh);
    }
    return mesh;
}

MeshPtr loadMeshes(const std::vector<fs::path>& paths) {
    if (paths.empty()) {
        throw py::value_error("load: give at least one mesh file");
    }
    py::gil_scoped_release release;
    auto scene = std::make_shared<Mesh>(importMesh(paths.front()));
    for (std::size_t i = 1; i < paths.size(); ++i) {
        appendMesh(*scene, importMesh(paths[i]));
    }
    return scene;
}

// A copy of a per-vertex attribute as rows of `width` values.
py::array_t<float> vertexArray(const std::vector<float>& v, py::ssize_t width) {
    py::array_t<float> a({static_cast<py::ssize_t>(v.size()) / width, width});
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

// One headless GL context and renderer; one thread at a time (the mutex), without the GIL.
class PyRenderer {
public:
    PyRenderer() {
        py::gil_scoped_release release;
        renderer_ = std::make_unique<SceneRenderer>();
    }

    py::dict render(const MeshPtr& mesh, const std::string& styleJson, int width, int height,
                    const std::vector<double>& camera, double fov, bool ortho, const std::string& up,
                    const std::string& shading, int samples, bool smooth, double time, double lightTurn, bool aovs,
                    bool keepGBuffer, const std::string& encodingName) {
        checkTime(time);
        if (!std::isfinite(lightTurn)) {
            throw py::value_error("light_turn must be a finite number of degrees");
        }
        checkSize(width, height);
        RenderSettings s;
        s.width = width;
        s.height = height;
        if (camera.size() < 2 || camera.size() > 3 || !std::isfinite(camera[0]) || !std::isfinite(camera[1])) {
            throw py::value_error("camera: expected (azimuth, elevation) or (azimuth, elevation, distance)");
        }
        if (camera[1] < -90 || camera[1] > 90) {
            throw py::value_error("camera: elevation " + std::to_string(camera[1]) + " is outside [-90, 90]");
        }
        s.camera.azimuthDeg = camera[0];
        s.camera.elevationDeg = camera[1];
        if (camera.size() == 3 && !std::isnan(camera[2])) {
            if (!(camera[2] > 1.0) || !std::isfinite(camera[2])) {
                throw py::value_error("camera: distance must be more than 1 radius (outside the scene), or None");
            }
            s.camera.distanceRadii = camera[2];
        }
        if (!(fov > 0 && fov < 180)) {
            throw py::value_error("fov must be in (0, 180) degrees");
        }
        s.camera.fovYDeg = fov;
        s.camera.orthographic = ortho;
        if (up != "y" && up != "z") {
            throw py::value_error("up: \"" + up + "\" is not one of y, z");
        }
        s.up = up == "z" ? UpAxis::Z : UpAxis::Y;
        if (shading != "gl" && shading != "cpu" && shading != "auto") {
            throw py::value_error("shading: \"" + shading + "\" is not one of gl, cpu, auto");
        }
        s.shading = shading == "gl"    ? ShadingBackend::Gl
                    : shading == "cpu" ? ShadingBackend::Cpu
                                       : ShadingBackend::Auto;
        const int k = supersamplingGrid(samples);
        if (static_cast<std::int64_t>(width) * k * height * k > limits::kMaxImagePixels) {
            throw py::value_error("size with samples " + std::to_string(samples) + " exceeds the limit of " +
                                  std::to_string(limits::kMaxImagePixels) + " pixels");
        }
        s.samples = samples;
        s.smooth = smooth;
        s.time = time;
        s.lightTurnDeg = lightTurn;
        s.aovs = aovs;
        s.keepGBuffer = keepGBuffer;
        const Encoding encoding = toEncoding(encodingName);
        const Style style = parseStyle(styleJson);

        RenderResult result;
        ImageF color;
        {
            py::gil_scoped_release release;
            const std::lock_guard lock(mutex_);
            if (mesh != mesh_) {
                renderer_->setMesh(*mesh);
                mesh_ = mesh;
            }
            result = renderer_->render(style, s);
            color = encode(result.image, result.frame, encoding);
        }
        py::dict out = shadedResult(std::move(color), std::move(result.image), result.frame);
        if (result.gbuffer) {
            auto h = std::make_shared<GBufferHandle>();
            h->g = std::move(*result.gbuffer);
            out["gbuffer"] = h;
        } else {
            out["gbuffer"] = py::none();
        }
        out["backend"] = result.backend;
        out["timings"] =
            py::dict("gbuffer_ms"_a = result.timings.gbufferMs, "shade_ms"_a = result.timings.shadeMs,
                     "shade_compile_ms"_a = result.timings.shadeCompileMs, "readback_ms"_a = result.timings.readbackMs,
                     "resolve_ms"_a = result.timings.resolveMs);
        return out;
    }

    std::string rendererName() const { return renderer_->rendererName(); }
    bool isSoftware() const { return renderer_->isSoftware(); }

private:
    std::unique_ptr<SceneRenderer> renderer_;
    MeshPtr mesh_;  // the mesh uploaded last
    std::mutex mutex_;
};

// ---- images --------------------------------------------------------------------------------

// Writes an H x W x C float array: .png (display values, 8-bit), .exr or .pfm (linear
// values; PFM keeps RGB), atomically (OutputSet).
void writeImage(const fs::path& path, const FloatArray& array) {
    if (array.ndim() != 3 || (array.shape(2) != 3 && array.shape(2) != 4 && array.shape(2) != 1)) {
        throw py::value_error("write_image: expected an array of shape (H, W, 1|3|4), got " + shapeText(array));
    }
    ImageF image(static_cast<int>(array.shape(1)), static_cast<int>(array.shape(0)), static_cast<int>(array.shape(2)));
    checkSize(image.width, image.height);
    std::copy(array.data(), array.data() + array.size(), image.data.begin());
    std::string ext = path.extension().string();
    for (char& c : ext) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    py::gil_scoped_release release;
    OutputSet outputs;
    if (ext == ".png") {
        writePng(outputs.add(path), image);
    } else if (ext == ".exr") {
        writeExr(outputs.add(path), image);
    } else if (ext == ".pfm") {
        if (image.channels == 4) {
            ImageF rgb(image.width, image.height, 3);
            for (std::size_t i = 0; i < rgb.data.size() / 3; ++i) {
                for (std::size_t c = 0; c < 3; ++c) {
                    rgb.data[3 * i + c] = image.data[4 * i + c];
                }
            }
            image = std::move(rgb);
        }
        writePfm(outputs.add(path), image);
    } else {
        throw Error(path.string() + ": unknown image extension \"" + path.extension().string() +
                    "\" (use .png, .exr or .pfm)");
    }
    outputs.commit();
}

}  // namespace

}  // namespace primshade::python

PYBIND11_MODULE(_primshade, m) {
    namespace py = pybind11;
    namespace fs = std::filesystem;
    using namespace primshade;
    using namespace primshade::python;

    m.doc() = "primshade's compiled core; use the `primshade` package (docs/python.md).";
    m.attr("__version__") = PRIMSHADE_VERSION;

    // primshade.Error (every error the library reports) and StyleError (a style with
    // problems: .errors lists them, each "json.path: message"; .file names the source).
    static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
    static py::exception<StyleError> styleError(m, "StyleError", error.ptr());
    // pybind11 takes a plain function pointer void(std::exception_ptr): the by-value parameter is its signature.
    py::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
        try {
            if (p) {
                std::rethrow_exception(p);
            }
        } catch (const StyleError& e) {
            py::object exc = py::reinterpret_borrow<py::object>(styleError.ptr())(e.what());
            exc.attr("errors") = py::cast(e.errors());
            exc.attr("file") = py::str(e.file());
            PyErr_SetObject(styleError.ptr(), exc.ptr());
        } catch (const Error& e) {
            PyErr_SetString(error.ptr(), e.what());
        }
    });

    // Styles as canonical JSON text (serializeStyle: every key, defaults included).
    m.def(
        "canonical_style",
        [](const std::string& text, const std::string& source) { return serializeStyle(parseStyle(text, source)); },
        "text"_a, "source"_a = "<style>", "parseStyle then serializeStyle; raises StyleError as a file would.");
    m.def(
        "load_style", [](const std::string& path) { return serializeStyle(loadStyleArg(path)); }, "path"_a,
        "A style file or builtin:<preset>, as canonical JSON.");
    m.def(
        "save_style", [](const std::string& text, const fs::path& path) { saveStyle(parseStyle(text), path); },
        "text"_a, "path"_a, "Writes the style atomically (temporary file + rename).");
    m.def("preset_names", &presetStyleNames, "The built-in preset names, sorted.");
    py::tuple paramKeys(kLayerParamCount);  // the layer keys that are params (layer_schema.hpp)
    for (std::size_t i = 0; i < kLayerParamCount; ++i) {
        paramKeys[i] = kLayerParams[i].key;
    }
    m.attr("layer_param_keys") = paramKeys;

    py::class_<GBufferHandle, GBufferPtr>(m, "GBuffer",
                                          R"(A G-buffer (SPEC §7): what shade consumes and render(gbuffer=True) returns.

GBuffer(normal, position=None, tangent=None, curvature=None, coverage=None, *,
        world_to_camera=None, object_to_world=None, projection=None, depth_range=None)

View space (camera at the origin looking down -Z, +Y up), row 0 at the top. normal
H x W x 3 (required; any length > 0; |N| = 0 is background), position H x W x 3 (scene
units; absent: orthographic), tangent H x W x 3 (any length; 0 = unknown), curvature H x W
(kappa, normalised), coverage H x W in [0, 1] (absent: 1 where |N| > 0.5). Header:
world_to_camera and object_to_world 4 x 4 row-vector matrices (p' = p M), projection
"perspective" | "orthographic", depth_range (near, far). Arrays of any float dtype and
layout are copied into the engine's float32 planes once; the values are checked as
`primshade shade` checks a file (Error naming the pixel). Properties return copies: assign
to change a plane (checked again; a rejected plane leaves the G-buffer unchanged).)")
        .def(py::init(&makeGBuffer), "normal"_a, "position"_a = py::none(), "tangent"_a = py::none(),
             "curvature"_a = py::none(), "coverage"_a = py::none(), "world_to_camera"_a = py::none(),
             "object_to_world"_a = py::none(), "projection"_a = py::none(), "depth_range"_a = py::none())
        .def_property_readonly("width", [](const GBufferHandle& h) { return h.g.width; })
        .def_property_readonly("height", [](const GBufferHandle& h) { return h.g.height; })
        .def_property(
            "normal", [](const GBufferHandle& h) { return getVector(h, Vec3Plane::Normal); },
            [](GBufferHandle& h, const py::object& v) { setVector(h, Vec3Plane::Normal, v); })
        .def_property(
            "position", [](const GBufferHandle& h) { return getVector(h, Vec3Plane::Position); },
            [](GBufferHandle& h, const py::object& v) { setVector(h, Vec3Plane::Position, v); })
        .def_property(
            "tangent", [](const GBufferHandle& h) { return getVector(h, Vec3Plane::Tangent); },
            [](GBufferHandle& h, const py::object& v) { setVector(h, Vec3Plane::Tangent, v); })
        .def_property(
            "curvature", [](const GBufferHandle& h) { return getScalar(h, true); },
            [](GBufferHandle& h, const py::object& v) { setScalar(h, true, v); })
        .def_property(
            "coverage", [](const GBufferHandle& h) { return getScalar(h, false); },
            [](GBufferHandle& h, const py::object& v) { setScalar(h, false, v); })
        .def_property(
            "world_to_camera", [](const GBufferHandle& h) { return fromMatrix(h.g.worldToCamera); },
            [](GBufferHandle& h, const py::object& v) {
                auto mat = toMatrix(v, "world_to_camera");
                const WriteLock lock(h);
                h.g.worldToCamera = mat;
            })
        .def_property(
            "object_to_world", [](const GBufferHandle& h) { return fromMatrix(h.g.objectToWorld); },
            [](GBufferHandle& h, const py::object& v) {
                auto mat = toMatrix(v, "object_to_world");
                const WriteLock lock(h);
                h.g.objectToWorld = mat;
            })
        .def_property(
            "projection", [](const GBufferHandle& h) { return fromProjection(h.g.projection); },
            [](GBufferHandle& h, const py::object& v) {
                auto p = toProjection(v);
                const WriteLock lock(h);
                h.g.projection = p;
            })
        .def_property(
            "depth_range",
            [](const GBufferHandle& h) -> py::object {
                if (!h.g.depthRange) {
                    return py::none();
                }
                return py::make_tuple((*h.g.depthRange)[0], (*h.g.depthRange)[1]);
            },
            [](GBufferHandle& h, const py::object& v) {
                auto d = toDepthRange(v);
                const WriteLock lock(h);
                h.g.depthRange = d;
            })
        .def(
            "validate",
            [](const GBufferHandle& h, const std::string& name) {
                py::gil_scoped_release release;
                const std::shared_lock lock(h.mutex);
                validateGBuffer(h.g, name);
            },
            "name"_a = "gbuffer",
            "Checks the G-buffer as readGBuffer checks a file; raises Error naming `name` and the pixel.")
        .def(
            "write_exr",
            [](const GBufferHandle& h, const fs::path& path) {
                py::gil_scoped_release release;
                const std::shared_lock lock(h.mutex);
                OutputSet outputs;
                writeGBufferExr(outputs.add(path), h.g);
                outputs.commit();
            },
            "path"_a, "Writes an OpenEXR G-buffer (FLOAT channels, the header attributes), atomically.")
        .def(
            "write_pfm",
            [](const GBufferHandle& h, const fs::path& folder) {
                py::gil_scoped_release release;
                const std::shared_lock lock(h.mutex);
                writeGBufferPfm(folder, h.g);
            },
            "folder"_a, "Writes a folder of PFM files (normal.pfm, ...; no header attributes).")
        .def(
            "copy",
            [](const GBufferHandle& h) {
                auto c = std::make_shared<GBufferHandle>();
                const std::shared_lock lock(h.mutex);
                c->g = h.g;
                return c;
            },
            "An independent copy.");

    m.def(
        "read_gbuffer",
        [](const fs::path& path) {
            auto h = std::make_shared<GBufferHandle>();
            py::gil_scoped_release release;
            h->g = readGBuffer(path);
            return h;
        },
        "path"_a);
    m.def(
        "analytic_gbuffer",
        [](int width, int height) {
            checkSize(width, height);
            auto h = std::make_shared<GBufferHandle>();
            py::gil_scoped_release release;
            h->g = cpu::analyticGBuffer(width, height);
            return h;
        },
        "width"_a, "height"_a);

    m.def("shade", &shadeGBuffer, "gbuffer"_a, "style_json"_a, "time"_a, "aovs"_a, "threads"_a, "smooth"_a,
          "reference"_a, "encoding"_a);

    py::class_<Mesh, MeshPtr>(m, "Mesh", R"(A prepared triangle mesh for render (object space, +Y up).

Mesh(positions, triangles, normals=None): positions N x 3, triangles M x 3 vertex indices
(counter-clockwise front faces), optional normals N x 3. Checked (Error) and prepared as an
imported mesh: normals where missing or unusable, tangents, curvature (SPEC §5). Read-only;
the properties return copies.)")
        .def(py::init(&meshFromArrays), "positions"_a, "triangles"_a, "normals"_a = py::none())
        .def_property_readonly("vertex_count", &Mesh::vertexCount)
        .def_property_readonly("triangle_count", &Mesh::triangleCount)
        .def_property_readonly("positions", [](const Mesh& mm) { return vertexArray(mm.positions, 3); })
        .def_property_readonly("normals", [](const Mesh& mm) { return vertexArray(mm.normals, 3); })
        .def_property_readonly("tangents", [](const Mesh& mm) { return vertexArray(mm.tangents, 3); })
        .def_property_readonly("curvature",
                               [](const Mesh& mm) {
                                   py::array_t<float> a(static_cast<py::ssize_t>(mm.curvature.size()));
                                   std::copy(mm.curvature.begin(), mm.curvature.end(), a.mutable_data());
                                   return a;
                               })
        .def_property_readonly(
            "triangles",
            [](const Mesh& mm) {
                py::array_t<std::uint32_t> a({static_cast<py::ssize_t>(mm.triangleCount()), py::ssize_t{3}});
                std::copy(mm.indices.begin(), mm.indices.end(), a.mutable_data());
                return a;
            })
        .def_property_readonly("bounding_sphere", [](const Mesh& mm) {
            const BoundingSphere b = boundingSphere(mm);
            return py::make_tuple(py::make_tuple(b.center[0], b.center[1], b.center[2]), b.radius);
        });
    m.def("load_meshes", &loadMeshes, "paths"_a);
    m.def("default_scene", [] {
        py::gil_scoped_release release;
        return std::make_shared<Mesh>(makeDefaultScene());
    });
    m.def(
        "sphere",
        [](double radius, int segments, int rings) {
            return std::make_shared<Mesh>(makeSphere(radius, segments, rings));
        },
        "radius"_a, "segments"_a, "rings"_a);
    m.def(
        "torus",
        [](double major, double minor, int majorSegments, int minorSegments) {
            return std::make_shared<Mesh>(makeTorus(major, minor, majorSegments, minorSegments));
        },
        "major_radius"_a, "minor_radius"_a, "major_segments"_a, "minor_segments"_a);
    m.def(
        "torus_knot",
        [](int p, int q, double radius, double tube, int segments, int tubeSegments) {
            return std::make_shared<Mesh>(makeTorusKnot(p, q, radius, tube, segments, tubeSegments));
        },
        "p"_a, "q"_a, "radius"_a, "tube_radius"_a, "segments"_a, "tube_segments"_a);

    py::class_<PyRenderer>(m, "Renderer",
                           R"(A headless OpenGL 4.5 context and renderer (EGL: a GPU, else Mesa's llvmpipe).

primshade.render(..., renderer=r) uses it; one thread at a time (calls from several threads
are serialised). The last mesh rendered stays uploaded. Raises Error when no context can be
made.)")
        .def(py::init<>())
        .def("render", &PyRenderer::render, "mesh"_a, "style_json"_a, "width"_a, "height"_a, "camera"_a, "fov"_a,
             "ortho"_a, "up"_a, "shading"_a, "samples"_a, "smooth"_a, "time"_a, "light_turn"_a, "aovs"_a,
             "keep_gbuffer"_a, "encoding"_a)
        .def_property_readonly("renderer_name", &PyRenderer::rendererName)
        .def_property_readonly("is_software", &PyRenderer::isSoftware);

    m.def("write_image", &writeImage, "path"_a, "array"_a);
}
