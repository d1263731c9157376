#pragma once
/// \file
/// A calibrated pinhole camera with OpenCV's radial-tangential distortion, and its file
/// `camera.json`, written by camera calibration and read by the AprilTag head tracker:
///
///     {"width": 640, "height": 480, "fx": 615.2, "fy": 615.0, "cx": 319.4, "cy": 241.1,
///      "distortion": [k1, k2, p1, p2, k3]}
///
/// Keys beyond these are allowed and ignored on reading (calibration adds e.g. "rms_px").
///
/// Camera frame (OpenCV's): origin at the optical centre, x right, y down, z forward along the
/// optical axis, metres. Pixel (0, 0) is the centre of the top-left pixel.

#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

namespace cw::tracking {

struct CameraIntrinsics {
    int width = 0;   ///< image width in pixels the calibration holds for
    int height = 0;  ///< image height in pixels
    double fx = 0.0, fy = 0.0;  ///< focal lengths in pixels
    double cx = 0.0, cy = 0.0;  ///< principal point in pixels
    /// k1 k2 p1 p2 k3: OpenCV's model and order (radial k, tangential p); all zero: no distortion.
    std::array<double, 5> distortion{};
};

/// Reads `path`. Throws cw::Error naming the file and the key when the file is missing or
/// unparsable, a key is missing, or a value is out of range (sizes must be positive integers,
/// focal lengths positive and finite, the rest finite, "distortion" exactly 5 numbers).
CameraIntrinsics readCameraJson(const std::filesystem::path& path);

/// The same checks for a camera file's contents `text` already in memory; `sourceName` (a path)
/// starts every message.
CameraIntrinsics parseCameraJson(std::string_view text, std::string_view sourceName);

/// Writes `intrinsics` (which must pass the checks readCameraJson makes) to `path` atomically:
/// a temporary beside it, renamed over it, so a reader sees the old file or the new one.
/// `extraNumbers` are written as further keys (calibration's "rms_px"); they may not reuse a
/// standard key. Throws cw::Error naming the file on failure (then nothing was written).
void writeCameraJson(const std::filesystem::path& path, const CameraIntrinsics& intrinsics,
                     const std::map<std::string, double, std::less<>>& extraNumbers = {});

/// The distorted pixel where `p_camera` (camera frame, metres) is seen; std::nullopt when the
/// point is not in front of the camera (z <= 0). The image bounds are not checked.
std::optional<glm::dvec2> projectToPixel(const CameraIntrinsics& intrinsics, const glm::dvec3& p_camera) noexcept;

/// The inverse of projectToPixel() up to depth: the normalised undistorted ray (x/z, y/z) of the
/// distorted pixel `p_px`, by fixed-point iteration of OpenCV's model (converges for the
/// distortions real lenses have).
glm::dvec2 undistortedRay(const CameraIntrinsics& intrinsics, const glm::dvec2& p_px, int iterations = 30) noexcept;

}  // namespace cw::tracking
