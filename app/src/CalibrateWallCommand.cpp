// `citywall calibrate pattern --wall WALL.json --out DIR`: the AprilTag pattern of every screen as
// DIR/<screen>.png (each its viewport's size), to be shown full-screen on its screen.
// `citywall calibrate wall --wall WALL.json --camera camera.json IMAGE... -o CALIBRATED.json
// [--report R.json]`: the screens' corners registered from photos of those patterns, written into
// a copy of the wall file (every other value kept, written by render::formatWallConfig), plus a report of the residuals. On any failure
// nothing is written.

#include "Commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>
#include <nlohmann/json.hpp>

#include <cw/calibration/WallPattern.h>
#include <cw/calibration/WallRegistration.h>
#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>
#include <cw/render/GlWindow.h>
#include <cw/render/ImageFile.h>
#include <cw/render/ImageWall.h>
#include <cw/render/WallConfig.h>
#include <cw/tracking/CameraModel.h>

namespace cw::app {
namespace {

using nlohmann::json;

std::vector<calibration::ScreenToCalibrate> screensToCalibrate(const render::WallConfig& wall) {
    std::vector<calibration::ScreenToCalibrate> screens;
    for (const render::WallScreen& s : wall.screens)
        screens.push_back({s.screen.name, s.screen.pa_m, s.screen.pb_m, s.screen.pc_m, s.viewport.width_px,
                           s.viewport.height_px, s.measured});
    return screens;
}

render::WallConfig loadWall(const std::string& path) { return render::loadWallConfig(path); }

/// Micrometres are far below what registration resolves; rounding keeps the file readable.
double rounded(double value_m) { return std::round(value_m * 1e6) / 1e6; }

json pointJson(const glm::dvec3& p) { return json::array({rounded(p.x), rounded(p.y), rounded(p.z)}); }

/// The wall file's tracker that a --tracking-camera photo calibrates: --tracker SPEC, or the
/// wall's one `apriltag:` tracker.
std::size_t trackerToTie(const render::WallConfig& wall, const std::string& wallPath, const std::string& spec) {
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < wall.trackers.size(); ++i)
        if (spec.empty() ? wall.trackers[i].spec.rfind("apriltag:", 0) == 0 : wall.trackers[i].spec == spec)
            candidates.push_back(i);
    if (candidates.size() == 1) return candidates.front();
    if (!spec.empty()) throw Error("--tracker '" + spec + "': " + wallPath + " lists no such tracker");
    throw Error("--tracking-camera: " + wallPath + " lists " + std::to_string(candidates.size()) +
                             " apriltag trackers; name one with --tracker SPEC");
}

/// The wall with the registered corners in place of the given ones (measured screens kept
/// exactly as the user gave them) and, with a tracking-camera photo, that tracker's T_wall_device.
render::WallConfig calibratedWall(render::WallConfig wall, const calibration::WallRegistrationResult& result,
                                  std::optional<std::pair<std::size_t, tracking::RigidTransform>> tiedTracker) {
    const auto rounded3 = [](const glm::dvec3& p) { return glm::dvec3(rounded(p.x), rounded(p.y), rounded(p.z)); };
    for (std::size_t i = 0; i < result.screens.size(); ++i) {
        const calibration::RegisteredScreen& screen = result.screens[i];
        if (screen.measured) continue;
        render::Screen& given = wall.screens[i].screen;
        given.pa_m = rounded3(screen.pa_m);
        given.pb_m = rounded3(screen.pb_m);
        given.pc_m = rounded3(screen.pc_m);
    }
    if (tiedTracker) {
        const auto& [index, T_wall_camera] = *tiedTracker;
        wall.trackers.at(index).rotation = T_wall_camera.rotation;
        wall.trackers.at(index).translation_m = rounded3(T_wall_camera.translation_m);
    }
    return wall;
}

json reportJson(const render::WallConfig& wall, const calibration::WallRegistrationResult& result) {
    json screens = json::array();
    for (std::size_t i = 0; i < result.screens.size(); ++i) {
        const calibration::RegisteredScreen& s = result.screens[i];
        const render::Screen& given = wall.screens[i].screen;
        const double moved_m = std::max({glm::length(s.pa_m - given.pa_m), glm::length(s.pb_m - given.pb_m),
                                         glm::length(s.pc_m - given.pc_m)});
        screens.push_back({{"name", s.name}, {"measured", s.measured}, {"pa", pointJson(s.pa_m)}, {"pb", pointJson(s.pb_m)},
                           {"pc", pointJson(s.pc_m)}, {"pixel_pitch_x_m", s.pitchX_m}, {"pixel_pitch_y_m", s.pitchY_m},
                           {"corner_moved_max_m", rounded(moved_m)}, {"photos", s.photos}, {"corners", s.corners},
                           {"rms_px", s.rms_px}});
    }
    json images = json::array();
    for (const calibration::PhotoReport& p : result.photos) {
        json image = {{"name", p.name}, {"used", p.used}, {"tags", p.tags}};
        if (p.used) image["rms_px"] = p.rms_px;
        else image["rejection"] = p.rejection;
        if (p.T_wall_camera) {
            const glm::dquat& q = p.T_wall_camera->rotation;
            image["camera_position_m"] = pointJson(p.T_wall_camera->translation_m);
            image["camera_rotation_wxyz"] = {q.w, q.x, q.y, q.z};
        }
        images.push_back(std::move(image));
    }
    json tags = json::array();
    for (const calibration::TagReport& t : result.tags)
        tags.push_back({{"id", t.id}, {"screen", t.screen}, {"observations", t.observations}, {"rms_px", t.rms_px}});
    return {{"rms_px", result.rms_px}, {"images_used", result.imagesUsed}, {"images_rejected", result.imagesRejected},
            {"screens", std::move(screens)}, {"images", std::move(images)}, {"tags", std::move(tags)}};
}


/// The patterns in the wall's window, each 1:1 in its screen's viewport, until the window is closed
/// or Esc is pressed: what the calibration photos are taken of.
int showPatterns(const render::WallConfig& wall, const std::vector<calibration::ScreenPattern>& patterns,
                 const std::vector<render::Image>& images) {
    render::WindowOptions options;
    options.width_px = wall.windowWidth_px;
    options.height_px = wall.windowHeight_px;
    options.title = "citywall - calibration pattern - " + wall.name;
    options.coverDesktop = wall.fullscreen;
    std::unique_ptr<render::GlWindow> window;
    try {
        window = render::GlWindow::create(options);
    } catch (const Error& failure) {
        throw Error("calibrate pattern",
                    std::string(failure.what()) + " (give --out DIR to write the patterns instead)");
    }
    std::vector<render::Viewport> viewports;
    for (const render::WallScreen& screen : wall.screens) viewports.push_back(screen.viewport.toViewport(wall.windowHeight_px));
    const render::ImageWall shown(images, viewports);
    for (const calibration::ScreenPattern& pattern : patterns)
        std::printf("%s: tags %d to %d (%s)\n", pattern.screenName.c_str(), pattern.board.firstId,
                    pattern.board.firstId + pattern.board.tagCount() - 1, pattern.board.text.c_str());
    std::printf("showing the patterns; photograph them, then press Esc\n");
    std::fflush(stdout);
    while (!window->shouldClose()) {
        shown.draw();
        window->swapBuffers();
        window->waitEvents();
        const render::InputState input = window->takeInput();
        if (input.keyDown[GLFW_KEY_ESCAPE]) window->requestClose();
    }
    return 0;
}

int runPattern(const std::string& wallPath, const std::string& outDirectory) {
    const render::WallConfig wall = loadWall(wallPath);
    // A screen that cannot show a pattern fails with its message led by the wall file's path.
    const std::vector<calibration::ScreenPattern> patterns =
        withContext(wallPath, [&] { return calibration::planWallPatterns(screensToCalibrate(wall)); });
    // Every image is made before the first is written, so that a bad wall writes none.
    std::vector<render::Image> images;
    for (const calibration::ScreenPattern& pattern : patterns) {
        calibration::GrayImage gray = calibration::renderPattern(pattern);
        images.push_back({gray.width_px, gray.height_px, 1, std::move(gray.pixels)});
    }
    if (outDirectory.empty()) return showPatterns(wall, patterns, images);
    std::error_code directoryError;
    std::filesystem::create_directories(outDirectory, directoryError);
    if (directoryError) throw Error(outDirectory + ": cannot create the directory: " + directoryError.message());
    for (std::size_t i = 0; i < patterns.size(); ++i) {
        const calibration::ScreenPattern& pattern = patterns[i];
        const std::filesystem::path path = std::filesystem::path(outDirectory) / (pattern.screenName + ".png");
        render::writeImage(path, images[i]);
        std::printf("%s: %dx%d px, tags %d to %d (%s)\n", path.string().c_str(), pattern.width_px, pattern.height_px,
                    pattern.board.firstId, pattern.board.firstId + pattern.board.tagCount() - 1, pattern.board.text.c_str());
    }
    return 0;
}

struct WallOptions {
    std::string wall;
    std::string camera;
    std::vector<std::string> images;
    std::string output;
    std::string report;
    std::string trackingCamera;  ///< a photo taken by the head tracker's camera in its mount
    std::string tracker;         ///< the wall's tracker it calibrates (default: its apriltag one)
};

int runWall(const WallOptions& options) {
    const render::WallConfig wall = loadWall(options.wall);
    const tracking::CameraIntrinsics camera = tracking::readCameraJson(options.camera);
    std::vector<std::string> imagePaths = options.images;
    std::optional<std::size_t> trackerIndex;
    if (!options.trackingCamera.empty()) {
        trackerIndex = trackerToTie(wall, options.wall, options.tracker);
        if (std::find(imagePaths.begin(), imagePaths.end(), options.trackingCamera) == imagePaths.end())
            imagePaths.push_back(options.trackingCamera);
    } else if (!options.tracker.empty()) {
        throw Error("--tracker needs --tracking-camera (the photo that ties that tracker to the screens)");
    }
    std::vector<calibration::WallPhoto> photos;
    for (const std::string& path : imagePaths) {
        calibration::WallPhoto photo = calibration::loadWallPhoto(path);
        photo.name = path;
        photos.push_back(std::move(photo));
    }
    const calibration::WallRegistrationResult result = calibration::registerWall(screensToCalibrate(wall), camera, photos);

    std::optional<std::pair<std::size_t, tracking::RigidTransform>> tied;
    if (trackerIndex) {
        const auto photo = std::find_if(result.photos.begin(), result.photos.end(),
                                        [&](const calibration::PhotoReport& p) { return p.name == options.trackingCamera; });
        if (photo == result.photos.end() || !photo->T_wall_camera)
            throw Error("--tracking-camera " + options.trackingCamera + ": the photo was not used (" +
                                     (photo == result.photos.end() ? std::string("missing") : photo->rejection) +
                                     "), so it cannot tie the tracker to the screens");
        tied.emplace(*trackerIndex, *photo->T_wall_camera);
    }
    const std::string calibrated = render::formatWallConfig(calibratedWall(wall, result, tied));
    // What is written must load again: a registration that broke the wall's own checks (a
    // default head now behind a screen, say) is reported instead of written.
    withContext("the calibrated wall does not pass the wall file's checks",
                [&] { render::parseWallConfig(calibrated, options.output); });
    // The report and the calibrated wall together, the wall last: it is the file a user waits for.
    const std::string report = options.report.empty() ? std::string() : reportJson(wall, result).dump(2) + "\n";
    std::vector<FileContent> files;
    if (!options.report.empty()) files.push_back({options.report, report});
    files.push_back({options.output, calibrated});
    writeFilesAtomically(files);

    std::printf("%s: %zu screen(s) registered from %d photo(s) (%d rejected), %.3f px RMS\n", options.output.c_str(),
                result.screens.size(), result.imagesUsed, result.imagesRejected, result.rms_px);
    for (const calibration::PhotoReport& photo : result.photos)
        if (!photo.used) std::printf("  rejected %s: %s\n", photo.name.c_str(), photo.rejection.c_str());
    for (const calibration::RegisteredScreen& s : result.screens)
        std::printf("  %s%s: %.3f px RMS over %d corners in %d photo(s)\n", s.name.c_str(), s.measured ? " (measured)" : "",
                    s.rms_px, s.corners, s.photos);
    return 0;
}

}  // namespace

