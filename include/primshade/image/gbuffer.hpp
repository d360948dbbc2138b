// The G-buffer contract of SPEC §7: what `primshade shade` consumes and
// `render --gbuffer-out` produces.
//
// Memory layout: structure of arrays, one float plane per channel, row 0 at the top,
// width * height floats each. Optional planes are empty when absent.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"  // Projection
#include "primshade/core/math.hpp"    // Mat4d: row vectors, p' = p * M, as OpenEXR
#include "primshade/image/image.hpp"

namespace primshade::image {

struct GBuffer {
    int width = 0;
    int height = 0;

    // View space (OpenGL: camera at the origin looking down -Z, +Y up).
    std::vector<float> nx, ny, nz;  // normal, any length > 0 (required)
    std::vector<float> px, py, pz;  // position, scene units (optional)
    std::vector<float> tx, ty, tz;  // tangent, any length, 0 = unknown (optional)
    std::vector<float> k;           // curvature κ, normalised (optional, 0)
    std::vector<float> a;           // coverage in [0, 1] (optional)
    // SPEC §4c (optional): the albedo, linear RGB (absent: 1, 1, 1), and the material index,
    // an integer as a float (absent: 0 everywhere), naming materials[index].
    std::vector<float> cr, cg, cb;
    std::vector<float> m;
    // SPEC §3b (optional): the shadow amount s in [0, 1] of each casting layer, keyed by the
    // layer's index in the style (EXR channel S<i>, PFM shadow<i>.pfm). A casting layer
    // without its plane is fully lit (s = 0).
    std::map<int, std::vector<float>> shadows;

    // Header attributes (EXR only).
    std::optional<Mat4d> worldToCamera;
    std::optional<Mat4d> objectToWorld;
    std::optional<Projection> projection;
    std::optional<std::array<double, 2>> depthRange;
    // Material names by index (EXR: primshade:materials; PFM: materials.json). A pixel's
    // index outside [0, size) names no material.
    std::vector<std::string> materials;

    std::size_t pixelCount() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
    // Every plane, required and optional, in one order (N, P, T, K, A, then SPEC §4c's C, M).
    std::array<std::vector<float>*, 15> planes() {
        return {&nx, &ny, &nz, &px, &py, &pz, &tx, &ty, &tz, &k, &a, &cr, &cg, &cb, &m};
    }
    // The geometry planes (N, P, T, K, A): the first kGeometryPlanes of planes().
    static constexpr std::size_t kGeometryPlanes = 11;
    // Sets the size and gives every geometry plane width x height zeros (the header is kept;
    // the albedo and material planes are left as they are: fill them where the source has
    // them): a G-buffer about to be filled pixel by pixel (analytic shapes, read-backs).
    void allocate(int w, int h) {
        width = w;
        height = h;
        const auto all = planes();
        for (std::size_t i = 0; i < kGeometryPlanes; ++i) {
            all[i]->assign(pixelCount(), 0.0f);
        }
    }
    bool hasPosition() const { return !px.empty(); }
    bool hasTangent() const { return !tx.empty(); }
    bool hasCurvature() const { return !k.empty(); }
    bool hasCoverage() const { return !a.empty(); }
    bool hasAlbedo() const { return !cr.empty(); }
    bool hasMaterial() const { return !m.empty(); }
    // The shadow plane of the style's layer `layerIndex`, or nullptr.
    const std::vector<float>* shadow(int layerIndex) const {
        const auto it = shadows.find(layerIndex);
        return it == shadows.end() ? nullptr : &it->second;
    }
    // Perspective unless the header says otherwise or there is no position.
    bool isPerspective() const { return projection ? *projection == Projection::Perspective : hasPosition(); }
};

// Coverage of pixel i in [0, 1]: the A plane when present, else 1 where |N| > 0.5 and 0
// elsewhere (SPEC §7). readGBuffer never fills an absent A plane.
inline float coverageAt(const GBuffer& g, std::size_t i) {
    if (g.hasCoverage()) {
        return g.a[i];
    }
    const float n2 = g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i];
    return n2 > 0.25f ? 1.0f : 0.0f;  // false for NaN: garbage normals are background
}

