// `citywall texture pick` as a user drives it: the real executable in a window under Xvfb, with
// real X input events (XTest) moving the pointer onto a corner handle, dragging it, and pressing
// keys. Every wait blocks on a condition (poll on the process's pidfd and an inotify watch of its log), with a
// generous deadline for slow machines.

#include <poll.h>
#include <sys/inotify.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "CitywallRunner.h"
#include "SyntheticFacade.h"
#include "TestData.h"

// Last: Xlib's macros (None, COUNT, Status, ...) would break the C++ headers above.
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XTest.h>
#include <X11/keysym.h>

namespace cw::test {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::seconds kDeadline{120};

std::string readText(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The citywall executable running in the background, its output going to a log file.
class CitywallProcess {
public:
    CitywallProcess(const std::vector<std::string>& arguments, fs::path log) : m_log(std::move(log)) {
        m_pid = ::fork();
        if (m_pid == 0) {
            std::FILE* out = std::freopen(m_log.c_str(), "w", stdout);
            if (!out || ::dup2(::fileno(stdout), STDERR_FILENO) < 0) ::_exit(127);
            std::vector<char*> argv{const_cast<char*>(CW_CITYWALL_EXE)};
            for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
            argv.push_back(nullptr);
            ::execv(CW_CITYWALL_EXE, argv.data());
            ::_exit(127);
        }
        // Woken by the kernel, never by a timer: the pidfd becomes readable when the process
        // ends, the inotify descriptor when it writes to its log (which freopen created).
        m_pidfd = static_cast<int>(::syscall(SYS_pidfd_open, m_pid, 0));
        m_inotify = ::inotify_init1(IN_CLOEXEC);
        if (m_inotify >= 0) ::inotify_add_watch(m_inotify, m_log.parent_path().c_str(), IN_MODIFY | IN_CREATE);
    }
    ~CitywallProcess() {
        if (m_pid > 0 && !m_exitCode) {
            ::kill(m_pid, SIGKILL);
            ::waitpid(m_pid, nullptr, 0);
        }
        if (m_pidfd >= 0) ::close(m_pidfd);
        if (m_inotify >= 0) ::close(m_inotify);
    }
    CitywallProcess(const CitywallProcess&) = delete;
    CitywallProcess& operator=(const CitywallProcess&) = delete;

    std::string log() const { return readText(m_log); }

    // The first log line matching `pattern` (its groups), once it is there; nothing by the deadline
    // or when the process ended without it.
    std::optional<std::smatch> awaitLine(const std::regex& pattern) {
        const auto deadline = Clock::now() + kDeadline;
        while (Clock::now() < deadline) {
            m_text = log();
            std::smatch match;
            if (std::regex_search(m_text, match, pattern)) return match;
            if (exited()) return std::nullopt;
            awaitEvent(deadline);
        }
        return std::nullopt;
    }

    std::optional<int> awaitExit() {
        const auto deadline = Clock::now() + kDeadline;
        while (Clock::now() < deadline && !exited()) awaitEvent(deadline);
        return m_exitCode;
    }

private:
    // Blocks until the process ends or its log's folder changes, or the deadline passes.
    void awaitEvent(Clock::time_point deadline) {
        pollfd fds[2] = {{m_pidfd, POLLIN, 0}, {m_inotify, POLLIN, 0}};
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (::poll(fds, 2, static_cast<int>(std::max<long long>(0, left))) > 0 && (fds[1].revents & POLLIN)) {
            char events[4096];
            [[maybe_unused]] const ssize_t drained = ::read(m_inotify, events, sizeof events);
        }
    }

    bool exited() {
        if (m_exitCode) return true;
        int status = 0;
        if (::waitpid(m_pid, &status, WNOHANG) != m_pid) return false;
        m_exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return true;
    }

    fs::path m_log;
    pid_t m_pid = -1;
    int m_pidfd = -1, m_inotify = -1;
    std::optional<int> m_exitCode;
    std::string m_text;  // what awaitLine's match points into
};

// A connection to the X server with XTest, and the picker's window on it.
class XInput {
public:
    XInput() : m_display(XOpenDisplay(nullptr), XCloseDisplay) {}
    bool connected() const { return m_display != nullptr; }
    bool hasXTest() const {
        int event = 0, error = 0, major = 0, minor = 0;
        return XTestQueryExtension(m_display.get(), &event, &error, &major, &minor);
    }

    // The top-level window whose WM_NAME starts with `title`, and its origin on the root window.
    // Asked once the picker has said its first frame is up: the window is mapped by then.
    std::optional<glm::ivec2> findWindow(const std::string& title) {
        const std::optional<Window> window = find(DefaultRootWindow(m_display.get()), title);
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
    // Keys go to the focused window; without a window manager nobody else gives it focus.
    void focus() { XSetInputFocus(m_display.get(), m_window, RevertToParent, CurrentTime), sync(); }

private:
    void sync() { XSync(m_display.get(), False); }

    std::optional<Window> find(Window parent, const std::string& title) {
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
                if (std::string(name).starts_with(title) && XGetWindowAttributes(m_display.get(), children[i], &attributes) &&
                    attributes.map_state == IsViewable)
                    return children[i];
            }
            if (const std::optional<Window> below = find(children[i], title)) return below;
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

// Where the picker put the photo: "scale S offset X Y", printed once its first frame is up.
struct ShownView {
    double scale = 0.0;
    glm::dvec2 offset_px{0.0};
    glm::ivec2 screenOf(glm::dvec2 image_px) const {
        const glm::dvec2 s = image_px * scale + offset_px;
        return {static_cast<int>(std::lround(s.x)), static_cast<int>(std::lround(s.y))};
    }
};

std::optional<ShownView> awaitView(CitywallProcess& pick) {
    const std::optional<std::smatch> line = pick.awaitLine(std::regex(R"(scale (\S+) offset (\S+) (\S+))"));
    if (!line) return std::nullopt;
    return ShownView{std::stod((*line)[1]), {std::stod((*line)[2]), std::stod((*line)[3])}};
}

// The picker's first frame is up, its window found and given the keyboard.
struct ShownPick {
    ShownView view;
    glm::ivec2 window_px;  // its origin on the root window
};

std::optional<ShownPick> awaitPick(CitywallProcess& pick, XInput& x) {
    const std::optional<ShownView> view = awaitView(pick);
    if (!view) return std::nullopt;
    const std::optional<glm::ivec2> window = x.findWindow("citywall texture pick");
    if (!window) return std::nullopt;
    x.focus();
    return ShownPick{*view, *window};
}

struct Scene {
    fs::path dir, photo, graph;
    std::array<cv::Point2d, 4> truth_px;
};

// A synthetic facade photo and a graph load -> rectify (with `corners`) -> save.
Scene writeScene(const std::string& name, const std::string& corners) {
    Scene scene;
    scene.dir = scratchDirectory(name);
    const SyntheticFacade facade = drawSyntheticFacade(cv::imread((testDataRoot() / "textures/Facade005/Facade005_Color.jpg").string()),
                                                       cv::Size(1600, 1200), kLookingUpQuad_px);
    scene.photo = scene.dir / "photo.png";
    EXPECT_TRUE(cv::imwrite(scene.photo.string(), facade.bgr));
    scene.truth_px = facade.corners_px;
    scene.graph = scene.dir / "graph.json";
    std::ofstream(scene.graph) << R"({"nodes": [
    {"id": "photo", "op": "load", "file": "photo.png"},
    {"id": "front", "op": "rectify", "input": "photo", )" << corners << R"("size_m": [8, 10], "px_per_m": 20},
    {"id": "out", "op": "save", "input": "front", "file": "front.png"}]})";
    return scene;
}

const std::string kStartCorners = R"("corners_px": [[500, 300], [1100, 300], [1100, 900], [500, 900]], )";

std::vector<std::string> pickArguments(const Scene& scene) {
    return {"texture", "pick", scene.photo.string(), "--graph", scene.graph.string(), "--node", "front", "--window-size", "1000x750"};
}

// Presses on the screen point `from` (window pixels), moves by `by` in four steps, releases.
void drag(XInput& x, glm::ivec2 window, glm::ivec2 from, glm::ivec2 by) {
    x.moveTo(window + from);
    x.button(true);
    for (int step = 1; step <= 4; ++step) x.moveTo(window + from + by * step / 4);
    x.button(false);
}

TEST(TexturePickCommand, DraggingACornerWritesItIntoTheGraph) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Facade005/Facade005_Color.jpg");
    CW_REQUIRE_XTEST(x);
    const Scene scene = writeScene("TexturePick.Drag", kStartCorners);
    CitywallProcess pick(pickArguments(scene), scene.dir / "pick.log");
    const std::optional<ShownPick> shown = awaitPick(pick, x);
    ASSERT_TRUE(shown) << pick.log();
    // The upper-right corner, 40 px right and 24 down on screen.
    drag(x, shown->window_px, shown->view.screenOf({1100, 300}), {40, 24});
    x.key(XK_Return);
    ASSERT_EQ(pick.awaitExit(), std::optional<int>(0)) << pick.log();