CommandRunner addCalibratePatternCommand(CLI::App& calibrate) {
    CLI::App* command = calibrate.add_subcommand("pattern", "Write the AprilTag pattern of every screen of a wall");
    auto wallPath = std::make_shared<std::string>();
    auto outDirectory = std::make_shared<std::string>();
    command->add_option("--wall", *wallPath, "Wall file (JSON; see render/README.md)")->required();
    command->add_option("--out", *outDirectory,
                        "Directory for <screen name>.png, each its viewport's size (default: show them in the wall's window)");
    return [wallPath, outDirectory] { return runPattern(*wallPath, *outDirectory); };
}

CommandRunner addCalibrateWallCommand(CLI::App& calibrate) {
    CLI::App* command = calibrate.add_subcommand(
        "wall", "Register the screens of a wall from photos of their patterns (at least one screen \"measured\")");
    auto options = std::make_shared<WallOptions>();
    command->add_option("--wall", options->wall, "Wall file (JSON; see render/README.md)")->required();
    command->add_option("--camera", options->camera, "camera.json of the camera that took the photos")->required();
    command->add_option("images", options->images, "Photos of the patterns shown by `calibrate pattern`")->required();
    command->add_option("-o,--output", options->output, "Calibrated wall file to write")->required();
    command->add_option("--report", options->report,
                        "Report to write (JSON: rms_px, images_used, images_rejected, screens, images, tags)");
    command->add_option("--tracking-camera", options->trackingCamera,
                        "A photo taken by the head tracker's camera in its mount (camera.json must be that camera's): "
                        "its pose becomes that tracker's T_wall_device in the calibrated wall");
    command->add_option("--tracker", options->tracker, "With --tracking-camera: the wall's tracker spec it calibrates "
                                                      "(default: the wall's one apriltag: tracker)");
    return [options] { return runWall(*options); };
}

}  // namespace cw::app