// The material index of pixel i (SPEC §4c): M, 0 where the plane is absent, -1 where M is
// not a usable integer (uncovered pixels may hold anything).
inline int materialAt(const GBuffer& g, std::size_t i) {
    if (!g.hasMaterial()) {
        return 0;
    }
    const float v = g.m[i];
    return v >= -16777216.0f && v <= 16777216.0f ? static_cast<int>(v) : -1;  // false for NaN
}

// Whether pixel i is shaded (SPEC §4): coverage > 0 and |N| > 1e-6.
inline bool isCovered(const GBuffer& g, std::size_t i) {
    const float n2 = g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i];
    return coverageAt(g, i) > 0.0f && n2 > 1e-12f;
}

// The shading engine's quads (cpu::shade, SPEC §4b: pairs of columns from x = 0 and pairs
// of rows from the bottom): the rectangle r ({x, y, w, h}, GL rows) of a width x height
// G-buffer grown to whole quads, kept inside it; {0, 0, 0, 0} where r is empty. A window
// of a G-buffer shaded on its own must be such a rectangle to give the whole's pixels.
inline std::array<int, 4> quadAligned(const std::array<int, 4>& r, int width, int height) {
    if (r[2] <= 0 || r[3] <= 0) {
        return {0, 0, 0, 0};
    }
    const int x0 = r[0] & ~1, y0 = r[1] & ~1;
    const int x1 = std::min(width, (r[0] + r[2] + 1) & ~1), y1 = std::min(height, (r[1] + r[3] + 1) & ~1);
    return {x0, y0, x1 - x0, y1 - y0};
}

// `to` takes `from`'s header attributes (worldToCamera, objectToWorld, projection,
// depthRange, materials); its size and planes are left as they are.
inline void copyHeader(const GBuffer& from, GBuffer& to) {
    to.worldToCamera = from.worldToCamera;
    to.objectToWorld = from.objectToWorld;
    to.projection = from.projection;
    to.depthRange = from.depthRange;
    to.materials = from.materials;
}

// Reads a G-buffer: a multi-channel OpenEXR file (channels N.X N.Y N.Z, P.*, T.*, K, A,
// C.R C.G C.B, M; HALF or FLOAT; scanline or tiled; one part; material names in the
// stringvector attribute primshade:materials) or a folder of PFM files (normal.pfm,
// position.pfm, tangent.pfm, curvature.pfm, coverage.pfm, albedo.pfm, material.pfm, and
// the names in materials.json, a JSON array of strings). Checks sizes against the
// limits (limits.hpp), that every channel has one size, and that values are usable:
// coverage (when present) in [0, 1] everywhere; in every covered pixel (isCovered, or
// A > 0 with a non-finite N) N, P, T, K, A, C finite and M an integer; in a perspective
// G-buffer |P| >= 1e-12 there. Uncovered pixels may hold anything (NaN included): renderers write garbage there.
// An absent A plane stays empty (use coverageAt). Normals are not normalised here.
// EXR: unknown channels are ignored; UINT or subsampled channels, deep or multi-part files
// are errors. Throws Error with one line naming the file and the cause.
GBuffer readGBuffer(const std::filesystem::path& path);

// How to read a layered OpenEXR G-buffer: Blender's multilayer EXR and its kind, passes
// named <view layer>.<pass>.<channel> in world space (docs/blender.md, "Blender's passes").
struct GBufferReadOptions {
    // KEY -> NAME (`shade --channel KEY=NAME`). KEY: layer (the view layer, when a file has
    // several), normal, position, tangent (passes: NAME.X .Y .Z or NAME.R .G .B), coverage,
    // curvature (a channel, or a pass of one channel, e.g. ViewLayer.Pointiness -> .X),
    // albedo (a colour pass, linear; Blender's DiffCol by default, divided by coverage as a
    // filtered pass), material (a one-channel index pass; Blender's IndexMA by default,
    // rounded to the nearest integer).
    std::map<std::string, std::string> channels;
    // The camera: world to camera in OpenEXR's worldToCamera convention (row vectors, the
    // camera looking down +Z, x right, y up), instead of the file's worldToCamera.
    std::optional<Mat4d> worldToCamera;
    bool empty() const { return channels.empty() && !worldToCamera; }
};

