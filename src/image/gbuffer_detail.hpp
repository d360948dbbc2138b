// Internal: what the G-buffer reader (gbuffer_read.cpp) and writers (gbuffer_io.cpp) share:
// the planes' names in OpenEXR and in a PFM folder, the size limits and the value checks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade::image::detail {

inline constexpr const char* kAttrObjectToWorld = "primshade:objectToWorld";
inline constexpr const char* kAttrProjection = "primshade:projection";
inline constexpr const char* kAttrDepthRange = "primshade:depthRange";

inline std::string sizeText(std::int64_t w, std::int64_t h) { return std::to_string(w) + "x" + std::to_string(h); }

inline std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

// One named plane of a GBuffer, for the loops below.
struct PlaneRef {
    const char* exrName;
    const char* pfmName;  // file of the PFM folder
    int pfmChannel;       // channel within that file
    std::vector<float> GBuffer::*member;
};

inline constexpr std::array<PlaneRef, 15> kPlanes{{
    {"N.X", "normal.pfm", 0, &GBuffer::nx},
    {"N.Y", "normal.pfm", 1, &GBuffer::ny},
    {"N.Z", "normal.pfm", 2, &GBuffer::nz},
    {"P.X", "position.pfm", 0, &GBuffer::px},
    {"P.Y", "position.pfm", 1, &GBuffer::py},
    {"P.Z", "position.pfm", 2, &GBuffer::pz},
    {"T.X", "tangent.pfm", 0, &GBuffer::tx},
    {"T.Y", "tangent.pfm", 1, &GBuffer::ty},
    {"T.Z", "tangent.pfm", 2, &GBuffer::tz},
    {"K", "curvature.pfm", 0, &GBuffer::k},
    {"A", "coverage.pfm", 0, &GBuffer::a},
    {"C.R", "albedo.pfm", 0, &GBuffer::cr},
    {"C.G", "albedo.pfm", 1, &GBuffer::cg},
    {"C.B", "albedo.pfm", 2, &GBuffer::cb},
    {"M", "material.pfm", 0, &GBuffer::m},
}};
// The first plane of each three-plane group (position, tangent, albedo: all three or none).
inline constexpr std::array<std::size_t, 3> kTriples{3, 6, 11};
inline constexpr std::array<const char*, 3> kTripleNames{"position", "tangent", "albedo"};

// The PFM folder's files: name, channels, first plane index in kPlanes, required.
struct PfmFile {
    const char* name;
    int channels;
    int firstPlane;
    bool required;
};
inline constexpr std::array<PfmFile, 7> kPfmFiles{{
    {"normal.pfm", 3, 0, true},
    {"position.pfm", 3, 3, false},
    {"tangent.pfm", 3, 6, false},
    {"curvature.pfm", 1, 9, false},
    {"coverage.pfm", 1, 10, false},
    {"albedo.pfm", 3, 11, false},
    {"material.pfm", 1, 14, false},
}};
// The material names of a PFM folder (SPEC §4c): a JSON array of strings.
inline constexpr const char* kMaterialsFile = "materials.json";
inline constexpr const char* kAttrMaterials = "primshade:materials";

inline void checkSize(std::int64_t w, std::int64_t h, const std::string& name) {
    if (w <= 0 || h <= 0) {
        throw Error(name + ": image size " + sizeText(w, h) + " is empty");
    }
    if (w > limits::kMaxImageSide || h > limits::kMaxImageSide) {
        throw Error(name + ": image is " + sizeText(w, h) + " pixels, more than the limit of " +
                    std::to_string(limits::kMaxImageSide) + " a side (docs/LIMITS.md)");
    }
    if (w * h > limits::kMaxImagePixels) {
        throw Error(name + ": image is " + sizeText(w, h) + " = " + std::to_string(w * h) +
                    " pixels, more than the limit of " + std::to_string(limits::kMaxImagePixels) + " (docs/LIMITS.md)");
    }
}

// The checks of readGBuffer that need no pixel: the material names within the limits, and
// a perspective projection only with positions (`hasPosition`: g's header is read before
// its planes). Throws Error naming `name`.
void validateHeader(const GBuffer& g, const std::string& name, bool hasPosition);
// The value checks (SPEC §4/§7, readGBuffer) of every pixel of rows [first, first + count)
// of `g`: the error names the first bad pixel in row order, at row y of g as image row
// y + yOffset (g a band of a larger image).
void validateRows(const GBuffer& g, const std::string& name, int first, int count, int yOffset);
// Both, of a whole G-buffer.
inline void validate(const GBuffer& g, const std::string& name) {
    validateHeader(g, name, g.hasPosition());
    validateRows(g, name, 0, g.height, 0);
}

}  // namespace primshade::image::detail
