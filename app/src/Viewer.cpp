#include "Viewer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <vector>

#include <epoxy/gl.h>
#include <nlohmann/json.hpp>

#include <cw/core/Error.h>
#include <cw/core/AtomicFile.h>
#include <cw/render/GlWindow.h>
#include <cw/render/ImageFile.h>

#include "ClusterSetup.h"
#include "DesktopControls.h"
#include "StereoDepthLog.h"
#include "WallTracking.h"

namespace cw::app {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::unique_ptr<render::GlWindow> openWindow(const ViewOptions& options, bool visible) {
    render::WindowOptions window;
    window.width_px = options.size_px.x;
    window.height_px = options.size_px.y;
    window.visible = visible;
    window.vsync = visible;
    window.quadBufferStereo = options.view.stereo == render::StereoMode::QuadBuffer;
    window.coverDesktop = visible && options.wall && options.wall->fullscreen;
    window.title = "citywall - " + options.scene.filename().string();
    return render::GlWindow::create(window);
}

std::unique_ptr<render::Renderer> createRenderer(const scene::SceneFile& scene, const ViewOptions& options) {
    render::RendererSettings settings;
    settings.stereo = options.view.stereo;
    settings.width_px = options.size_px.x;
    settings.height_px = options.size_px.y;
    settings.effects = options.effects;
    settings.timePasses = options.timePasses;
    return withContext(options.scene.string(), [&] { return render::Renderer::create(scene, settings); });
}

render::CameraPose startPose(const ViewOptions& options, const render::Renderer& renderer) {
    return options.camera.value_or(overviewPose(renderer.sceneCentre_m(), renderer.sceneRadius_m()));
}

render::GroundHeight groundOf(const render::Renderer& renderer) {
    return [&renderer](double x, double y) { return renderer.groundHeight(x, y); };
}

std::string frameName(int index, const render::WallConfig& wall, std::size_t screen) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d", index);
    if (wall.screens.size() == 1) return std::string(name) + ".png";
    return std::string(name) + "_" + wall.screens[screen].screen.name + ".png";
}

std::vector<render::Screen> screensOf(const render::WallConfig& wall) {
    std::vector<render::Screen> screens;
    for (const render::WallScreen& screen : wall.screens) screens.push_back(screen.screen);
    return screens;
}

/// The wall's trackers and --tracker specs on `clock`, or nothing when there are none.
std::unique_ptr<WallTracking> startTracking(const ViewOptions& options, const render::WallConfig& wall,
                                            const cw::Clock& clock = cw::steadyClock()) {
    if (wall.trackers.empty() && options.trackers.empty()) return nullptr;
    return std::make_unique<WallTracking>(wall, options.trackers, options.recordPath, clock);
}

/// What every screen of a frame is drawn from: its state (FrameState.h) and the landmark
/// instances that follow from it.
struct DrawnFrame {
    FrameState state;
    std::vector<render::LandmarkInstance> instances;
};

DrawnFrame drawnFrame(FrameState state, const scene::SceneFile& scene) {
    std::vector<render::LandmarkInstance> instances = landmarkInstancesOf(state, scene.dynamicLandmarks());
    return {std::move(state), std::move(instances)};
}

/// This frame: decided by `decide` in a single process or on a cluster's rank 0, received from
/// rank 0 on the others. Rank 0 draws from the decoded bytes as well, so that every rank draws
/// from exactly the same state.
DrawnFrame shareFrame(ClusterLink* cluster, std::uint64_t frame, const std::function<FrameState()>& decide, const scene::SceneFile& scene) {
    if (!cluster) return drawnFrame(decide(), scene);
    const std::size_t landmarks = scene.dynamicLandmarks().size();
    std::vector<std::uint8_t> bytes;
    if (cluster->root()) bytes = encodeFrameState(decide());
    bytes = cluster->shareState(frame, std::move(bytes), frameStateBytes(landmarks));
    return drawnFrame(decodeFrameState(bytes, landmarks), scene);
}

/// Renders screen `screen` of `frame`: the renderer's targets follow the screen's viewport size
/// (screens of one size, the usual wall, share them without reallocating).
render::FrameStats renderScreen(render::Renderer& renderer, const DrawnFrame& frame, const ViewSession& session,
                                const render::WallConfig& wall, std::size_t screen, bool probeDepth = false) {
    const render::WindowRect& viewport = wall.screens[screen].viewport;
    renderer.resize(viewport.width_px, viewport.height_px);
    renderer.setDepthProbe(probeDepth);
    return renderer.render(frameViewOf(frame.state, session.screens()[screen], screen, frame.instances, session.landmarkLabels()));
}

