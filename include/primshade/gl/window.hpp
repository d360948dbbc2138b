// primshade::gl for window hosts (the editor): what a gl::Context made by a window system
// (GLFW) needs from GL, so that the host itself includes no GL header.
#pragma once

#include <string>
#include <vector>

#include "primshade/gl/context.hpp"

namespace primshade::gl {

// The ContextInfo of the context current on this thread (GL_VENDOR, GL_RENDERER,
// GL_VERSION; software when the renderer is llvmpipe, softpipe or swrast). Throws Error
// when the context is not OpenGL 4.5 core or newer.
ContextInfo describeCurrentContext(const std::string& platform);

// Binds the window's framebuffer, sets the viewport to width x height and clears it to
// (r, g, b): the start of a window frame, before the host draws its UI.
void beginWindowFrame(int width, int height, float r, float g, float b);

// Copies the RGBA8 texture `texture` (width x height, row 0 at the bottom) into the window's
// framebuffer with its lower-left corner at window pixel (x, y) (GL's, from the bottom),
// only where it lies inside the box (clipX, clipY, clipW, clipH): one texel per pixel, no
// blending, no fragment program (the pixels a textured quad placed on whole pixels draws at
// texel centres). Leaves the window's framebuffer bound for drawing and reading and the
// scissor test enabled (the state an ImGui draw callback finds). The framebuffer object it
// reads through is made once per process: call it on one context only (the editor's window).
void blitTextureToWindow(unsigned texture, int width, int height, int x, int y, int clipX, int clipY, int clipW,
                         int clipH);

// The window's framebuffer (the back buffer, after drawing and before swapping) as
// 8-bit RGBA, width x height, row 0 at the top.
std::vector<unsigned char> readWindowPixels(int width, int height);

}  // namespace primshade::gl
