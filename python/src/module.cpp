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
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <utility>
#include <variant>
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
#include "primshade/core/stopwatch.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/image/format.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "primshade/lines/lines.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/scene_source.hpp"
#include "primshade/render/validate.hpp"
#include "python/src/arrays.hpp"
#include "python/src/bind_scene.hpp"

namespace primshade::python {

namespace {

namespace fs = std::filesystem;
using namespace pybind11::literals;

// ---- G-buffers ---------------------------------------------------------------------------

// A GBuffer shared with Python: read-locked while shaded (without the GIL), write-locked
// while a plane or attribute changes.
struct GBufferHandle {
    image::GBuffer g;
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

enum class Vec3Plane { Normal, Position, Tangent, Albedo };
enum class ScalarPlane { Curvature, Coverage, Material };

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
            image::validateGBuffer(h.g, "GBuffer");
        } catch (const Error&) {
            for (std::size_t i = 0; i < planes.size(); ++i) {
                *planes[i] = std::move(old[i]);
            }
            throw;
        }
    }
}

void setVector(GBufferHandle& h, Vec3Plane which, const py::object& value, bool check = true) {
    image::GBuffer& g = h.g;
    auto planes = which == Vec3Plane::Normal     ? std::array{&g.nx, &g.ny, &g.nz}
                  : which == Vec3Plane::Position ? std::array{&g.px, &g.py, &g.pz}
                  : which == Vec3Plane::Tangent  ? std::array{&g.tx, &g.ty, &g.tz}
                                                 : std::array{&g.cr, &g.cg, &g.cb};
    const char* what = which == Vec3Plane::Normal     ? "normal"
                       : which == Vec3Plane::Position ? "position"
                       : which == Vec3Plane::Tangent  ? "tangent"
                                                      : "albedo";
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

std::vector<float>& scalarPlane(image::GBuffer& g, ScalarPlane which) {
    return which == ScalarPlane::Curvature ? g.k : which == ScalarPlane::Coverage ? g.a : g.m;
}

void setScalar(GBufferHandle& h, ScalarPlane which, const py::object& value, bool check = true) {
    const char* what = which == ScalarPlane::Curvature  ? "curvature"
                       : which == ScalarPlane::Coverage ? "coverage"
                                                        : "material";
    std::vector<float>& plane = scalarPlane(h.g, which);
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
    const image::GBuffer& g = h.g;
    switch (which) {
        case Vec3Plane::Normal: return interleave(g.nx, g.ny, g.nz, g.width, g.height);
        case Vec3Plane::Position:
            return g.hasPosition() ? py::object(interleave(g.px, g.py, g.pz, g.width, g.height)) : py::none();
        case Vec3Plane::Tangent:
            return g.hasTangent() ? py::object(interleave(g.tx, g.ty, g.tz, g.width, g.height)) : py::none();
        case Vec3Plane::Albedo:
            return g.hasAlbedo() ? py::object(interleave(g.cr, g.cg, g.cb, g.width, g.height)) : py::none();
    }
    return py::none();
}

py::object getScalar(GBufferHandle& h, ScalarPlane which) {
    const std::shared_lock lock(h.mutex);
    const std::vector<float>& plane = scalarPlane(h.g, which);
    if (plane.empty()) {
        return py::none();
    }
    std::vector<float> copy = plane;
    return toArray(std::move(copy), h.g.width, h.g.height);
}

// SPEC §3b: the shadow planes as {layer index: H x W array}.
py::dict getShadows(const GBufferHandle& h) {
    const std::shared_lock lock(h.mutex);
    py::dict out;
    for (const auto& [layer, plane] : h.g.shadows) {
        std::vector<float> copy = plane;
        out[py::int_(layer)] = toArray(std::move(copy), h.g.width, h.g.height);
    }
    return out;
}

void setShadows(GBufferHandle& h, const py::object& value) {
    std::map<int, std::vector<float>> planes;
    if (!value.is_none()) {
        if (!py::isinstance<py::dict>(value)) {
            throw py::type_error("shadows: expected a dict {layer index: array of shape (H, W)} or None");
        }
        for (const auto& [key, array] : value.cast<py::dict>()) {
            const int layer = key.cast<int>();
            const auto a = FloatArray::ensure(array);
            const std::string what = "shadows[" + std::to_string(layer) + "]";
            if (!a) {
                throw py::type_error(what + ": expected an array of shape (H, W)");
            }
            copyPlane(a, h.g.width, h.g.height, what.c_str(), planes[layer]);
        }
    }
    const WriteLock lock(h);
    std::map<int, std::vector<float>> old = std::move(h.g.shadows);
    h.g.shadows = std::move(planes);
    try {
        py::gil_scoped_release release;
        image::validateGBuffer(h.g, "GBuffer");
    } catch (const Error&) {
        h.g.shadows = std::move(old);
        throw;
    }
}

GBufferPtr makeGBuffer(const py::object& normal, const py::object& position, const py::object& tangent,
                       const py::object& curvature, const py::object& coverage, const py::object& worldToCamera,
                       const py::object& objectToWorld, const py::object& projection, const py::object& depthRange,
                       const py::object& albedo, const py::object& material, const py::object& materials) {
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
    setScalar(*h, ScalarPlane::Curvature, curvature, false);
    setScalar(*h, ScalarPlane::Coverage, coverage, false);
    setVector(*h, Vec3Plane::Albedo, albedo, false);
    setScalar(*h, ScalarPlane::Material, material, false);
    if (!materials.is_none()) {
        h->g.materials = materials.cast<std::vector<std::string>>();
    }
    h->g.worldToCamera = toMatrix(worldToCamera, "world_to_camera");
    h->g.objectToWorld = toMatrix(objectToWorld, "object_to_world");
    h->g.projection = toProjection(projection);
    h->g.depthRange = toDepthRange(depthRange);
    {
        py::gil_scoped_release release;
        image::validateGBuffer(h->g, "GBuffer");
    }
    return h;
}

// ---- shading -----------------------------------------------------------------------------

// A style's text parsed as its file would be: "materials" files (SPEC §4c) relative to the
// folder of `source` when it names a file; otherwise ("<style>", "builtin:...") relative to
// the current folder.
Style parseStyleOf(const std::string& text, const std::string& source) {
    std::error_code ec;
    const fs::path file(source);
    if (!source.empty() && source.front() != '<' && !source.starts_with("builtin:") && fs::is_regular_file(file, ec)) {
        return parseStyle(text, source, file.parent_path().empty() ? fs::path(".") : file.parent_path());
    }
    return parseStyle(text, source);
}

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
image::ImageF encode(cpu::ShadedImage& shaded, const FrameUniforms& frame, Encoding encoding) {
    switch (encoding) {
        case Encoding::Linear: return cpu::encodeLinear(shaded, frame, 4);
        case Encoding::Display: {
            image::ImageF d = cpu::encodeDisplay(shaded, frame);
            if (d.channels == 4) {
                return d;
            }
            image::ImageF rgba(d.width, d.height, 4);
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
// `color` is the encoded image (encode, run without the GIL); the AOVs move out of `shaded`.
py::dict shadedResult(image::ImageF&& color, cpu::ShadedImage&& shaded, const FrameUniforms& frame) {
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
                      bool smooth, bool reference, const std::string& encodingName, const std::string& styleSource) {
    checkTime(time);
    if (threads < 0 || threads > 1024) {
        throw py::value_error("threads must be 0 (every core) to 1024");
    }
    const Encoding encoding = toEncoding(encodingName);
    cpu::ShadedImage shaded;
    FrameUniforms frame;
    image::ImageF color;
    double frameMs = 0, shadeMs = 0, encodeMs = 0;
    {
        py::gil_scoped_release release;
        auto t = SteadyClock::now();
        const Style style = parseStyleOf(styleJson, styleSource);
        const std::shared_lock lock(gbuffer->mutex);
        // SPEC §4c: each material's style, by the G-buffer's material names.
        const FrameContext context = cpu::frameContextFor(gbuffer->g, time);
        const FrameSet frames = resolveFrames(style, gbuffer->g.materials, context);
        frame = frames.styles.front();
        for (const FrameUniforms& f : frames.styles) {
            cpu::checkShadeable(gbuffer->g, f);
        }
        frameMs = msSince(t);
        t = SteadyClock::now();
        cpu::ShadeOptions options;
        options.aovs = aovs;
        options.threads = threads;
        options.smooth = smooth;
        shaded = reference ? cpu::shadeReference(gbuffer->g, frames, options) : cpu::shade(gbuffer->g, frames, options);
        if (lines::hasLines(style)) {  // SPEC §6b: image-space lines, as `primshade shade` draws them
            lines::drawStrokes(lines::imageStrokes(style, gbuffer->g, lines::imageLineView(style, gbuffer->g, context)),
                               style, frame, shaded.color, 0);
        }
        shadeMs = msSince(t);
        t = SteadyClock::now();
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

// What Renderer.render takes besides the scene and the style: primshade.render's keyword
// arguments, checked by render::validate (the CLI's rules) once they are RenderSettings.
struct RenderOptions {
    int width = 640;
    int height = 360;
    std::vector<double> camera{30.0, 20.0};  // (azimuth, elevation[, distance]); NaN distance: fit
    double fov = 30;
    bool ortho = false;
    std::string up = "auto";  // "auto" (the scene's own), "y" or "z"
    std::string shading = "auto";
    int samples = 1;
    int coverageSamples = 4;
    bool smooth = true;
    bool normalMaps = true;  // SPEC §4c (render --no-normal-maps)
    double time = 0;
    double lightTurn = 0;
    bool aovs = false;
    bool keepGBuffer = false;
    std::string encoding = "linear";
    std::string styleSource = "<style>";  // where the style came from ("materials" files are relative to it)

    // The settings (up left to Renderer.render for "auto"). ValueError for a malformed
    // camera, up or shading; the domains are validate's.
    render::RenderSettings settings() const {
        render::RenderSettings s;
        s.width = width;
        s.height = height;
        if (camera.size() < 2 || camera.size() > 3) {
            throw py::value_error("camera: expected (azimuth, elevation) or (azimuth, elevation, distance)");
        }
        s.camera.azimuthDeg = camera[0];
        s.camera.elevationDeg = camera[1];
        if (camera.size() == 3 && !std::isnan(camera[2])) {
            s.camera.distanceRadii = camera[2];
        }
        s.camera.fovYDeg = fov;
        s.camera.orthographic = ortho;
        if (up != "auto" && up != "y" && up != "z") {
            throw py::value_error("up: \"" + up + "\" is not one of auto, y, z");
        }
        s.up = up == "z" ? render::UpAxis::Z : render::UpAxis::Y;
        if (shading != "gl" && shading != "cpu" && shading != "auto") {
            throw py::value_error("shading: \"" + shading + "\" is not one of gl, cpu, auto");
        }
        s.shading = shading == "gl"    ? render::ShadingBackend::Gl
                    : shading == "cpu" ? render::ShadingBackend::Cpu
                                       : render::ShadingBackend::Auto;
        s.samples = samples;
        s.coverageSamples = coverageSamples;
        s.smooth = smooth;
        s.normalMaps = normalMaps;
        s.time = time;
        s.lightTurnDeg = lightTurn;
        s.aovs = aovs;
        s.keepGBuffer = keepGBuffer;
        return s;
    }
};

// One headless GL context and renderer; one thread at a time (the mutex), without the GIL.
class PyRenderer {
public:
    PyRenderer() {
        py::gil_scoped_release release;
        renderer_ = std::make_unique<render::SceneRenderer>();
    }

    // A Mesh as given (Y up unless options.up says z), or a Scene posed at options.time
    // (up "auto": the scene's own axis) and framed over every pose, as `primshade render`.
    py::dict render(const std::variant<MeshPtr, ScenePtr>& scene, const std::string& styleJson,
                    const RenderOptions& options) {
        render::RenderSettings s = options.settings();
        const ScenePtr* source = std::get_if<ScenePtr>(&scene);
        if (options.up == "auto") {
            s.up = source != nullptr ? (*source)->up() : render::UpAxis::Y;
        }
        render::validate(s);
        const Encoding encoding = toEncoding(options.encoding);
        const Style style = parseStyleOf(styleJson, options.styleSource);

        render::RenderResult result;
        image::ImageF color;
        {
            py::gil_scoped_release release;
            const std::lock_guard lock(mutex_);
            if (source == nullptr) {
                const MeshPtr& mesh = std::get<MeshPtr>(scene);
                if (mesh != mesh_ || scene_) {
                    renderer_->setMesh(*mesh);
                    mesh_ = mesh;
                    scene_.reset();
                }
            } else if (*source != scene_) {
                renderer_->setMesh((*source)->meshAt(s.time), (*source)->framing());
                scene_ = *source;
                posedTime_ = s.time;
                mesh_.reset();
            } else if ((*source)->animated() && s.time != posedTime_) {
                renderer_->updateMesh((*source)->meshAt(s.time));  // a new pose, the same framing
                posedTime_ = s.time;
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
    std::unique_ptr<render::SceneRenderer> renderer_;
    MeshPtr mesh_;    // the mesh uploaded last, or
    ScenePtr scene_;  // the scene uploaded last, posed at posedTime_
    double posedTime_ = 0;
    std::mutex mutex_;
};

// ---- images --------------------------------------------------------------------------------

// Writes an H x W x C float array: .png or .jpg (display values, 8-bit), .exr or .pfm
// (linear values; PFM keeps RGB), atomically (OutputSet).
void writeImageArray(const fs::path& path, const FloatArray& array) {
    if (array.ndim() != 3 || (array.shape(2) != 3 && array.shape(2) != 4 && array.shape(2) != 1)) {
        throw py::value_error("write_image: expected an array of shape (H, W, 1|3|4), got " + shapeText(array));
    }
    image::ImageF image(static_cast<int>(array.shape(1)), static_cast<int>(array.shape(0)),
                        static_cast<int>(array.shape(2)));
    checkSize(image.width, image.height);
    std::copy(array.data(), array.data() + array.size(), image.data.begin());
    const image::ImageFormat format = image::formatFor(path);  // Error for an unknown extension
    py::gil_scoped_release release;
    OutputSet outputs;
    image::writeImage(outputs.add(path), image, format);  // PFM keeps RGB of RGBA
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
    // primshade.SettingError: a render setting outside its domain (render::validate), both a
    // primshade.Error and a ValueError (a bad argument); its message starts with the setting.
    static py::handle settingError = PyErr_NewExceptionWithDoc(
        "_primshade.SettingError", "A render setting outside its domain (size, fov, camera, samples, time, ...).",
        py::make_tuple(error, py::handle(PyExc_ValueError)).release().ptr(), nullptr);
    m.attr("SettingError") = settingError;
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
        } catch (const render::SettingError& e) {
            PyErr_SetString(settingError.ptr(), e.what());
        } catch (const Error& e) {
            PyErr_SetString(error.ptr(), e.what());
        }
    });

    // Styles as canonical JSON text (serializeStyle: every key, defaults included).
    m.def(
        "canonical_style",
        [](const std::string& text, const std::string& source) { return serializeStyle(parseStyleOf(text, source)); },
        "text"_a, "source"_a = "<style>", "parseStyle then serializeStyle; raises StyleError as a file would.");
    m.def(
        "load_style", [](const std::string& path) { return serializeStyle(loadStyleOrPreset(path)); }, "path"_a,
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
        world_to_camera=None, object_to_world=None, projection=None, depth_range=None,
        albedo=None, material=None, materials=None)

View space (camera at the origin looking down -Z, +Y up), row 0 at the top. normal
H x W x 3 (required; any length > 0; |N| = 0 is background), position H x W x 3 (scene
units; absent: orthographic), tangent H x W x 3 (any length; 0 = unknown), curvature H x W
(kappa, normalised), coverage H x W in [0, 1] (absent: 1 where |N| > 0.5), albedo H x W x 3
(SPEC §4c, linear RGB; absent: 1), material H x W (material index, integers as floats;
absent: 0), materials (the names, a list of str). Header:
world_to_camera and object_to_world 4 x 4 row-vector matrices (p' = p M), projection
"perspective" | "orthographic", depth_range (near, far). Arrays of any float dtype and
layout are copied into the engine's float32 planes once; the values are checked as
`primshade shade` checks a file (Error naming the pixel). Properties return copies: assign
to change a plane (checked again; a rejected plane leaves the G-buffer unchanged).)")
        .def(py::init(&makeGBuffer), "normal"_a, "position"_a = py::none(), "tangent"_a = py::none(),
             "curvature"_a = py::none(), "coverage"_a = py::none(), "world_to_camera"_a = py::none(),
             "object_to_world"_a = py::none(), "projection"_a = py::none(), "depth_range"_a = py::none(),
             "albedo"_a = py::none(), "material"_a = py::none(), "materials"_a = py::none())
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
            "curvature", [](GBufferHandle& h) { return getScalar(h, ScalarPlane::Curvature); },
            [](GBufferHandle& h, const py::object& v) { setScalar(h, ScalarPlane::Curvature, v); })
        .def_property(
            "coverage", [](GBufferHandle& h) { return getScalar(h, ScalarPlane::Coverage); },
            [](GBufferHandle& h, const py::object& v) { setScalar(h, ScalarPlane::Coverage, v); })
        .def_property(
            "albedo", [](const GBufferHandle& h) { return getVector(h, Vec3Plane::Albedo); },
            [](GBufferHandle& h, const py::object& v) { setVector(h, Vec3Plane::Albedo, v); })
        .def_property(
            "material", [](GBufferHandle& h) { return getScalar(h, ScalarPlane::Material); },
            [](GBufferHandle& h, const py::object& v) { setScalar(h, ScalarPlane::Material, v); })
        .def_property("shadows", &getShadows, &setShadows,
                      "SPEC §3b: the shadow amount s in [0, 1] of each casting layer, {layer index: H x W "
                      "array} (G-buffer channels S<i>); assign a dict (checked) or None")
        .def_property(
            "materials",
            [](const GBufferHandle& h) {
                const std::shared_lock lock(h.mutex);
                return h.g.materials;
            },
            [](GBufferHandle& h, const std::vector<std::string>& names) {
                const WriteLock lock(h);
                const std::vector<std::string> old = h.g.materials;
                h.g.materials = names;
                try {
                    py::gil_scoped_release release;
                    image::validateGBuffer(h.g, "GBuffer");
                } catch (const Error&) {
                    h.g.materials = old;
                    throw;
                }
            })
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
                image::validateGBuffer(h.g, name);
            },
            "name"_a = "gbuffer",
            "Checks the G-buffer as readGBuffer checks a file; raises Error naming `name` and the pixel.")
        .def(
            "write_exr",
            [](const GBufferHandle& h, const fs::path& path) {
                py::gil_scoped_release release;
                const std::shared_lock lock(h.mutex);
                OutputSet outputs;
                image::writeGBufferExr(outputs.add(path), h.g);
                outputs.commit();
            },
            "path"_a, "Writes an OpenEXR G-buffer (FLOAT channels, the header attributes), atomically.")
        .def(
            "write_pfm",
            [](const GBufferHandle& h, const fs::path& folder) {
                py::gil_scoped_release release;
                const std::shared_lock lock(h.mutex);
                image::writeGBufferPfm(folder, h.g);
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
            h->g = image::readGBuffer(path);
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
          "reference"_a, "encoding"_a, "style_source"_a = "<style>");

    bindScene(m);  // Mesh, Scene, load_scene and the built-in shapes (bind_scene.cpp)

    py::class_<RenderOptions>(m, "RenderOptions",
                              "Renderer.render's settings: primshade.render's keyword arguments, checked as "
                              "`primshade render` checks its options.")
        .def(py::init<>())
        .def_readwrite("width", &RenderOptions::width)
        .def_readwrite("height", &RenderOptions::height)
        .def_readwrite("camera", &RenderOptions::camera)
        .def_readwrite("fov", &RenderOptions::fov)
        .def_readwrite("ortho", &RenderOptions::ortho)
        .def_readwrite("up", &RenderOptions::up)
        .def_readwrite("shading", &RenderOptions::shading)
        .def_readwrite("samples", &RenderOptions::samples)
        .def_readwrite("style_source", &RenderOptions::styleSource)
        .def_readwrite("coverage_samples", &RenderOptions::coverageSamples)
        .def_readwrite("smooth", &RenderOptions::smooth)
        .def_readwrite("normal_maps", &RenderOptions::normalMaps)
        .def_readwrite("time", &RenderOptions::time)
        .def_readwrite("light_turn", &RenderOptions::lightTurn)
        .def_readwrite("aovs", &RenderOptions::aovs)
        .def_readwrite("keep_gbuffer", &RenderOptions::keepGBuffer)
        .def_readwrite("encoding", &RenderOptions::encoding);

    py::class_<PyRenderer>(m, "Renderer",
                           R"(A headless OpenGL 4.5 context and renderer (EGL: a GPU, else Mesa's llvmpipe).

primshade.render(..., renderer=r) uses it; one thread at a time (calls from several threads
are serialised). The last mesh rendered stays uploaded. Raises Error when no context can be
made.)")
        .def(py::init<>())
        .def("render", &PyRenderer::render, "scene"_a, "style_json"_a, "options"_a)
        .def_property_readonly("renderer_name", &PyRenderer::rendererName)
        .def_property_readonly("is_software", &PyRenderer::isSoftware);

    m.def("write_image", &writeImageArray, "path"_a, "array"_a);
}
