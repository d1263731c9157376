#pragma once
/// \file
/// A window with an OpenGL 4.5 core context (GLFW), visible for the viewer or hidden for headless
/// rendering (under Xvfb, Mesa's llvmpipe gives the same 4.5 core context), with the input of
/// each frame collected for the app's navigation.
///
///     auto window = GlWindow::create({.width_px = 1280, .height_px = 720});  // throws cw::Error
///     while (!window->shouldClose()) {
///         window->pollEvents();
///         const InputState input = window->takeInput();
///         ... render ...
///         window->swapBuffers();
///     }
///
/// GLFW is process-wide: one GlWindow at a time (create() refuses a second one). Key codes are
/// GLFW's (GLFW_KEY_*), which the app includes to map keys to actions.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

struct GLFWwindow;

namespace cw::render {

struct WindowOptions {
    int width_px = 1280;
    int height_px = 720;
    std::string title = "citywall";
    bool visible = true;             ///< false: a hidden window whose context renders offscreen
    bool quadBufferStereo = false;   ///< ask for GL_STEREO (GLFW_STEREO); check hasQuadBufferStereo()
    bool debugContext = false;       ///< KHR_debug messages are printed to stderr
    bool vsync = true;
    /// Undecorated, at the desktop's origin: a wall's window covering all its projectors as the X
    /// server arranges them (exclusive fullscreen would take only one monitor).
    bool coverDesktop = false;
};

/// One input event as the window received it. Tools that need the order (a press, a drag and a
/// release, then a key, all between two frames) read these rather than the summary state.
struct InputEvent {
    enum class Kind { KeyPress, ButtonPress, ButtonRelease, CursorMove, Scroll };
    Kind kind = Kind::CursorMove;
    int code = 0;               ///< KeyPress: GLFW key code (pressed or auto-repeated); Button*: GLFW mouse button
    glm::dvec2 cursor_px{0.0};  ///< where the cursor was: window pixels from the upper-left corner, y down
    double scroll = 0.0;        ///< Scroll: wheel steps, positive away from the user
};

/// What happened since the previous takeInput().
struct InputState {
    static constexpr int kKeyCount = 349;   ///< GLFW_KEY_LAST + 1
    std::array<bool, kKeyCount> keyDown{};  ///< held now
    std::vector<int> keysPressed;           ///< pressed since the last takeInput (GLFW key codes, in order)
    std::array<bool, 8> mouseDown{};        ///< GLFW_MOUSE_BUTTON_1..8, held now
    glm::dvec2 cursorDelta_px{0.0};         ///< cursor motion, x right, y down
    /// Where the cursor is, 0..1 from the window's lower-left corner; nullopt while it is outside
    /// (or has not moved since the window opened).
    std::optional<glm::dvec2> cursorInWindow01;
    double scroll = 0.0;                    ///< wheel steps, positive away from the user
    bool shiftDown = false;
    std::vector<InputEvent> events;         ///< every event since the last takeInput, in order

    bool down(int key) const noexcept { return key >= 0 && key < kKeyCount && keyDown[static_cast<std::size_t>(key)]; }
    bool pressed(int key) const noexcept;
};

class GlWindow {
public:
    /// Opens the window and makes its context current on the calling thread; never null: throws
    /// cw::Error with a one-line message (no display, no GL 4.5 core, a second window) on failure.
    static std::unique_ptr<GlWindow> create(const WindowOptions& options);
    ~GlWindow();
    GlWindow(const GlWindow&) = delete;
    GlWindow& operator=(const GlWindow&) = delete;

    bool shouldClose() const noexcept;
    void requestClose() noexcept;
    void pollEvents() noexcept;
    /// Sleeps until an event arrives (or 0.1 s passes): for a minimised window, which has nothing to draw.
    void waitEvents() noexcept;
    InputState takeInput() noexcept;
    void swapBuffers() noexcept;
    void setTitle(const std::string& title) noexcept;

    /// The drawable size in pixels (differs from the window size on high-DPI screens).
    glm::ivec2 framebufferSize() const noexcept;
    /// Whether the context got a stereo (GL_STEREO) default framebuffer.
    bool hasQuadBufferStereo() const noexcept { return m_quadBufferStereo; }
    /// Joins hardware swap group 1 and binds it to swap barrier 1 (GLX_NV_swap_group: projectors
    /// of several machines, wired by a sync board, swap on the same retrace), when the display's
    /// GLX offers the extension and its barrier. false, and nothing changes, otherwise (Mesa, a
    /// GPU without a sync board): the cluster's frame lock alone then keeps the frames together.
    bool joinSwapGroup() noexcept;
    /// GL_RENDERER and GL_VERSION of the context, for logs and stats.
    std::string glRenderer() const;
    std::string glVersion() const;

    GLFWwindow* handle() const noexcept { return m_window; }

private:
    struct Callbacks;
    GlWindow() = default;

    GLFWwindow* m_window = nullptr;
    bool m_quadBufferStereo = false;
    InputState m_input;
    glm::dvec2 m_lastCursor_px{0.0};
    bool m_haveCursor = false;
};

}  // namespace cw::render
