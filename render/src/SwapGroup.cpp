// GlWindow::joinSwapGroup(): GLX_NV_swap_group, in a file of its own because it needs GLX, which
// nothing else of the render module includes. Through epoxy, which resolves the extension's entry
// points at run time; the display and drawable are the current context's (the window's, made
// current by create()), so GLFW's native header, which wants XRandR's headers, is not needed.

#include <cw/render/GlWindow.h>

#include <epoxy/glx.h>

namespace cw::render {

bool GlWindow::joinSwapGroup() noexcept {
    Display* display = glXGetCurrentDisplay();
    const GLXDrawable drawable = glXGetCurrentDrawable();
    if (!m_window || !display || !drawable) return false;
    if (!epoxy_has_glx_extension(display, DefaultScreen(display), "GLX_NV_swap_group")) return false;
    GLuint maxGroups = 0, maxBarriers = 0;
    if (!glXQueryMaxSwapGroupsNV(display, DefaultScreen(display), &maxGroups, &maxBarriers) || maxGroups < 1 || maxBarriers < 1)
        return false;
    if (!glXJoinSwapGroupNV(display, drawable, 1)) return false;
    if (!glXBindSwapBarrierNV(display, 1, 1)) {
        glXJoinSwapGroupNV(display, drawable, 0);  // a group without its barrier would sync this machine only
        return false;
    }
    return true;
}

}  // namespace cw::render