// The keys GBufferReadOptions::channels takes.
inline constexpr std::array<const char*, 8> kGBufferChannelKeys{"layer",    "normal",    "position", "tangent",
                                                                "coverage", "curvature", "albedo",   "material"};

// readGBuffer with options. A layered file (a channel <layer>.Normal.X, or options naming
// the normal) is read in world space and brought into view space with its camera:
// normals renormalised, AOVs divided by coverage, positions that Blender left empty at the
// silhouette taken from the nearest covered neighbour (docs/blender.md). A file of
// primshade's own channels (N.X ...) with non-empty options is an error.
GBuffer readGBuffer(const std::filesystem::path& path, const GBufferReadOptions& options);

// A G-buffer file opened to be read in bands of rows (`shade` shades each band as soon as
// its rows are in, while the next ones are read). openGBufferRows reads and checks every
// header (the files' sizes and lengths, channels, attributes, material names): the errors of
// readGBuffer that need no pixel, with the same messages. read() reads rows and checks
// their values as readGBuffer does; the error names the first bad pixel of those rows by its
// place in the whole image, so that bands read top first give readGBuffer's error.
class GBufferRows {
public:
    virtual ~GBufferRows() = default;
    GBufferRows(const GBufferRows&) = delete;
    GBufferRows& operator=(const GBufferRows&) = delete;
    int width() const { return header_.width; }
    int height() const { return header_.height; }
    // The size, header attributes and material names (no planes).
    const GBuffer& header() const { return header_; }
    // Makes `g` a width() x rows G-buffer with the header and a plane of zeros for every
    // plane the file has (read() fills them): the whole image (rows = height()) or a band.
    void allocate(GBuffer& g, int rows) const;
    // The same with the planes' room reserved but no values: read() then gives them their
    // rows as it reads them, in that room (the planes' data() stays where it is).
    void reserve(GBuffer& g, int rows) const;
    // Reads image rows [top, top + count) of every plane into rows [at, at + count) of `g`
    // (allocate()d or reserve()d; planes shorter than at + count rows grow to that, the rows
    // between given zeros) and checks them. Only those rows of g are written: another thread
    // may read g's other rows meanwhile through pointers it took before (not through g's
    // vectors, which grow). Throws Error with one line.
    virtual void read(int top, int count, GBuffer& g, int at) = 0;

protected:
    GBufferRows() = default;
    // Gives g's planes (of this file) at least `rows` rows: zeros where they grow.
    void grow(GBuffer& g, int rows);
    GBuffer header_;
    std::array<bool, 15> present_{};  // GBuffer::planes() order
    std::vector<int> shadowLayers_;   // SPEC §3b S<i>: the i
};

// Opens a G-buffer file for reading in bands: a PFM folder or a scanline OpenEXR file of
// primshade's own channels. nullptr for a file read whole only (a tiled OpenEXR file, a layered
// one: readGBuffer). Throws readGBuffer's errors for what the headers show.
std::unique_ptr<GBufferRows> openGBufferRows(const std::filesystem::path& path, const GBufferReadOptions& options);

// The checks readGBuffer makes, for a G-buffer built in memory (the Python module's
// arrays): the size within the limits, every present plane width * height values
// (position and tangent all three planes or none), and the value checks above. Throws
// Error with one line "<name>: ..." (a bad value names its pixel).
void validateGBuffer(const GBuffer& gbuffer, const std::string& name);

// Writes an EXR G-buffer (FLOAT channels, every present plane, the present header
// attributes), exactly at `path`. Compression: none unless the options say otherwise.
void writeGBufferExr(const std::filesystem::path& path, const GBuffer& gbuffer);
void writeGBufferExr(const std::filesystem::path& path, const GBuffer& gbuffer, const ExrWriteOptions& options);

// Writes a PFM folder G-buffer (every present plane, and materials.json when there are
// material names) into `folder` (created if missing).
// The files are written to temporaries and renamed together; a G-buffer file name in the
// folder whose plane is absent (e.g. an old tangent.pfm) is removed, so reading the folder
// back gives this G-buffer. Header attributes other than the material names have no place
// in PFM and are not written.
void writeGBufferPfm(const std::filesystem::path& folder, const GBuffer& gbuffer);

}  // namespace primshade::image
