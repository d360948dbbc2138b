// Resource limits: absurd inputs fail fast with a clear message instead of exhausting
// memory. Every value is documented in docs/LIMITS.md; keep the two in step.
#pragma once

#include <cstddef>
#include <cstdint>

namespace primshade::limits {

inline constexpr int kMaxImageSide = 16384;                             // pixels, width or height
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 26;  // 67,108,864
inline constexpr std::size_t kMaxStyleFileBytes = 16u << 20;            // 16 MiB
inline constexpr std::size_t kMaxLayers = 64;                           // SPEC §8
inline constexpr std::size_t kMaxRampStops = 64;                        // per ramp
inline constexpr std::size_t kMaxCurveKeys = 4096;                      // per curve or keyed ramp
inline constexpr std::size_t kMaxJsonDepth = 64;                        // nesting of a style file
inline constexpr std::size_t kMaxNameLength = 4096;                     // bytes, style and layer names
inline constexpr std::size_t kMaxMaterials = 4096;                      // names of a G-buffer; a style's "materials"

// Meshes (primshade::geometry; docs/LIMITS.md "Meshes"). At the limits a prepared mesh
// takes about 2^25 x 48 bytes (vertices) + 2^25 x 12 bytes (indices) = 1.9 GiB.
inline constexpr std::size_t kMaxMeshVertices = std::size_t{1} << 25;         // 33,554,432
inline constexpr std::size_t kMaxMeshTriangles = std::size_t{1} << 25;        // 33,554,432
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{1} << 30;  // 1 GiB
// Assimp reads a mesh in a child process (importMesh) within these.
inline constexpr double kMaxImportSeconds = 300;                             // wall time
inline constexpr std::size_t kMaxImportMemoryBytes = std::size_t{16} << 30;  // 16 GiB mapped
// Textures of a mesh's materials (SPEC §4c; docs/LIMITS.md "Textures"): beyond these a
// texture is skipped with a warning (never an import failure).
inline constexpr int kMaxTextureSide = 16384;                                    // pixels, width or height
inline constexpr std::int64_t kMaxTexturePixels = std::int64_t{1} << 26;         // one texture
inline constexpr std::size_t kMaxTextureBytes = std::size_t{1} << 30;            // all decoded RGBA8 texels of a mesh
inline constexpr std::uintmax_t kMaxTextureFileBytes = std::uintmax_t{1} << 28;  // 256 MiB, one texture file

}  // namespace primshade::limits
