#pragma once
// Reading a photo as 8-bit grey for detection, with the one set of messages every calibration
// command gives for a photo it cannot use.

#include <filesystem>

#include <opencv2/core.hpp>

namespace cw::calibration::detail {

/// The image at `path` as CV_8UC1. Throws cw::Error "PATH: cannot read image (no such file)" when
/// there is no such file, "PATH: cannot read image" when OpenCV cannot decode it.
cv::Mat readGrayImage(const std::filesystem::path& path);

}  // namespace cw::calibration::detail
