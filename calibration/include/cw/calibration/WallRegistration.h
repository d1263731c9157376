#pragma once
/// \file
/// Screen registration: every screen's corners in the wall frame from photos of the patterns
/// WallPattern.h shows on them (a handheld camera at several positions, each photo seeing one or
/// more screens), by a bundle adjustment:
///
///     photos.push_back(loadWallPhoto("IMG_0001.png"));        // throws cw::Error when unreadable
///     const auto result = registerWall(screens, camera, photos);  // throws cw::Error when it cannot register
///     for (const RegisteredScreen& s : result.screens) save(s.name, s.pa_m, s.pb_m, s.pc_m);
///
/// Unknowns: per used photo the camera pose T_camera_wall (angle-axis, translation); per screen
/// the pose T_wall_screen of its pixel frame (angle-axis, translation of its top-left corner pc)
/// and its pixel pitch along x and along y (metres per pixel, apart, since a projector's pixels
/// need not be square on the screen). The camera's intrinsics are fixed (camera.json).
/// Residual per detected tag corner: projectPinhole(intrinsics, T_camera_wall * T_wall_screen *
/// (x_px * pitchX_m, y_px * pitchY_m, 0)) - detected pixel, under a Huber loss. Distortion lives in
/// the residual; images are never undistorted. The corners are libapriltag's edge fits (whole tag
/// sides, decimation off): cv::cornerSubPix on these L-shaped corners is biased by blur, and moved
/// the screens' corners by up to 4 mm instead of 0.3 mm on the synthetic captures of the tests.
///
/// Gauge: photos fix the geometry only up to a similarity, so every screen marked `measured`
/// keeps its corners (its pose and pitch are held constant) and fixes frame and scale; a wall
/// without a measured screen is an error. (Future work: take the frame from the tracking camera,
/// or a tracked target of known geometry seen in the photos.)
///
/// Initial guess: the screens' corners as given (typically taped, a few centimetres off); each
/// photo's camera pose by solvePnP on them, from the measured screens' corners alone when the photo
/// shows enough of them.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <cw/calibration/WallPattern.h>
#include <cw/tracking/CameraModel.h>

namespace cw::calibration {

/// One photo of the displayed patterns, grey.
struct WallPhoto {
    std::string name;  ///< for messages and the report (the file name)
    GrayImage image;
};

/// Reads an image file as 8-bit grey, named by its file name. Throws cw::Error naming the file
/// ("PATH: cannot read image", "... (no such file)") when it cannot be read or decoded.
WallPhoto loadWallPhoto(const std::filesystem::path& path);

struct WallRegistrationSettings {
    /// A photo with fewer decoded pattern tags is rejected (with the reason in the report).
    int minTagsPerPhoto = 4;
    /// Huber loss scale on the reprojection error, pixels.
    double robustLoss_px = 1.0;
    /// A solution whose reprojection RMS is above this is a failure (wrong camera.json, a screen
    /// that moved between photos, corners far off in the wall file).
    double maxRms_px = 2.0;
    int threads = 1;          ///< libapriltag and Ceres worker threads
    int maxIterations = 200;  ///< Ceres iterations
};

struct RegisteredScreen {
    std::string name;
    glm::dvec3 pa_m{0.0};  ///< calibrated corners, wall frame, metres (pixel corners (0, h), (w, h), (0, 0))
    glm::dvec3 pb_m{0.0};
    glm::dvec3 pc_m{0.0};
    double pitchX_m = 0.0;  ///< metres per pixel along the screen's rows
    double pitchY_m = 0.0;  ///< metres per pixel along its columns
    bool measured = false;  ///< held fixed (as given)
    int photos = 0;         ///< used photos that show it
    int corners = 0;        ///< tag corners observed over all used photos
    double rms_px = 0.0;    ///< reprojection RMS of its corners
};

struct PhotoReport {
    std::string name;
    bool used = false;
    std::string rejection;  ///< why it was not used ("" when used)
    int tags = 0;           ///< pattern tags decoded
    double rms_px = 0.0;    ///< reprojection RMS of its corners (used photos)
    /// Where the camera was (used photos): camera frame (x right, y down, z forward) to wall frame.
    /// For a photo taken by the head tracker's camera in its mount this is that tracker's
    /// T_wall_device: the photos tie the tracker to the screens.
    std::optional<tracking::RigidTransform> T_wall_camera;
};

struct TagReport {
    int id = 0;
    std::string screen;
    int observations = 0;  ///< corners observed (4 per photo that shows it)
    double rms_px = 0.0;
};

struct WallRegistrationResult {
    std::vector<RegisteredScreen> screens;  ///< in the order given
    std::vector<PhotoReport> photos;        ///< in the order given
    std::vector<TagReport> tags;            ///< observed tags, by id
    double rms_px = 0.0;                    ///< over all corners of used photos
    int imagesUsed = 0;
    int imagesRejected = 0;
};

/// Registers `screens` (their patterns as planWallPatterns() plans them) from `photos` taken with
/// `camera`. A photo that cannot be used (too few pattern tags decoded, no camera pose) is a
/// result, not an error: it is reported in WallRegistrationResult::photos with its rejection, and
/// the others register the wall. Throws cw::Error (one line) when the wall cannot be registered:
/// a screen's geometry is impossible (not finite, an edge under 1 mm, edges not at a right angle)
/// or its pattern cannot be planned (planWallPatterns()), no screen is measured, a photo's size
/// differs from the camera's, a photo shows a tag id twice, no photo is usable, a screen appears in
/// no usable photo or is not linked to a measured screen through photos, or the adjustment fails
/// or ends above settings.maxRms_px.
WallRegistrationResult registerWall(std::span<const ScreenToCalibrate> screens, const tracking::CameraIntrinsics& camera,
                                    std::span<const WallPhoto> photos, const WallRegistrationSettings& settings = {});

}  // namespace cw::calibration
