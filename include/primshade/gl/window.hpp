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

// Binds the window's framebuffer and sets the viewport to width x height, the scissor
// test off: beginWindowFrame without the clear.
void bindWindowFramebuffer(int width, int height);

// Clears the box (x, y from the window's bottom left, GL's rows; width x height) of the
// window's framebuffer to (r, g, b, 1), the rest untouched. Leaves the window's framebuffer
// bound, the viewport width x height of the whole window (windowWidth x windowHeight) and
// the scissor test off.
void clearWindowBox(int windowWidth, int windowHeight, int x, int y, int width, int height, float r, float g, float b);

// Whether the window of the current context can put one rectangle of its back buffer on
// screen, the rest of the window showing what it showed (GLX_MESA_copy_sub_buffer: Mesa's
// software rasterisers under X11, where a whole swap is a copy of every pixel anyway).
// False for other window systems (EGL, Wayland) and GLX without the extension.
bool canPresentRegion();
// Puts the box (x, y from the window's bottom left, GL's rows; width x height) of the back
// buffer on screen: a present of that part only, where canPresentRegion. The back buffer
// keeps its pixels.
void presentRegion(int x, int y, int width, int height);

// An RGBA8 picture of the window kept between frames: what the host draws into it once
// (the editor's panels while only its view changes) is copied into the window's
// framebuffer in later frames instead of being drawn again. Drawn into as into the window
// (the same viewport, GL's rows from the bottom), it holds the window's pixels but for
// anti-aliased edges through a pixel's centre: a rasteriser that stores a window's rows
// from the top (llvmpipe) breaks such ties the other way in a texture, so a few edge pixels
// may be one level apart. Make, use and destroy it with the window's context current.
class WindowLayer {
public:
    WindowLayer() = default;
    ~WindowLayer();
    WindowLayer(const WindowLayer&) = delete;
    WindowLayer& operator=(const WindowLayer&) = delete;

    // Makes the layer width x height (a new texture where the size changed), binds it for
    // drawing, sets the viewport to it and clears it to (r, g, b, 1): what beginWindowFrame
    // does to the window, so that what is drawn next gives the window's pixels.
    void beginDrawing(int width, int height, float r, float g, float b);
    // Copies the box (x, top, width, height; pixels from the window's top left) of the
    // layer, texel for pixel, into the same box of the window's framebuffer. Does nothing
    // before beginDrawing; the box is clipped to the layer.
    void copyToWindow(int x, int top, int width, int height) const;

private:
    unsigned framebuffer_ = 0;
    unsigned texture_ = 0;
    int width_ = 0;
    int height_ = 0;
};

// The window's framebuffer (the back buffer, after drawing and before swapping) as
// 8-bit RGBA, width x height, row 0 at the top.
std::vector<unsigned char> readWindowPixels(int width, int height);

}  // namespace primshade::gl
