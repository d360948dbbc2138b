// The view-depth pass of gl::Renderer (internal): the mesh's view depth -P.z at every pixel
// centre of a frame (or a band of its rows) into one R32F target, read back as 4 bytes a
// pixel. What SPEC §6b line visibility needs, for a fraction of a G-buffer pass: no coverage,
// no attributes, no unpacking.
#pragma once

#include <epoxy/gl.h>

#include <vector>

#include "primshade/core/math.hpp"
#include "programs.hpp"

namespace primshade::gl::detail {

struct DepthScene {
    GLuint vao = 0;
    GLsizei indexCount = 0;
    Mat4d objectToView{};
    Mat4d projection{};
};

class ViewDepthPass {
public:
    ViewDepthPass() = default;
    ~ViewDepthPass() = default;  // release() with the context current
    ViewDepthPass(const ViewDepthPass&) = delete;
    ViewDepthPass& operator=(const ViewDepthPass&) = delete;

    // Rows [bottom, bottom + count) (GL rows, row 0 at the frame's bottom) of the width x
    // height frame into `into`: width x count floats, row 0 the band's top row, +infinity
    // where no surface is (or its normal is unusable). `capacity` (>= count): the targets'
    // height, so that bands of one frame reuse one pair of targets.
    void render(ProgramCache& programs, const DepthScene& scene, int width, int height, int bottom, int count,
                int capacity, float* into);
    void release();

private:
    void ensureTargets(int width, int height);

    GLuint target_ = 0, depth_ = 0, fbo_ = 0;
    int width_ = 0, height_ = 0;
    std::vector<float> staging_;  // GL rows, reused
};

}  // namespace primshade::gl::detail
