// One description of a line set (SPEC §6b), as layer_schema.hpp is of a layer: a row per
// numeric parameter and the name tables of its enumerations. The style reader and writer,
// the lines module's evaluation and the editor's Lines tab derive from here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "primshade/core/layer_schema.hpp"
#include "primshade/core/style.hpp"

namespace primshade {

enum class LineParamId : std::int32_t { CreaseAngle, Width, Opacity, Taper };
inline constexpr std::size_t kLineParamCount = 4;

struct LineParamInfo {
    LineParamId id;
    const char* key;    // the style file's key ("width")
    const char* label;  // what the editor calls it
    const char* unit;   // "°", "px" or ""
    double min, max;    // the file's domain, inclusive; curve keys' y too
    Param LineSet::*member;
    const char* help;
};

inline constexpr std::array<LineParamInfo, kLineParamCount> kLineParams{{
    {LineParamId::CreaseAngle, "crease_angle", "crease angle", "°", 0, 180, &LineSet::creaseAngle,
     "An edge is a crease where its two faces bend by more than this angle\n"
     "(the angle between their normals: 0 flat, 90 a cube's edge)."},
    {LineParamId::Width, "width", "width", "px", 0, 1000, &LineSet::width,
     "The stroke's full width: pixels, or scene units with width space \"world\"."},
    {LineParamId::Opacity, "opacity", "opacity", "", 0, 1, &LineSet::opacity,
     "How much of the stroke shows over the picture (0: none)."},
    {LineParamId::Taper, "taper", "taper", "", 0, 1, &LineSet::taper,
     "The fraction of a stroke's length over which its two ends narrow to a point\n"
     "(each end over half of it): 0 keeps the full width, 1 gives a spindle."},
}};

static_assert(
    [] {
        for (std::size_t i = 0; i < kLineParams.size(); ++i) {
            if (static_cast<std::size_t>(kLineParams[i].id) != i || !(kLineParams[i].min < kLineParams[i].max)) {
                return false;
            }
        }
        return true;
    }(),
    "kLineParams is indexed by LineParamId");

constexpr const LineParamInfo& lineParamInfo(LineParamId id) { return kLineParams[static_cast<std::size_t>(id)]; }
inline Param& lineParam(LineSet& set, LineParamId id) { return set.*(lineParamInfo(id).member); }
inline const Param& lineParam(const LineSet& set, LineParamId id) { return set.*(lineParamInfo(id).member); }

template <>
struct EnumNameTable<LineKind> {
    static constexpr std::array<EnumName<LineKind>, 6> names{{
        {"silhouette", LineKind::Silhouette, "silhouette"},
        {"crease", LineKind::Crease, "crease"},
        {"border", LineKind::Border, "border"},
        {"material", LineKind::Material, "material"},
        {"intersection", LineKind::Intersection, "intersection"},
        {"contour", LineKind::Contour, "contour (suggestive)"},
    }};
};
template <>
struct EnumNameTable<WidthSpace> {
    static constexpr std::array<EnumName<WidthSpace>, 2> names{
        {{"pixels", WidthSpace::Pixels, "pixels"}, {"world", WidthSpace::World, "world (scene units)"}}};
};
static_assert(detail::enumTableInOrder<LineKind>() && detail::enumTableInOrder<WidthSpace>());

}  // namespace primshade
