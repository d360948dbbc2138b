// Presenting one rectangle of a window (include/primshade/gl/window.hpp): GLX's
// GLX_MESA_copy_sub_buffer. In a file of its own: Xlib's headers define macros (None,
// Status, Bool) that the rest of primshade::gl must not see.
#include <epoxy/glx.h>

#include "primshade/gl/window.hpp"

namespace primshade::gl {

bool canPresentRegion() {
    Display* display = glXGetCurrentDisplay();
    if (display == nullptr || glXGetCurrentContext() == nullptr || glXGetCurrentDrawable() == 0) {
        return false;  // not a GLX context (EGL, Wayland): swap the buffers
    }
    return epoxy_has_glx_extension(display, DefaultScreen(display), "GLX_MESA_copy_sub_buffer");
}

void presentRegion(int x, int y, int width, int height) {
    if (width > 0 && height > 0) {
        glXCopySubBufferMESA(glXGetCurrentDisplay(), glXGetCurrentDrawable(), x, y, width, height);
    }
}

}  // namespace primshade::gl