/// Whether the deciding process reads back the depth of the first screen it draws each frame: for
/// comfort stereo (on, or to be toggled on in a desktop window) and for the stats. A wall without
/// comfort draws exactly as before.
bool probesDepth(const ViewOptions& options) {
    const bool mayToggle = !options.headless && (!options.wall || options.wall->comfort);
    return options.view.stereo != render::StereoMode::Mono && (options.view.comfort || mayToggle || options.statsFile);
}

/// Comfort stereo's start: a frame of screen 0 drawn only to measure its depth, so that the first
/// frame shown already has its rig instead of a guess.
void settleComfort(render::Renderer& renderer, ViewSession& session, const render::WallConfig& wall) {
    renderer.resize(wall.screens[0].viewport.width_px, wall.screens[0].viewport.height_px);
    renderer.setDepthProbe(true);
    renderer.render(session.frameView(0));
    session.measureDepth(renderer.probedDepth());
}

/// The --stats file of a headless run: the frame statistics and what the run was, with the
/// cluster's times and the comfort stereo's per-frame depths where there were any.
nlohmann::json headlessStats(const ViewOptions& options, const HeadlessResult& result, const ClusterLink* cluster,
                             const StereoDepthLog* depthLog) {
    nlohmann::json stats = result.statistics.toJson();
    stats["size"] = {options.size_px.x, options.size_px.y};
    stats["stereo"] = std::string(render::toString(options.view.stereo));
    stats["effects"] = render::toString(options.effects);
    stats["gl_renderer"] = result.glRenderer;
    stats["load_ms"] = {{"read", result.read_ms}, {"upload", result.upload_ms}};
    stats["scene"] = options.scene.string();
    stats["frame_wall_ms"] = result.frameWall_ms;
    if (cluster) {
        nlohmann::json& c = stats["cluster"];
        c["ranks"] = cluster->size();
        c["state_bytes"] = result.stateBytes;
        c["states_compared"] = result.statesCompared;
        c["share_us"] = nlohmann::json::array();
        c["lock_us"] = nlohmann::json::array();
        for (const ClusterFrameTimes& t : result.cluster) {
            c["share_us"].push_back(t.shareState_us);
            c["lock_us"].push_back(t.frameLock_us);
        }
    }
    stats["materials"] = result.textures.materials;
    stats["texture_layers"] = result.textures.layers;
    stats["texture_mib"] = result.textures.mib;
    if (depthLog) stats["stereo_depth"] = depthLog->toJson();
    return stats;
}

}  // namespace

render::WallConfig wallOf(const ViewOptions& options, glm::ivec2 windowSize_px) {
    render::WallConfig wall = options.wall ? *options.wall : render::desktopWall(windowSize_px.x, windowSize_px.y);
    if (options.headTarget) wall.headTarget = *options.headTarget;
    if (options.handTarget) wall.handTarget = *options.handTarget;
    return wall;
}

LoadedScene loadScene(const std::filesystem::path& path) {
    const Clock::time_point start = Clock::now();
    scene::SceneFile scene = scene::SceneFile::open(path);
    return {std::move(scene), msSince(start)};
}

