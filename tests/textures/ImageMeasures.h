#pragma once
// Image comparisons the texture tests share.

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

namespace cw::test {

/// Peak signal-to-noise ratio of two 8-bit 3-channel images, dB, over the non-zero pixels of
/// `where` (all of them without).
inline double psnr(const cv::Mat& a, const cv::Mat& b, cv::InputArray where = cv::noArray()) {
    cv::Mat difference;
    cv::absdiff(a, b, difference);
    difference.convertTo(difference, CV_64F);
    const cv::Scalar meanSquare = cv::mean(difference.mul(difference), where);
    const double mse = (meanSquare[0] + meanSquare[1] + meanSquare[2]) / 3.0;
    return 10.0 * std::log10(255.0 * 255.0 / std::max(mse, 1e-12));
}

}  // namespace cw::test
