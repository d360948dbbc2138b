// Shared helpers of the GL tests: one headless context per test program, a UV sphere
// built here (independent of primshade::geometry), image comparison with diff images.
#pragma once

#include <string>

#include "primshade/geometry/mesh.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/image/image.hpp"

namespace primshade::test {

// The process's headless context (created on first use, made current).
gl::Context& glContext();

// A UV sphere of `radius` about `center` (object space): outward unit normals, unit
// tangents along increasing longitude, κ = 1, counter-clockwise front faces.
geometry::Mesh uvSphere(double radius, Vec3d center, int segments, int rings);

struct ImageDiff {
    double meanAbs = 0;       // mean |a - b| over every channel of every pixel
    double fractionOver = 0;  // fraction of pixels with some channel off by more than `over`
    double maxAbs = 0;
};

// Compares a and b (same size and channels); on `fail`, writes a.png, b.png and a diff
// image (|a - b| x 16) named after `name` into the test's working folder.
ImageDiff compareImages(const image::ImageF& a, const image::ImageF& b, double over);
void writeDiffImages(const std::string& name, const image::ImageF& actual, const image::ImageF& expected);

// The environment variable `name` set to `value` (unset where value is null) for the scope
// of one object, unset after it (the renderer's choices: PRIMSHADE_GL_COVERAGE,
// PRIMSHADE_GL_GBUFFER).
class ScopedEnv {
public:
    ScopedEnv(std::string name, const char* value);
    ~ScopedEnv();
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;
    ScopedEnv(ScopedEnv&&) = delete;
    ScopedEnv& operator=(ScopedEnv&&) = delete;

private:
    std::string name_;
};

}  // namespace primshade::test