HeadlessResult runHeadless(const ViewOptions& options) {
    std::optional<render::CameraPath> path;
    if (options.cameraPath) path = render::loadCameraPath(*options.cameraPath);
    int frames = options.frames;
    if (frames <= 0) frames = path ? static_cast<int>(std::ceil(path->duration_s() * options.fps)) + 1 : 1;
    HeadlessResult result;
    auto window = openWindow(options, false);
    result.glRenderer = window->glRenderer();
    LoadedScene loaded = loadScene(options.scene);
    result.read_ms = loaded.read_ms;
    const Clock::time_point uploadStart = Clock::now();
    auto renderer = createRenderer(loaded.scene, options);
    glFinish();
    result.upload_ms = msSince(uploadStart);
    result.textures = renderer->textureStats();


    const render::WallConfig wall = wallOf(options, options.size_px);
    const std::unique_ptr<ClusterLink> cluster = joinCluster(options, wall, loaded.scene);
    const bool decides = !cluster || cluster->root();
    ViewSession session(loaded.scene, options.view, groundOf(*renderer));
    session.setWall(screensOf(wall), wall.defaultHead);
    session.jumpTo(path ? path->at(path->startTime_s()) : startPose(options, *renderer));
    if (options.pointer_px && !options.wall) {
        session.setPointer(glm::dvec2(options.pointer_px->x / options.size_px.x, 1.0 - options.pointer_px->y / options.size_px.y));
    }
    // Headless frames are simulated time: the trackers run on it, and each frame waits for the
    // replays to catch up, so that a run with a replayed head is the same every time (and on
    // every node of a cluster run, bit for bit).
    ManualClock frameClock;
    const double clockStart_s = frameClock.now_s();
    std::unique_ptr<WallTracking> tracking = decides ? startTracking(options, wall, frameClock) : nullptr;
    const bool probe = decides && probesDepth(options);
    if (probe && session.comfort()) settleComfort(*renderer, session, wall);
    StereoDepthLog depthLog;

    // Only now that the scene, the renderer and the trackers stand: a run that fails before leaves
    // nothing behind.
    if (options.outDirectory) std::filesystem::create_directories(*options.outDirectory);

    if (cluster) result.stateBytes = frameStateBytes(loaded.scene.dynamicLandmarks().size());
    const double dt_s = 1.0 / options.fps;
    for (int frame = 0; frame < frames; ++frame) {
        const Clock::time_point frameStart = Clock::now();
        const double t_s = frame * dt_s;
        const double step_s = frame == 0 ? 0.0 : dt_s;
        const auto decide = [&] {
            std::string status;
            render::NavigationInput input;
            if (tracking) {
                frameClock.set(clockStart_s + t_s);
                tracking->awaitPlayback();
                const TrackedFrame tracked = tracking->update();
                session.setHead(tracked.head);
                input = tracked.navigation;
                status = tracked.status;
            }
            if (path) session.advanceTo(path->at(path->startTime_s() + t_s), step_s);
            else session.advance(input, step_s);
            FrameState state = session.frameState(static_cast<std::uint64_t>(frame), t_s, effectBits(options.effects), status);
            state.stop = frame + 1 == frames;
            return state;
        };
        const DrawnFrame drawn = shareFrame(cluster.get(), static_cast<std::uint64_t>(frame), decide, loaded.scene);
        const std::vector<std::size_t> own = ownScreens(wall, cluster.get());
        for (const std::size_t screen : own) {
            const Clock::time_point start = Clock::now();
            const bool measured = probe && screen == own.front();
            const render::FrameStats stats = renderScreen(*renderer, drawn, session, wall, screen, measured);
            glFinish();
            result.statistics.add(msSince(start), stats);
            if (measured) {
                const render::DepthImage depth = renderer->probedDepth();
                session.measureDepth(depth);
                depthLog.add(stereoDepthOf(drawn.state, session.screens()[screen], depth));
            }
            if (options.outDirectory) {
                render::writeImage(*options.outDirectory / frameName(frame, wall, screen), renderer->readComposed());
            }
        }
        if (cluster) {
            cluster->frameLock(drawn.state.frame, frameStateHash(drawn.state));
            result.cluster.push_back(cluster->lastTimes());
            result.statesCompared = cluster->statesCompared();
        }
        result.frameWall_ms.push_back(msSince(frameStart));
    }
    if (tracking) tracking->finishRecording();
    if (options.statsFile && decides)
        writeFileAtomically(*options.statsFile, headlessStats(options, result, cluster.get(), probe ? &depthLog : nullptr).dump(2) + "\n");
    return result;
}

namespace {

/// Rank 0's (or a single process's) side of a window frame: input, trackers and navigation into
/// the frame state. Other ranks of a cluster never run it.
class InteractiveDecider {
public:
    InteractiveDecider(const ViewOptions& options, render::GlWindow& window, ViewSession& session, const render::WallConfig& wall,
                       const render::CameraPose& start)
        : m_options(options), m_window(window), m_session(session), m_start(start), m_tracking(startTracking(options, wall)) {
        // Where C switches the stereo, the first seconds say which one is on.
        if (options.view.stereo != render::StereoMode::Mono && (!options.wall || options.wall->comfort)) noticeStereo();
    }

