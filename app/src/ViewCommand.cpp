#include "Commands.h"

#include <cw/core/Error.h>
#include "DesktopControls.h"
#include "Viewer.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include <cw/render/ComfortStereo.h>

namespace cw::app {
namespace {

glm::ivec2 parseSize(const std::string& text) {
    int width = 0;
    int height = 0;
    char x = 0;
    char rest = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &rest) != 3 || (x != 'x' && x != 'X') || width <= 0 ||
        height <= 0 || width > 16384 || height > 16384)
        throw Error("--size '" + text + "': expected WIDTHxHEIGHT in pixels, e.g. 1920x1080");
    return {width, height};
}

std::optional<std::uint32_t> parseLoa(const std::string& text) {
    if (text == "auto") return std::nullopt;
    try {
        std::size_t used = 0;
        const int level = std::stoi(text, &used);
        if (used == text.size() && level >= 0) return static_cast<std::uint32_t>(level);
    } catch (const std::exception&) {
    }
    throw Error("--loa '" + text + "': expected a level (0 the city as it is, 1, 2, ...) or auto");
}

}  // namespace

CommandRunner addViewCommand(CLI::App& parent) {
    CLI::App* view = parent.add_subcommand("view", "Show a baked scene (.cwscene) in a window, or headless into PNG frames");
    struct Raw {
        ViewOptions options;
        std::string loa = "auto";
        std::string stereo = "mono";
        std::string mode = "fly";
        std::string camera;
        std::string effects = "all";
        std::string size = "1280x720";
        std::string outDirectory;
        std::string statsFile;
        std::string cameraPath;
        std::string pointer;
        std::string wall;
        std::string record;
        std::string headTarget;
        std::string handTarget;
        std::string stereoDepth;
        std::string disparityBudget = "-1,2";
        bool helpKeys = false;
        double clusterTimeout_s = 2.0;
    };
    auto raw = std::make_shared<Raw>();
    view->add_option("scene", raw->options.scene, "Scene file written by `citywall preprocess` (required)");
    view->add_option("--loa", raw->loa, "Level of abstraction to show: 0 (the city as it is), 1, 2, ... or auto (from the camera height)")
        ->capture_default_str();
    view->add_option("--stereo", raw->stereo, "mono, side-by-side, top-bottom, anaglyph or quad-buffer")->capture_default_str();
    view->add_option("--mode", raw->mode, "Navigation: fly, walk or giant")->capture_default_str();
    view->add_option("--camera", raw->camera, "Start view x,y,z,yaw,pitch (city metres, degrees; yaw 0 = north, 90 = east)");
    view->add_option("--effects", raw->effects,
                     "all, none, or a list of shadows,ssao,sky,fog,tonemap,fxaa,legend (a leading - removes one from all)")
        ->capture_default_str();
    view->add_option("--ipd", raw->options.view.ipd_m, "Eye separation, metres")->capture_default_str();
    view->add_option("--stereo-depth", raw->stereoDepth,
                     "comfort (zero parallax at the focus, depth within --disparity-budget; the default without a wall file) or "
                     "physical (the eyes' own separation, as head tracking needs; a wall's default unless it says \"comfort\": true)");
    view->add_option("--disparity-budget", raw->disparityBudget,
                     "Comfort stereo: MIN,MAX screen disparity in percent of the eye's image width (negative: in front)")
        ->capture_default_str();
    view->add_option("--size", raw->size, "Window or frame size WIDTHxHEIGHT")->capture_default_str();
    view->add_flag("--headless", raw->options.headless, "Render offscreen (a hidden window; works under Xvfb) instead of a window");
    view->add_option("--frames", raw->options.frames,
                     "Frames to render: headless, default 1 or the camera path's length; in a window, quit after that many");
    view->add_option("--fps", raw->options.fps, "Headless: simulated frame rate for the camera path and the blends")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 1000.0));
    view->add_option("--out", raw->outDirectory, "Headless: write the composed frames as DIR/000000.png, ...");
    view->add_option("--stats", raw->statsFile, "Headless: write frame times, draw calls and triangles as JSON");
    view->add_option("--pointer", raw->pointer,
                     "Headless: the mouse at X,Y pixels of the frame (from its top-left corner); the legend names the "
                     "dynamic landmark under it, as the window's does under the cursor");
    view->add_option("--camera-path", raw->cameraPath, "Headless: a camera path JSON file ({\"keys\": [{\"t\", \"position\", \"yaw_deg\", \"pitch_deg\"}]})");
    view->add_option("--wall", raw->wall,
                     "Wall file (JSON: screens pa/pb/pc + viewports, eye separation, stereo, trackers, head target; "
                     "see render/README.md); sets the window size, stereo and eye separation unless given here");
    view->add_option("--tracker", raw->options.trackers,
                     "A tracker to read, besides the wall's (repeatable): dtrack:udp://:5000, opentrack:udp://:4242, "
                     "spacemouse, apriltag:/dev/video0?tag_size=0.04&camera=camera.json, replay:FILE.csv");
    view->add_option("--head-target", raw->headTarget,
                     "The tracked target that is the head (default: the wall's; without a wall: head for opentrack "
                     "and apriltag, body0 for dtrack)");
    view->add_option("--hand-target", raw->handTarget, "The target that navigates: flystick<id> or spacemouse");
    view->add_option("--record", raw->record, "Record every tracker sample (wall frame) into this replay CSV");
    view->add_flag("--cluster", raw->options.cluster,
                   "One process per node under mpirun: each rank draws the wall's screens with its \"node\", from rank 0's frame state");
    view->add_option("--cluster-timeout", raw->clusterTimeout_s, "With --cluster: seconds a rank may be silent before the run stops, naming it")
        ->capture_default_str()
        ->check(CLI::Range(0.05, 600.0));
    view->add_option("--cluster-hash-every", raw->options.clusterHashInterval,
                     "With --cluster: frames between two comparisons of the ranks' frame-state hashes (bench cluster: 1)")
        ->capture_default_str()
        ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1000000}));
    view->add_flag("--help-keys", raw->helpKeys, "Print the keyboard and mouse bindings and exit");
    view->add_flag("-q,--quiet", raw->options.quiet, "No messages but errors");

    return [raw, view]() -> int {
        if (raw->helpKeys) {
            std::fputs(desktopKeyHelp().c_str(), stdout);
            return 0;
        }
        ViewOptions options = raw->options;
        if (options.scene.empty()) throw Error("view: no scene file given (citywall view SCENE.cwscene)");
        options.view.fixedLoa = parseLoa(raw->loa);
        options.view.stereo = withContext("--stereo", [&] { return render::parseStereoMode(raw->stereo); });
        options.view.mode = withContext("--mode", [&] { return render::parseNavigationMode(raw->mode); });
        if (!raw->camera.empty()) {
            options.camera = withContext("--camera", [&] { return render::parseCameraPose(raw->camera); });
        }
        options.effects = withContext("--effects", [&] { return render::parseEffects(raw->effects); });
        options.size_px = parseSize(raw->size);
        if (!raw->wall.empty()) {
            options.wall = render::loadWallConfig(raw->wall);
            if (view->count("--size") > 0)
                throw Error("--size: the wall file " + raw->wall + " sets the window size (window.size)");
            options.size_px = {options.wall->windowWidth_px, options.wall->windowHeight_px};
            if (view->count("--stereo") == 0) options.view.stereo = options.wall->stereo;
            if (view->count("--ipd") == 0) options.view.ipd_m = options.wall->eyeSeparation_m;
        }
        options.view.comfort = options.wall ? options.wall->comfort : true;
        if (!raw->stereoDepth.empty()) {
            if (raw->stereoDepth != "comfort" && raw->stereoDepth != "physical")
                throw Error("--stereo-depth '" + raw->stereoDepth + "': expected comfort or physical");
            options.view.comfort = raw->stereoDepth == "comfort";
        }
        options.view.disparityBudget = withContext("--disparity-budget", [&] { return render::parseDisparityBudget(raw->disparityBudget); });
        if (!raw->headTarget.empty()) options.headTarget = raw->headTarget;
        if (!raw->handTarget.empty()) options.handTarget = raw->handTarget;
        if (!options.wall && !options.headTarget) {
            // Without a wall file: the usual head target of the first tracker that gives poses.
            for (const std::string& spec : options.trackers) {
                const std::string scheme = spec.substr(0, spec.find(':'));
                if (scheme == "opentrack" || scheme == "apriltag") options.headTarget = "head";
                else if (scheme == "dtrack") options.headTarget = "body0";
                else if (scheme == "spacemouse" && !options.handTarget) options.handTarget = "spacemouse";
                if (options.headTarget) break;
            }
        }
        if (!raw->record.empty()) {
            if (options.trackers.empty() && (!options.wall || options.wall->trackers.empty()))
                throw Error("--record: no tracker to record (give --tracker or a wall with trackers)");
            options.recordPath = raw->record;
        }
        if (!raw->outDirectory.empty()) options.outDirectory = raw->outDirectory;
        if (!raw->statsFile.empty()) options.statsFile = raw->statsFile;
        if (!raw->cameraPath.empty()) options.cameraPath = raw->cameraPath;
        if (!raw->pointer.empty()) {
            double x = 0.0, y = 0.0;
            char end = '\0';
            if (std::sscanf(raw->pointer.c_str(), "%lf,%lf%c", &x, &y, &end) != 2 || !std::isfinite(x) || !std::isfinite(y))
                throw Error("--pointer: expected X,Y pixels, got '" + raw->pointer + "'");
            options.pointer_px = glm::dvec2(x, y);
        }
        if (!options.headless && (options.outDirectory || options.statsFile || options.cameraPath || options.pointer_px))
            throw Error("--out, --stats, --camera-path and --pointer need --headless");
        if (options.headless && options.view.stereo == render::StereoMode::QuadBuffer)
            throw Error("--stereo quad-buffer needs a stereo display; headless frames take side-by-side or top-bottom");
        if (!(options.view.ipd_m >= 0.0 && options.view.ipd_m < 0.5))
            throw Error("--ipd " + std::to_string(options.view.ipd_m) + ": expected metres in [0, 0.5)");

        if (options.cluster && !options.wall) throw Error("--cluster needs --wall: its screens' \"node\" say which rank draws which");
        options.clusterDeadline = std::chrono::milliseconds(std::lround(raw->clusterTimeout_s * 1000.0));
        if (!options.headless) return runInteractive(options);
        const HeadlessResult result = runHeadless(options);
        if (!options.quiet) {
            const FrameStatistics& s = result.statistics;
            std::fprintf(stderr,
                         "citywall view: %zu frames of %dx%d %s on %s: median %.1f ms (min %.1f, max %.1f), %u draw calls, "
                         "%.2f M triangles; load %.0f ms read + %.0f ms upload\n",
                         s.frames(), options.size_px.x, options.size_px.y, std::string(render::toString(options.view.stereo)).c_str(),
                         result.glRenderer.c_str(), s.median_ms(), s.min_ms(), s.max_ms(), s.medianDrawCalls(),
                         s.medianTriangles() / 1e6, result.read_ms, result.upload_ms);
            if (options.outDirectory) std::fprintf(stderr, "citywall view: frames are in %s\n", options.outDirectory->c_str());
        }
        return 0;
    };
}

}  // namespace cw::app
