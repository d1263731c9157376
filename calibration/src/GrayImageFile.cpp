#include "GrayImageFile.h"

#include <opencv2/imgcodecs.hpp>

#include <cw/core/Error.h>

namespace cw::calibration::detail {

cv::Mat readGrayImage(const std::filesystem::path& path) {
    std::error_code ignored;
    // Checked here: OpenCV would also log its own warning about the missing file.
    if (!std::filesystem::is_regular_file(path, ignored)) throw Error(path.string(), "cannot read image (no such file)");
    cv::Mat gray;
    try {
        gray = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {
        gray.release();
    }
    if (gray.empty() || gray.type() != CV_8UC1) throw Error(path.string(), "cannot read image");
    return gray;
}

}  // namespace cw::calibration::detail
