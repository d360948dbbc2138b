#version 450 core
// The coverage rim pass drawn as points (coverage_pass.cpp, fillCoverageRim): where the CPU
// computed the coverage (software_coverage.hpp) it knows the rim pixels, so coverage_fill.frag
// runs at those only instead of over the whole mesh rectangle. One point of one pixel at the
// centre of each: exactly that pixel. The viewport is the G-buffer's (uSize).
layout(location = 0) in ivec2 inPixel;  // GL rows of the targets
uniform vec2 uSize;

void main() { gl_Position = vec4((vec2(inPixel) + 0.5) / uSize * 2.0 - 1.0, 0.0, 1.0); }
