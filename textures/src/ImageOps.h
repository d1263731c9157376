#pragma once
// The graph's image operations (TextureGraph.h), each a pure function of its inputs and settings.
// Images are RGBA, 32-bit float, sRGB-encoded in [0, 1] with straight alpha, at full resolution.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <cw/textures/PhotoPixels.h>
#include <cw/tracking/CameraModel.h>

namespace cw::textures::detail {

struct Raster {
    cv::Mat rgba;           ///< CV_32FC4
    double px_per_m = 0.0;  ///< a rectified image's scale; 0: not rectified
};

/// The bytes of `file`. \throws cw::Error naming it when it cannot be opened.
std::vector<unsigned char> readBytes(const std::filesystem::path& file);

/// Decodes an image file's bytes (`name` for messages). JPEGs are turned upright by their EXIF
/// orientation; 8- and 16-bit, grey, RGB and RGBA. \throws cw::Error naming `name`.
Raster decodeImage(const std::vector<unsigned char>& bytes, const std::string& name);

/// 8-bit sRGB RGBA pixels of `image` (what texture pick shows).
PhotoPixels photoPixelsOf(const Raster& image);

/// The intrinsics of `camera` for an image of `width` x `height` (scaled when it was calibrated at
/// another size of the same aspect). \throws cw::Error when the aspect differs.
tracking::CameraIntrinsics cameraForImage(const tracking::CameraIntrinsics& camera, int width, int height);
/// The image the same pinhole camera takes without lens distortion (same size and matrix).
Raster undistort(const Raster& image, const tracking::CameraIntrinsics& camera);

/// The quad `corners_px` (upper-left, upper-right, lower-right, lower-left) of the input as a
/// size_m[0] x size_m[1] metre rectangle at px_per_m (TextureGraph.h). Large reductions are
/// prefiltered (an image pyramid), so the result does not alias.
Raster rectify(const Raster& image, const std::array<cv::Point2d, 4>& corners_px, const std::array<double, 2>& size_m,
               double px_per_m);

struct ColourSettings {
    double brightness = 0.0;
    double contrast = 1.0;
    double gamma = 1.0;
    std::array<int, 4> greyPatch_px{0, 0, 0, 0};  ///< x0, y0, x1, y1 (exclusive); empty: no white balance
};
Raster adjustColour(const Raster& image, const ColourSettings& settings);

/// The pixels [x, x + w) x [y, y + h). \throws cw::Error (message without a prefix) when outside.
Raster crop(const Raster& image, const cv::Rect& rect_px);

/// PNG (8-bit RGBA, or RGB when opaque) or JPEG (quality 95) by the extension of `file`.
std::vector<unsigned char> encodeImage(const Raster& image, const std::filesystem::path& file);

}  // namespace cw::textures::detail
