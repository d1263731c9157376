#pragma once
// The citywall executable driven as a user drives it, for the window tests under Xvfb: the process
// in the background with its output in a log, and real X input events (XTest). Every wait blocks
// on a condition (poll on the process's pidfd and an inotify watch of its log), with a generous
// deadline for slow machines. Include it last: Xlib's macros (None, COUNT, Status, ...) would
// break C++ headers after it.
//
// Used by TexturePickCommandGLTest.cpp and ModelMarkCommandGLTest.cpp.

#include <poll.h>
#include <sys/inotify.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <gtest/gtest.h>

#include "BackgroundProcess.h"
#include "TestData.h"

#include <X11/Xlib.h>
#include <X11/Xatom.h>
#include <X11/Xutil.h>
#include <X11/extensions/XTest.h>
#include <X11/keysym.h>

namespace cw::test {

// A connection to the X server with XTest, and the window under test on it.
class XInput {
public:
    XInput() : m_display(XOpenDisplay(nullptr), XCloseDisplay) {}
    bool connected() const { return m_display != nullptr; }
    bool hasXTest() const {
        int event = 0, error = 0, major = 0, minor = 0;
        return XTestQueryExtension(m_display.get(), &event, &error, &major, &minor);
    }

    // The top-level window whose WM_NAME starts with `title` and that process `pid` owns
    // (_NET_WM_PID, which GLFW sets), and its origin on the root window: a window of the same title
    // left by another run gets none of the events. Asked once the program has said its first
    // frame is up: the window is mapped by then.
    std::optional<glm::ivec2> findWindow(const std::string& title, pid_t pid) {
        const std::optional<Window> window = find(DefaultRootWindow(m_display.get()), title, pid);
        if (!window) return std::nullopt;
        m_window = *window;
        int x = 0, y = 0;
        Window child = 0;
        XTranslateCoordinates(m_display.get(), m_window, DefaultRootWindow(m_display.get()), 0, 0, &x, &y, &child);
        return glm::ivec2(x, y);
    }

    void moveTo(glm::ivec2 root_px) { XTestFakeMotionEvent(m_display.get(), -1, root_px.x, root_px.y, CurrentTime), sync(); }
    void button(bool down) { XTestFakeButtonEvent(m_display.get(), 1, down ? True : False, CurrentTime), sync(); }
    void key(KeySym symbol) {
        const KeyCode code = XKeysymToKeycode(m_display.get(), symbol);
        XTestFakeKeyEvent(m_display.get(), code, True, CurrentTime);
        XTestFakeKeyEvent(m_display.get(), code, False, CurrentTime);
        sync();
    }
    // Keys go to the focused window; without a window manager nobody else gives it focus. Raised
    // too, so that the pointer's events reach it and no other window where they overlap.
    void focus() {
        XRaiseWindow(m_display.get(), m_window);
        XSetInputFocus(m_display.get(), m_window, RevertToParent, CurrentTime);
        sync();
    }

private:
    void sync() { XSync(m_display.get(), False); }

    std::optional<pid_t> ownerOf(Window window) {
        const Atom property = XInternAtom(m_display.get(), "_NET_WM_PID", True);
        if (property == 0) return std::nullopt;
        Atom type = 0;
        int format = 0;
        unsigned long count = 0, after = 0;
        unsigned char* data = nullptr;
        if (XGetWindowProperty(m_display.get(), window, property, 0, 1, False, XA_CARDINAL, &type, &format, &count, &after, &data) != Success ||
            !data)
            return std::nullopt;
        const std::unique_ptr<unsigned char, int (*)(void*)> owned(data, XFree);
        if (format != 32 || count != 1) return std::nullopt;
        return static_cast<pid_t>(*reinterpret_cast<unsigned long*>(data));  // Xlib hands 32-bit items as longs
    }

    std::optional<Window> find(Window parent, const std::string& title, pid_t pid) {
        Window root = 0, parentOfParent = 0;
        Window* children = nullptr;
        unsigned count = 0;
        if (!XQueryTree(m_display.get(), parent, &root, &parentOfParent, &children, &count)) return std::nullopt;
        const std::unique_ptr<Window, int (*)(void*)> owned(children, XFree);
        for (unsigned i = 0; i < count; ++i) {
            char* name = nullptr;
            if (XFetchName(m_display.get(), children[i], &name) && name) {
                const std::unique_ptr<char, int (*)(void*)> ownedName(name, XFree);
                XWindowAttributes attributes{};
                if (std::string(name).starts_with(title) && ownerOf(children[i]) == pid &&
                    XGetWindowAttributes(m_display.get(), children[i], &attributes) && attributes.map_state == IsViewable)
                    return children[i];
            }
            if (const std::optional<Window> below = find(children[i], title, pid)) return below;
        }
        return std::nullopt;
    }

    std::unique_ptr<Display, int (*)(Display*)> m_display;
    Window m_window = 0;
};

#define CW_REQUIRE_XTEST(x)                                                                        \
    CW_REQUIRE_DISPLAY();                                                                          \
    XInput x;                                                                                      \
    ASSERT_TRUE(x.connected()) << "cannot open DISPLAY " << std::getenv("DISPLAY");                \
    ASSERT_TRUE(x.hasXTest()) << "the X server has no XTEST extension"

// Where the program put the photo: "scale S offset X Y", printed once its first frame is up.
struct ShownView {
    double scale = 0.0;
    glm::dvec2 offset_px{0.0};
    glm::ivec2 screenOf(glm::dvec2 image_px) const {
        const glm::dvec2 s = image_px * scale + offset_px;
        return {static_cast<int>(std::lround(s.x)), static_cast<int>(std::lround(s.y))};
    }
};

inline std::optional<ShownView> awaitView(CitywallProcess& process) {
    const std::optional<std::smatch> line = process.awaitLine(std::regex(R"(scale (\S+) offset (\S+) (\S+))"));
    if (!line) return std::nullopt;
    return ShownView{std::stod((*line)[1]), {std::stod((*line)[2]), std::stod((*line)[3])}};
}

// The program's first frame is up, and its window (titled `title`, of this process) found and
// given the keyboard.
struct ShownWindow {
    ShownView view;
    glm::ivec2 window_px;  // its origin on the root window
};

inline std::optional<ShownWindow> awaitWindow(CitywallProcess& process, XInput& x, const std::string& title) {
    const std::optional<ShownView> view = awaitView(process);
    if (!view) return std::nullopt;
    const std::optional<glm::ivec2> window = x.findWindow(title, process.pid());
    if (!window) return std::nullopt;
    x.focus();
    return ShownWindow{*view, *window};
}

// Presses on the screen point `from` (window pixels), moves by `by` in four steps, releases.
inline void drag(XInput& x, glm::ivec2 window, glm::ivec2 from, glm::ivec2 by) {
    x.moveTo(window + from);
    x.button(true);
    for (int step = 1; step <= 4; ++step) x.moveTo(window + from + by * step / 4);
    x.button(false);
}

}  // namespace cw::test