    const nlohmann::json corners = readJson(scene.graph)["nodes"][1]["corners_px"];
    EXPECT_NEAR(corners[1][0].get<double>(), 1100.0 + 40.0 / shown->view.scale, 0.1) << corners;
    EXPECT_NEAR(corners[1][1].get<double>(), 300.0 + 24.0 / shown->view.scale, 0.1) << corners;
    EXPECT_EQ(corners[0], nlohmann::json::parse("[500.0, 300.0]"));
    EXPECT_EQ(corners[2], nlohmann::json::parse("[1100.0, 900.0]"));
    const RunResult run = runCitywall("texture run " + quoted(scene.graph.string()), scene.dir);
    EXPECT_EQ(run.exitCode, 0) << run.output;
    EXPECT_TRUE(fs::exists(scene.dir / "front.png"));
}

TEST(TexturePickCommand, EscapeLeavesTheGraphAsItWas) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Facade005/Facade005_Color.jpg");
    CW_REQUIRE_XTEST(x);
    const Scene scene = writeScene("TexturePick.Escape", kStartCorners);
    const std::string before = readText(scene.graph);
    CitywallProcess pick(pickArguments(scene), scene.dir / "pick.log");
    const std::optional<ShownPick> shown = awaitPick(pick, x);
    ASSERT_TRUE(shown) << pick.log();
    drag(x, shown->window_px, shown->view.screenOf({500, 900}), {-30, 30});
    x.key(XK_Escape);
    EXPECT_EQ(pick.awaitExit(), std::optional<int>(2)) << pick.log();
    EXPECT_EQ(readText(scene.graph), before);
}

