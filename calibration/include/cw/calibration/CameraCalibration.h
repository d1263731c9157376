#pragma once
/// \file
/// A camera's intrinsics (OpenCV's pinhole with k1 k2 p1 p2 k3) from several views of a planar
/// calibration board, and the files that record them:
///
///     // Each step throws cw::Error with a one-line message when it fails.
///     const auto result = calibrateCameraFromImages(paths, parseBoardSpec("aprilgrid:6x6:0.088:0.3"), {});
///     writeCameraCalibration(result, "camera.json", "report.json");
///     std::printf("%.3f px RMS over %d images\n", result.rms_px, result.imagesUsed());
///
/// The solver: intrinsics from Zhang's homographies (cv::initCameraMatrix2D), each view's pose
/// by solvePnP, then one Ceres bundle adjustment of the 9 intrinsics and every view's pose with
/// a Huber loss. Views whose RMS is far above the median are named, dropped and the problem
/// solved again. It refuses (throws cw::Error, one line) rather than guess when the views
/// cannot determine the intrinsics: too few usable views, all views nearly parallel, no
/// convergence.
///
/// k3 is estimated only when the board was seen far off-axis (a normalised radius above
/// CameraCalibrationSettings::k3MinRadius, about 45 degrees): within a narrower field k3 trades
/// against k1 and k2 and extrapolates wildly beyond the covered area, so it stays 0 there (as in
/// Kalibr's and yac's "radtan4").

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <cw/calibration/Board.h>
#include <cw/calibration/BoardDetection.h>
#include <cw/tracking/CameraModel.h>

namespace cw::calibration {

/// Whether the solver estimates k3.
enum class K3Policy {
    Auto,     ///< when the views reach CameraCalibrationSettings::k3MinRadius
    Estimate, ///< always
    FixZero,  ///< never (k3 = 0)
};

struct CameraCalibrationSettings {
    double huberScale_px = 1.0;  ///< residuals beyond this count linearly, not quadratically
    /// A planar board gives at most 2 constraints on the intrinsics per view, so 3 views is
    /// the least that can fix fx, fy, cx, cy (Zhang); more (10 to 30) are recommended.
    int minViews = 3;
    int minCornersPerView = 8;
    /// Views of a tag board with fewer tags cover too small a patch to constrain the lens.
    int minTagsPerView = 4;
    /// The largest angle between two used views' board normals must exceed this: parallel views
    /// are one view for the intrinsics (focal length and distance trade off).
    double minViewSpread_deg = 5.0;
    /// A view is an outlier when its RMS exceeds both outlierFactor x the median view RMS and
    /// outlierFloor_px.
    double outlierFactor = 3.0;
    double outlierFloor_px = 1.0;
    K3Policy k3 = K3Policy::Auto;
    /// K3Policy::Auto estimates k3 when a corner is seen at this normalised radius (the tangent
    /// of its off-axis angle) or beyond, with at least k3MinCorners corners in all.
    double k3MinRadius = 1.0;
    int k3MinCorners = 200;
    int maxIterations = 200;
};

/// How one input image fared.
struct CalibrationImage {
    std::string name;
    int corners = 0;       ///< board corners detected
    double rms_px = -1.0;  ///< reprojection RMS of its corners with the final intrinsics; -1: no pose
    bool used = false;
    std::string rejection;  ///< why it was not used ("3 tags, need 4", "outlier: RMS 4.2 px, median 0.3 px")
};

struct CameraCalibrationResult {
    tracking::CameraIntrinsics intrinsics;
    double rms_px = 0.0;  ///< reprojection RMS over all corners of the used views
    bool k3Estimated = false;
    int solverIterations = 0;
    std::vector<CalibrationImage> images;  ///< in the order of the input views

    int imagesUsed() const noexcept;
    int imagesRejected() const noexcept;
};

/// Calibrates from detected views, which must all have one image size. Images the solver cannot
/// use (board not found, too few tags, an outlier) are a result: named in
/// CameraCalibrationResult::images with the reason. Throws cw::Error (one line, starting "camera
/// calibration:") when the views cannot determine the intrinsics (see the file comment) or differ
/// in size.
CameraCalibrationResult calibrateCamera(std::span<const BoardView> views, const CameraCalibrationSettings& settings);

/// Detects `board` in every image, then calibrateCamera(). Also throws cw::Error naming the image
/// when one cannot be read, differs in size from the first, or shows a board tag twice, and when
/// the board is found in none of them.
CameraCalibrationResult calibrateCameraFromImages(std::span<const std::filesystem::path> images, const BoardSpec& board,
                                                  const CameraCalibrationSettings& settings);

/// Writes camera.json (cw::tracking::writeCameraJson, with "rms_px" added) and, unless `reportPath` is empty, the report JSON: rms_px,
/// images_used, images_rejected (counts), k3_estimated, the camera, and per image {name,
/// corners, rms_px, used, rejection}. The report goes to a temporary first, camera.json is
/// replaced atomically, then the temporary is renamed over the report: when writing either fails
/// (it throws cw::Error, one line naming the file) no new file is left.
void writeCameraCalibration(const CameraCalibrationResult& result, const std::filesystem::path& cameraJsonPath,
                            const std::filesystem::path& reportPath);

}  // namespace cw::calibration
