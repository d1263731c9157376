#pragma once
/// \file
/// The wall configuration file: the physical screens of an installation (a desktop monitor, a
/// powerwall, a CAVE), where each is drawn in the window, the eye separation, the stereo mode, the
/// trackers with their device-to-wall transforms, which target is the head and which the hand
/// device, and the default head pose. Examples and every key: render/README.md, app/walls/.
///
/// The wall frame is the installation's room, metres. The examples use x right, y up (floor at
/// y = 0) and z toward the user standing in front of the main screen, as OpenGL's eye frame and
/// desktopScreen() do; any right-handed frame works as long as screens, head and trackers agree.
///
/// Strict on purpose: an unknown key, a wrong type, a screen with swapped corners or viewports
/// that overlap are errors that name the file and the key ("cave.json: screens[1].pb: ...");
/// a wall that is silently wrong shears every frame.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cw/render/StereoViews.h>

namespace cw::render {

/// A rectangle of the window in pixels, origin at the window's top-left corner, y down (how
/// display and projector setups give them).
struct WindowRect {
    int x_px = 0;
    int y_px = 0;
    int width_px = 0;
    int height_px = 0;

    /// The same rectangle as glViewport takes it (origin lower left) in a window `windowHeight_px` high.
    Viewport toViewport(int windowHeight_px) const noexcept {
        return {x_px, windowHeight_px - y_px - height_px, width_px, height_px};
    }
    friend bool operator==(const WindowRect&, const WindowRect&) = default;
};

struct WallScreen {
    Screen screen;        ///< name and corners pa, pb, pc (wall frame, metres)
    WindowRect viewport;  ///< where it is drawn in the window
    /// The corners were measured (surveyed): wall calibration keeps them and anchors the frame
    /// and the scale of the others on them.
    bool measured = false;
    /// The cluster node (MPI rank) that draws it (`citywall view --cluster`, issue 16); its
    /// viewport lies in that node's window. 0 for a wall one process draws.
    int node = 0;
};

/// One tracker of the wall: its spec (cw::tracking's `scheme:location?options`) and T_wall_device.
struct WallTracker {
    std::string spec;
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  ///< device axes in the wall frame (w, x, y, z)
    glm::dvec3 translation_m{0.0};            ///< the device origin in the wall frame
};

/// How tracked targets are filtered and predicted (cw::tracking::TargetFilterSettings' values,
/// kept plain here so that render/ never depends on tracking/).
struct WallFiltering {
    bool filter = true;
    double positionMinCutoff_hz = 1.0;
    double positionBeta = 3.0;         ///< per metre per second
    double orientationMinCutoff_hz = 1.0;
    double orientationBeta = 1.0;      ///< per radian per second
    double predict_ms = 0.0;           ///< 0: no prediction
    double timeout_s = 0.25;
    double hold_s = 1.0;
    double ease_s = 1.0;
    double recover_s = 0.25;           ///< back from a dropout (or at first sight): eased onto the live pose
};

struct WallConfig {
    std::string name;                 ///< for messages and the window title (the file stem by default)
    std::vector<WallScreen> screens;  ///< at least one
    int windowWidth_px = 1280;        ///< the window all screens are drawn into (a cluster: each node's)
    int windowHeight_px = 720;
    bool fullscreen = false;
    double eyeSeparation_m = kDefaultIpd_m;
    StereoMode stereo = StereoMode::SideBySide;
    /// Comfort stereo (ComfortStereo.h) instead of the physical eyes: for untracked projection
    /// walls, whose viewers sit too far off for the physical disparities. Off, the projection and
    /// eye separation are the room's own, as head-tracked stereo needs them.
    bool comfort = false;
    HeadPose defaultHead;             ///< where the user's head is without (or between) samples
    std::vector<WallTracker> trackers;
    std::string headTarget;           ///< tracked target that is the head ("" = head not tracked)
    std::string handTarget;           ///< target that navigates (a Flystick, a SpaceMouse; "" = none)
    WallFiltering filtering;
};

/// Parses a wall file's text; `source` names it in messages. Throws cw::Error with a one-line
/// message ("SOURCE: KEY: what is wrong") on any problem: malformed JSON, unknown keys, wrong
/// types, a screen that fails validateScreen(), a default head behind a screen, viewports outside
/// the window or overlapping, duplicate screen names, an eye separation outside [0, 0.2] m.
WallConfig parseWallConfig(std::string_view text, std::string_view source);

/// Reads and parses a wall file; throws cw::Error naming the file when it cannot be opened or
/// parseWallConfig() refuses it.
WallConfig loadWallConfig(const std::filesystem::path& path);

/// The wall file of `wall`: every key, in the documented order, so that parseWallConfig() of it
/// gives `wall` back (numbers round-trip exactly). The one writer of wall files.
std::string formatWallConfig(const WallConfig& wall);
/// formatWallConfig() written atomically. \throws cw::Error naming `path` when it cannot be written.
void writeWallConfig(const std::filesystem::path& path, const WallConfig& wall);

/// The wall of a plain desktop: desktopScreen() filling a window of the given size, desktopHead().
WallConfig desktopWall(int windowWidth_px, int windowHeight_px);

}  // namespace cw::render