    /// Commits the trackers' recording (--record). \throws cw::Error when it cannot.
    void finish() {
        if (m_tracking) m_tracking->finishRecording();
    }

    FrameState decide(std::uint64_t frame, const DesktopInput& input, glm::ivec2 size, bool last) {
        if (input.actions.quit) m_window.requestClose();
        if (input.actions.showLoa) m_session.setFixedLoa(input.actions.showLoa);
        if (input.actions.autoLoa) m_session.setFixedLoa(std::nullopt);
        if (input.actions.mode) m_session.setMode(*input.actions.mode);
        if (input.actions.resetCamera) m_session.jumpTo(m_start);
        // On the desktop the window is screen 0; a wall's window spans several.
        const bool desktop = !m_options.wall;
        if (input.actions.toggleComfort && (desktop || m_options.wall->comfort)) {
            m_session.setComfort(!m_session.comfort());
            noticeStereo();
        }
        m_session.setPointer(desktop ? input.pointer01 : std::nullopt);
        if (desktop && size != m_size && size.x > 0 && size.y > 0) {
            const render::WallConfig wall = wallOf(m_options, size);
            m_session.setWall(screensOf(wall), wall.defaultHead);
        }
        m_size = size;
        const Clock::time_point frameStart = Clock::now();
        // A stall (window drag, breakpoint) must not fling the camera: at most 0.1 s per frame.
        m_dt_s = std::min(std::chrono::duration<double>(frameStart - m_last).count(), 0.1);
        m_last = frameStart;
        render::NavigationInput navigation = input.navigation;
        std::string status;
        if (m_tracking) {
            const TrackedFrame tracked = m_tracking->update();
            m_session.setHead(tracked.head);
            status = tracked.status;
            navigation = combined(navigation, tracked.navigation);
            if (tracked.actions.nextMode) m_session.setMode(nextMode(m_session.navigator().mode()));
            if (status != m_lastStatus && !m_options.quiet && !status.empty()) std::fprintf(stderr, "citywall: %s\n", status.c_str());
            m_lastStatus = status;
        }
        m_session.advance(navigation, m_dt_s);
        m_elapsed_s += m_dt_s;
        if (status.empty() && m_elapsed_s < m_noticeUntil_s) status = m_notice;
        FrameState state = m_session.frameState(frame, m_elapsed_s, effectBits(m_options.effects), status);
        state.stop = last || m_window.shouldClose();
        return state;
    }

    double dt_s() const noexcept { return m_dt_s; }

private:
    void noticeStereo() {
        m_notice = m_session.comfort() ? "Comfort stereo: depth kept within the disparity budget (C: the physical eyes)"
                                       : "Physical stereo: the eyes' own separation, zero parallax on the screen (C: comfort)";
        m_noticeUntil_s = m_elapsed_s + 3.0;
    }

    const ViewOptions& m_options;
    render::GlWindow& m_window;
    ViewSession& m_session;
    render::CameraPose m_start;
    std::unique_ptr<WallTracking> m_tracking;
    glm::ivec2 m_size{0};
    Clock::time_point m_last = Clock::now();
    double m_dt_s = 0.0, m_elapsed_s = 0.0;
    std::string m_lastStatus;
    std::string m_notice;  ///< shown in the status line for a while after a toggle
    double m_noticeUntil_s = 0.0;
};

void showTitle(render::GlWindow& window, const ViewOptions& options, const ViewSession& session, const FrameState& state,
               double dt_s, const render::FrameStats& stats) {
    char title[256];
    const char* stereo = state.stereo == render::StereoMode::Mono ? "" : state.comfort ? ", comfort stereo" : ", physical stereo";
    std::snprintf(title, sizeof title, "citywall - %s - %s, LOA %u%s%s - %.1f ms, %u draws, %.2f M triangles",
                  options.scene.filename().c_str(), std::string(render::toString(session.navigator().mode())).c_str(), state.loaTo,
                  session.fixedLoa() ? "" : " (auto)", stereo, dt_s * 1000.0, stats.drawCalls, stats.triangles / 1e6);
    window.setTitle(title);
}

}  // namespace

