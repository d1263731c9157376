#include <cw/render/GlWindow.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>

#include <cw/core/Error.h>

namespace cw::render {
namespace {

static_assert(InputState::kKeyCount == GLFW_KEY_LAST + 1);

// GLFW itself is process-wide; this only keeps a second window from terminating the first's GLFW.
std::atomic<bool> g_windowOpen{false};

std::string glfwErrorText() {
    const char* description = nullptr;
    glfwGetError(&description);
    return description ? description : "unknown GLFW error";
}

void GLAPIENTRY printDebugMessage(GLenum, GLenum type, GLuint, GLenum severity, GLsizei, const GLchar* message,
                                  const void*) {
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
    std::fprintf(stderr, "citywall: GL %s: %s\n", type == GL_DEBUG_TYPE_ERROR ? "error" : "debug", message);
}

}  // namespace

struct GlWindow::Callbacks {
    static GlWindow& of(GLFWwindow* window) { return *static_cast<GlWindow*>(glfwGetWindowUserPointer(window)); }

    static void key(GLFWwindow* window, int key, int, int action, int mods) {
        InputState& input = of(window).m_input;
        if (key < 0 || key >= InputState::kKeyCount) return;
        if (action == GLFW_PRESS) input.keysPressed.push_back(key);
        if (action != GLFW_RELEASE) input.events.push_back({InputEvent::Kind::KeyPress, key, of(window).m_lastCursor_px, 0.0});
        if (action != GLFW_REPEAT) input.keyDown[static_cast<std::size_t>(key)] = action == GLFW_PRESS;
        input.shiftDown = (mods & GLFW_MOD_SHIFT) != 0;
    }
    static void mouseButton(GLFWwindow* window, int button, int action, int) {
        if (button < 0 || button >= 8) return;
        GlWindow& self = of(window);
        self.m_input.mouseDown[static_cast<std::size_t>(button)] = action == GLFW_PRESS;
        self.m_input.events.push_back({action == GLFW_PRESS ? InputEvent::Kind::ButtonPress : InputEvent::Kind::ButtonRelease,
                                       button, self.m_lastCursor_px, 0.0});
    }
    static void cursor(GLFWwindow* window, double x, double y) {
        GlWindow& self = of(window);
        if (self.m_haveCursor) self.m_input.cursorDelta_px += glm::dvec2(x, y) - self.m_lastCursor_px;
        self.m_lastCursor_px = {x, y};
        self.m_haveCursor = true;
        self.m_input.events.push_back({InputEvent::Kind::CursorMove, 0, {x, y}, 0.0});
        int width = 0, height = 0;
        glfwGetWindowSize(window, &width, &height);
        if (width > 0 && height > 0 && x >= 0.0 && y >= 0.0 && x < width && y < height)
            self.m_input.cursorInWindow01 = glm::dvec2(x / width, 1.0 - y / height);
        else
            self.m_input.cursorInWindow01.reset();
    }
    static void cursorEnter(GLFWwindow* window, int entered) {
        if (!entered) of(window).m_input.cursorInWindow01.reset();
    }
    static void scroll(GLFWwindow* window, double, double y) {
        GlWindow& self = of(window);
        self.m_input.scroll += y;
        self.m_input.events.push_back({InputEvent::Kind::Scroll, 0, self.m_lastCursor_px, y});
    }
};

bool InputState::pressed(int key) const noexcept {
    return std::find(keysPressed.begin(), keysPressed.end(), key) != keysPressed.end();
}

std::unique_ptr<GlWindow> GlWindow::create(const WindowOptions& options) {
    if (options.width_px <= 0 || options.height_px <= 0) {
        throw Error("window size " + std::to_string(options.width_px) + "x" + std::to_string(options.height_px) +
                    " is not positive");
    }
    if (g_windowOpen.exchange(true)) throw Error("a GL window is already open in this process");
    // An X server that is busy or still starting (a wall node at boot; Xvfb with a suite of GL
    // processes connecting at once) can refuse a connection for a moment, and XOpenDisplay does not
    // wait: try a few times over about 1.5 s before saying there is no display.
    bool initialised = glfwInit() == GLFW_TRUE;
    for (int attempt = 0; !initialised && attempt < 5; ++attempt) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50 << attempt));
        initialised = glfwInit() == GLFW_TRUE;
    }
    if (!initialised) {
        g_windowOpen = false;
        throw Error("cannot initialise GLFW (no display? set DISPLAY or run under xvfb-run): " + glfwErrorText());
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options.debugContext ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_STEREO, options.quadBufferStereo ? GLFW_TRUE : GLFW_FALSE);
    // Everything is drawn into the renderer's own targets; the window only receives the composed image.
    glfwWindowHint(GLFW_DEPTH_BITS, 0);
    glfwWindowHint(GLFW_STENCIL_BITS, 0);
    glfwWindowHint(GLFW_SAMPLES, 0);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
    glfwWindowHint(GLFW_DECORATED, options.coverDesktop ? GLFW_FALSE : GLFW_TRUE);

    GLFWwindow* window = glfwCreateWindow(options.width_px, options.height_px, options.title.c_str(), nullptr, nullptr);
    if (!window && options.quadBufferStereo) {
        // No stereo visual: open a mono window; the caller sees hasQuadBufferStereo() == false.
        glfwWindowHint(GLFW_STEREO, GLFW_FALSE);
        window = glfwCreateWindow(options.width_px, options.height_px, options.title.c_str(), nullptr, nullptr);
    }
    if (!window) {
        std::string message = "cannot create an OpenGL 4.5 core window: " + glfwErrorText();
        glfwTerminate();
        g_windowOpen = false;
        throw Error(message);
    }
    if (options.coverDesktop) glfwSetWindowPos(window, 0, 0);
    std::unique_ptr<GlWindow> self(new GlWindow());
    self->m_window = window;
    glfwSetWindowUserPointer(window, self.get());
    glfwMakeContextCurrent(window);
    glfwSwapInterval(options.vsync ? 1 : 0);
    GLboolean stereo = GL_FALSE;
    glGetBooleanv(GL_STEREO, &stereo);
    self->m_quadBufferStereo = stereo == GL_TRUE;
    if (options.debugContext && epoxy_has_gl_extension("GL_KHR_debug")) {
        glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
        glDebugMessageCallback(printDebugMessage, nullptr);
    }
    glfwSetKeyCallback(window, Callbacks::key);
    glfwSetMouseButtonCallback(window, Callbacks::mouseButton);
    glfwSetCursorPosCallback(window, Callbacks::cursor);
    glfwSetCursorEnterCallback(window, Callbacks::cursorEnter);
    glfwSetScrollCallback(window, Callbacks::scroll);
    return self;
}

