#pragma once
// `citywall view`: the scene in a window, or rendered headless into PNG frames and a stats file.
// Shared with `citywall bench render`, which renders headless too.

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include <glm/vec2.hpp>

#include <cw/render/CameraPath.h>
#include <cw/render/Navigation.h>
#include <cw/render/Renderer.h>
#include <cw/scene/SceneFile.h>
#include <cw/render/WallConfig.h>

#include "ClusterLink.h"
#include "FrameStatistics.h"
#include "ViewSession.h"

namespace cw::app {

struct ViewOptions {
    std::filesystem::path scene;
    ViewSettings view;
    render::Effects effects;
    std::optional<render::CameraPose> camera;
    glm::ivec2 size_px{1280, 720};
    bool headless = false;
    int frames = 0;                   ///< headless: 0 = one, or the camera path's length at fps; window: 0 = until closed
    double fps = 30.0;                ///< headless: simulated frame rate (frame i is at i / fps seconds)
    std::optional<std::filesystem::path> outDirectory;
    std::optional<std::filesystem::path> statsFile;
    std::optional<std::filesystem::path> cameraPath;
    std::optional<glm::dvec2> pointer_px;  ///< headless: the mouse, frame pixels from the top-left corner
    bool quiet = false;
    bool timePasses = false;          ///< RendererSettings::timePasses (benchmarks: the cost of each pass)
    /// The physical screens and their viewports (--wall); std::nullopt: the desktop monitor,
    /// following the window's size. Its window size is in size_px, its stereo and eye separation
    /// in `view`.
    std::optional<render::WallConfig> wall;
    std::vector<std::string> trackers;                 ///< --tracker specs beyond the wall's
    std::optional<std::string> headTarget;             ///< --head-target: overrides the wall's
    std::optional<std::string> handTarget;             ///< --hand-target: overrides the wall's
    std::optional<std::filesystem::path> recordPath;   ///< --record: every tracker sample, replay CSV
    /// --cluster: one process per node under mpirun, each drawing its own screens of the wall
    /// from rank 0's frame state (ClusterLink.h); a rank silent for clusterDeadline ends the run.
    bool cluster = false;
    std::chrono::milliseconds clusterDeadline{2000};
    std::uint64_t clusterHashInterval = kClusterHashInterval;  ///< frames between state hash comparisons
};

/// The wall a run shows: options.wall, or the desktop monitor filling `windowSize_px`; with the
/// command line's head and hand targets.
render::WallConfig wallOf(const ViewOptions& options, glm::ivec2 windowSize_px);

/// The scene file opened and uploaded, and what the load cost.
struct LoadedScene {
    scene::SceneFile scene;
    double read_ms = 0.0;
};

/// Opens a scene file. \throws cw::Error with a one-line message naming the file.
LoadedScene loadScene(const std::filesystem::path& path);

/// Everything a headless run measured.
struct HeadlessResult {
    FrameStatistics statistics;
    double read_ms = 0.0;
    double upload_ms = 0.0;
    std::string glRenderer;
    render::Renderer::TextureStats textures;
    std::vector<double> frameWall_ms;          ///< per frame: deciding, drawing every own screen, the frame lock
    std::vector<ClusterFrameTimes> cluster;    ///< --cluster: per frame, this rank's share and lock times
    std::size_t stateBytes = 0;                ///< --cluster: the frame state's size on the wire
    std::uint64_t statesCompared = 0;          ///< --cluster, rank 0: frames whose state hashes all ranks compared
};

/// Renders options.frames frames headless (a hidden window under the current DISPLAY) and writes
/// PNG frames (one per screen and frame: DIR/000000.png for a single screen, DIR/000000_NAME.png
/// for each screen NAME of a wall with several) and the stats file when asked. \throws cw::Error on any failure, leaving no
/// partial file (frames already written stay: each is complete).
HeadlessResult runHeadless(const ViewOptions& options);

/// The interactive viewer; returns the exit code.
int runInteractive(const ViewOptions& options);

}  // namespace cw::app