int runInteractive(const ViewOptions& options) {
    auto window = openWindow(options, true);
    if (options.view.stereo == render::StereoMode::QuadBuffer && !window->hasQuadBufferStereo())
        throw Error("--stereo quad-buffer: this display offers no GL_STEREO visual (" + window->glRenderer() +
                                 "); use side-by-side, top-bottom or anaglyph");
    LoadedScene loaded = loadScene(options.scene);
    auto renderer = createRenderer(loaded.scene, options);
    ViewSession session(loaded.scene, options.view, groundOf(*renderer));
    const render::CameraPose start = startPose(options, *renderer);
    glm::ivec2 size = window->framebufferSize();
    const render::WallConfig wall = wallOf(options, size);
    const std::unique_ptr<ClusterLink> cluster = joinCluster(options, wall, loaded.scene);
    // Projectors wired to a sync board then swap on the same retrace, not just the same frame.
    const bool swapGroup = cluster && window->joinSwapGroup();
    if (cluster && !options.quiet)
        std::fprintf(stderr, "citywall: rank %d: %s\n", cluster->rank(),
                     swapGroup ? "joined hardware swap group 1 (GLX_NV_swap_group)"
                               : "no GLX_NV_swap_group here: the frame lock alone keeps the swaps together");
    session.setWall(screensOf(wall), wall.defaultHead);
    session.jumpTo(start);
    const bool probe = (!cluster || cluster->root()) && probesDepth(options);
    if (probe && session.comfort()) settleComfort(*renderer, session, wall);
    std::optional<InteractiveDecider> decider;
    if (!cluster || cluster->root()) decider.emplace(options, *window, session, wall, start);
    if (!options.quiet && decider) std::fprintf(stderr, "citywall: %s\n%s", window->glRenderer().c_str(), desktopKeyHelp().c_str());

    double titleTimer_s = 0.0;
    for (std::uint64_t frame = 0;; ++frame) {
        // Minimised (an empty drawable): sleep until something happens instead of spinning; a
        // cluster's ranks keep the frame lock instead.
        if (const glm::ivec2 drawable = window->framebufferSize(); !cluster && (drawable.x <= 0 || drawable.y <= 0)) window->waitEvents();
        window->pollEvents();
        const DesktopInput input = mapDesktopInput(window->takeInput());  // a cluster's other ranks drop theirs
        size = window->framebufferSize();
        const bool last = options.frames > 0 && frame + 1 >= static_cast<std::uint64_t>(options.frames);
        const DrawnFrame drawn = shareFrame(cluster.get(), frame, [&] { return decider->decide(frame, input, size, last); }, loaded.scene);
        // The wall's viewports are in its window's pixels; a window manager that gave another size
        // scales them along. The desktop's one screen follows the window.
        const render::WallConfig shown = options.wall ? wall : wallOf(options, size);
        const double sx = static_cast<double>(size.x) / shown.windowWidth_px;
        const double sy = static_cast<double>(size.y) / shown.windowHeight_px;
        render::FrameStats stats;
        if (size.x > 0 && size.y > 0) {
            const std::vector<std::size_t> own = ownScreens(shown, cluster.get());
            for (const std::size_t screen : own) {
                stats = renderScreen(*renderer, drawn, session, shown, screen, probe && screen == own.front());
                const render::Viewport v = shown.screens[screen].viewport.toViewport(shown.windowHeight_px);
                const render::Viewport scaled{static_cast<int>(std::lround(v.x_px * sx)), static_cast<int>(std::lround(v.y_px * sy)),
                                              static_cast<int>(std::lround(v.width_px * sx)), static_cast<int>(std::lround(v.height_px * sy))};
                renderer->present(scaled, window->hasQuadBufferStereo());
            }
        }
        if (cluster) {
            glFinish();  // the frame lock: every rank has drawn its screens before any swaps
            cluster->frameLock(drawn.state.frame, frameStateHash(drawn.state));
        }
        window->swapBuffers();
        // After the swap the GPU is usually done with the probe's copy: read without a stall.
        if (probe) session.measureDepth(renderer->probedDepth());
        const double dt_s = decider ? decider->dt_s() : 0.0;
        titleTimer_s += dt_s;
        if (decider && titleTimer_s > 0.5) {
            titleTimer_s = 0.0;
            showTitle(*window, options, session, drawn.state, dt_s, stats);
        }
        if (drawn.state.stop) break;
    }
    if (decider) decider->finish();
    return 0;
}

}  // namespace cw::app