double worstError_px(const nlohmann::json& corners, const std::array<cv::Point2d, 4>& truth) {
    double worst = 0.0;
    for (std::size_t i = 0; i < 4; ++i)
        worst = std::max(worst, std::hypot(corners[i][0].get<double>() - truth[i].x, corners[i][1].get<double>() - truth[i].y));
    return worst;
}

TEST(TexturePickCommand, PProposesTheFacadesQuad) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Facade005/Facade005_Color.jpg");
    CW_REQUIRE_XTEST(x);
    const Scene scene = writeScene("TexturePick.Propose", kStartCorners);
    CitywallProcess pick(pickArguments(scene), scene.dir / "pick.log");
    ASSERT_TRUE(awaitPick(pick, x)) << pick.log();
    x.key(XK_p);
    x.key(XK_Return);
    ASSERT_EQ(pick.awaitExit(), std::optional<int>(0)) << pick.log();
    const nlohmann::json corners = readJson(scene.graph)["nodes"][1]["corners_px"];
    EXPECT_LT(worstError_px(corners, scene.truth_px), 3.0) << corners;
}

TEST(TexturePickCommand, WithoutAGraphItStartsFromTheProposalAndPrintsTheCorners) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Facade005/Facade005_Color.jpg");
    CW_REQUIRE_XTEST(x);
    const Scene scene = writeScene("TexturePick.Print", kStartCorners);
    CitywallProcess pick({"texture", "pick", scene.photo.string(), "--window-size", "800x600"}, scene.dir / "pick.log");
    ASSERT_TRUE(awaitPick(pick, x)) << pick.log();
    x.key(XK_Return);
    ASSERT_EQ(pick.awaitExit(), std::optional<int>(0)) << pick.log();
    const std::optional<std::smatch> line = pick.awaitLine(std::regex(R"(\{"corners_px": .*\})"));
    ASSERT_TRUE(line) << pick.log();
    EXPECT_LT(worstError_px(nlohmann::json::parse(line->str())["corners_px"], scene.truth_px), 3.0) << line->str();
}

}  // namespace
}  // namespace cw::test