GlWindow::~GlWindow() {
    glfwDestroyWindow(m_window);
    glfwTerminate();
    g_windowOpen = false;
}

bool GlWindow::shouldClose() const noexcept { return glfwWindowShouldClose(m_window) == GLFW_TRUE; }
void GlWindow::requestClose() noexcept { glfwSetWindowShouldClose(m_window, GLFW_TRUE); }
void GlWindow::pollEvents() noexcept { glfwPollEvents(); }
void GlWindow::waitEvents() noexcept { glfwWaitEventsTimeout(0.1); }
void GlWindow::swapBuffers() noexcept { glfwSwapBuffers(m_window); }
void GlWindow::setTitle(const std::string& title) noexcept { glfwSetWindowTitle(m_window, title.c_str()); }

InputState GlWindow::takeInput() noexcept {
    InputState taken = m_input;
    m_input.keysPressed.clear();
    m_input.events.clear();
    m_input.cursorDelta_px = glm::dvec2(0.0);
    m_input.scroll = 0.0;
    return taken;
}

glm::ivec2 GlWindow::framebufferSize() const noexcept {
    glm::ivec2 size(0);
    glfwGetFramebufferSize(m_window, &size.x, &size.y);
    return size;
}

std::string GlWindow::glRenderer() const {
    const auto* text = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return text ? text : "";
}

std::string GlWindow::glVersion() const {
    const auto* text = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return text ? text : "";
}

}  // namespace cw::render
