// primshade::lines: ink lines (SPEC §6b). Edges found on the mesh (silhouettes, creases,
// borders, material boundaries), kept where the G-buffer's depth shows them, chained into
// strokes whose width, opacity and taper follow the stroke, and drawn with analytic
// coverage over the composite (the same strokes for GL and CPU shading), or written as SVG.
//
// Image coordinates here are the output image's: x right, y down, origin at the top-left
// corner of the top-left pixel, pixel (i, j) covering [i, i+1] x [j, j+1].
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/style.hpp"
#include "primshade/geometry/mesh.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

namespace primshade::lines {

// The view-independent part of a mesh's edges: vertices welded by position (so that hard
// edges and UV seams, where the mesh splits its vertices, are edges between two faces),
// each edge with its one or two faces. Built once per mesh (or pose).
struct EdgeMesh {
    std::vector<Vec3d> positions;            // welded vertices, object space
    std::vector<std::uint32_t> triangles;    // welded ids, 3 per triangle, mesh order
    std::vector<Vec3d> faceNormals;          // unit, from the counter-clockwise winding; 0 if degenerate
    std::vector<std::int32_t> faceMaterial;  // per triangle, or empty (no material ids)
    struct Edge {
        std::uint32_t v[2];    // welded ids, v[0] < v[1]
        std::int32_t f[2];     // faces; f[1] = -1 on a border; an edge of more than two faces keeps two
        bool manifold = true;  // false: more than two faces share it (drawn as a border)
    };
    std::vector<Edge> edges;
    // SPEC §6b `intersection`: where two of its triangles cross (pairs sharing a welded
    // vertex are not tested), as segments between the points of `crossings`; a point is
    // shared by the segments that meet there (where an edge or vertex of one triangle
    // pierces another), so they chain. Filled by findIntersections, not buildEdgeMesh.
    struct Intersection {
        std::uint32_t p[2];  // indices into crossings
        std::int32_t f[2];   // the two triangles
    };
    std::vector<Vec3d> crossings;
    std::vector<Intersection> intersections;
    bool intersectionsFound = false;
    // SPEC §6b `contour` (suggestive contours): the shape operator per welded vertex
    // (geometry::shapeOperators: xx, xy, xz, yy, yz, zz, object space, positive where
    // convex), its unit normal, and the mesh's bounding radius R (curvatures are compared
    // in units of 1/R). Filled by findCurvature, not buildEdgeMesh.
    std::vector<std::array<double, 6>> shape;
    std::vector<Vec3d> vertexNormals;
    double radius = 1;
    bool curvatureFound = false;
    std::vector<std::uint32_t> firstVertex;  // welded id -> a mesh vertex there
};

// Material ids per triangle come from the mesh's `materialIds` (its first corner's; none
// without them).
EdgeMesh buildEdgeMesh(const geometry::Mesh& mesh);

// Fills `mesh.intersections` (once: it is view-independent; again only if the mesh
// deforms): triangle pairs from a uniform grid over the triangles' bounding boxes, each
// pair that shares no welded vertex tested exactly (coplanar and touching pairs give
// nothing). Sets intersectionsFound.
void findIntersections(EdgeMesh& mesh);

// Whether an enabled line set of `style` draws intersections.
bool needsIntersections(const Style& style);

// Fills the curvature of `edges` (shape, vertexNormals, radius) from `mesh`, the mesh it
// was built from; sets curvatureFound.
void findCurvature(EdgeMesh& edges, const geometry::Mesh& mesh);

// Whether an enabled line set of `style` draws suggestive contours.
bool needsCurvature(const Style& style);

// `edges` built from `mesh` if empty, with its intersections and curvature if `style`
// needs them: what
// a renderer calls before extractStrokes.
void prepareEdges(std::optional<EdgeMesh>& edges, const geometry::Mesh& mesh, const Style& style);

// The camera and frame of the strokes.
struct LineView {
    Mat4d objectToView = identityMatrix();  // row vectors: p_view = p_object * M
    Camera camera;                          // its projection (aspect = width / height)
    int width = 0;                          // output pixels
    int height = 0;
    double time = 0;                 // seconds (time curves)
    std::optional<double> distance;  // camera to scene centre (distance curves)
    double depthNear = 0;            // the SPEC §6 depth driver's range
    double depthFar = 1;
};

// The visibility reference: view depth (-P.z, scene units) per output pixel, row 0 at the
// top; +infinity where no surface covers the pixel.
struct DepthImage {
    int width = 0;
    int height = 0;
    std::vector<float> depth;
    float at(int x, int y) const {
        return depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
    }
};

struct StrokePoint {
    double x = 0, y = 0;  // image coordinates, pixels
    double width = 0;     // full width in pixels, taper applied
    double opacity = 1;   // [0, 1]
};

// One stroke: a polyline through visible edge pieces chained at shared vertices.
struct Stroke {
    std::size_t lineSet = 0;  // index in Style::lines
    bool closed = false;      // a loop (no ends, so no taper); the first point is not repeated
    std::vector<StrokePoint> points;
};

// Why a line set draws less than its kinds ask for (a warning each, for the CLI).
std::vector<std::string> lineWarnings(const Style& style, const EdgeMesh& edges);

// The visible strokes of every enabled line set of `style`, in line-set order. Throws Error
// for what the frame cannot evaluate (a distance curve without a distance).
std::vector<Stroke> extractStrokes(const Style& style, const EdgeMesh& mesh, const LineView& view,
                                   const DepthImage& depth);

// Composites the strokes of every line set over `color` (RGBA in the frame's blend space,
// as cpu::ShadedImage: straight colour, alpha = coverage over a transparent background),
// whose row r is output row r + rowOffset (a band of the frame).
void drawStrokes(const std::vector<Stroke>& strokes, const Style& style, const FrameUniforms& frame,
                 image::ImageF& color, int rowOffset);

// The line AOV: the combined alpha of every line set, 1 - prod(1 - a_set), per pixel of a
// width x height band whose row r is output row r + rowOffset; 0 where no stroke is.
void lineCoverage(const std::vector<Stroke>& strokes, const Style& style, int width, int height, int rowOffset,
                  image::ImageF& out);

// The line AOV's file in an AOV folder (PFM) and its channel (the AOV EXR).
inline constexpr const char* kLineAovPfmName = "lines.pfm";
inline constexpr const char* kLineAovChannel = "lines";

// The strokes as an SVG document of width x height pixels (one filled <path> per stroke,
// its outline, in image coordinates; colours and opacities as the line sets').
std::string strokesSvg(const std::vector<Stroke>& strokes, const Style& style, int width, int height);

// Image-space lines of a G-buffer, for `shade`, which has no mesh (docs/lines.md, "shade"):
// silhouettes where coverage or depth jumps, creases where the normal turns by more than
// crease_angle, material lines where M changes, between neighbouring pixels, as short
// strokes (no taper) in image coordinates of the G-buffer, for drawStrokes. `view` gives
// the size, time, distance, depth range and (camera.projection) whether the G-buffer is
// orthographic; the rest of its camera is not used. Border, intersection and contour
// need the mesh: not drawn.
std::vector<Stroke> imageStrokes(const Style& style, const image::GBuffer& gbuffer, const LineView& view);

// The view of imageStrokes for `gbuffer` shaded in `context` (cpu::frameContextFor's):
// its size, the context's time, distance and projection, the style's depth range or the
// context's.
LineView imageLineView(const Style& style, const image::GBuffer& gbuffer, const FrameContext& context);

// The one warning line of imageStrokes for `style` and `gbuffer`: what it draws, what it
// approximates and what it cannot (empty when the style has no enabled line set).
std::string imageLineWarning(const Style& style, const image::GBuffer& gbuffer);

// True when `style` draws lines (an enabled line set).
bool hasLines(const Style& style);

}  // namespace primshade::lines
