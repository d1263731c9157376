#include "DeriveMaps.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include <cw/core/Srgb.h>

namespace cw::textures::detail {
namespace {

// A Gaussian blur whose neighbourhood wraps around the image's edges (OpenCV's filters have no
// BORDER_WRAP): padded with the opposite edges, blurred, cut back.
cv::Mat blurWrapped(const cv::Mat& image, double sigma_px) {
    const int pad = std::min({static_cast<int>(std::ceil(3.0 * sigma_px)) + 1, image.cols, image.rows});
    cv::Mat padded, blurred;
    cv::copyMakeBorder(image, padded, pad, pad, pad, pad, cv::BORDER_WRAP);
    cv::GaussianBlur(padded, blurred, cv::Size(), sigma_px, sigma_px, cv::BORDER_REFLECT);
    return blurred(cv::Rect(pad, pad, image.cols, image.rows)).clone();
}

// Linear luminance (Rec. 709) and the mask of opaque pixels.
cv::Mat luminance(const Raster& albedo, cv::Mat& opaque) {
    cv::Mat out(albedo.rgba.size(), CV_32F);
    opaque = cv::Mat(albedo.rgba.size(), CV_8U);
    for (int y = 0; y < out.rows; ++y) {
        const cv::Vec4f* p = albedo.rgba.ptr<cv::Vec4f>(y);
        for (int x = 0; x < out.cols; ++x) {
            out.at<float>(y, x) = 0.2126f * srgbToLinear(p[x][0]) + 0.7152f * srgbToLinear(p[x][1]) + 0.0722f * srgbToLinear(p[x][2]);
            opaque.at<unsigned char>(y, x) = p[x][3] >= 0.5f ? 255 : 0;
        }
    }
    // Transparent pixels (outside the photo) take the mean of the rest, so they read as flat.
    const cv::Scalar mean = cv::mean(out, opaque);
    out.setTo(mean[0], ~opaque);
    return out;
}

double sigmaOf(double feature_m, double px_per_m) { return std::max(1.0, feature_m * px_per_m / 3.0); }

// Heights in metres: the band of brightness finer than the feature scale (a slight blur keeps
// sensor noise out of the slopes), scaled so that its robust range (two standard deviations
// either side) spans relief_m.
cv::Mat heightField(const cv::Mat& luma, double px_per_m, const DeriveSettings& settings) {
    cv::Mat logLuma;
    cv::log(cv::max(luma, 1e-3), logLuma);  // shading divides the albedo: its log subtracts
    const cv::Mat band = blurWrapped(logLuma, 0.7) - blurWrapped(logLuma, sigmaOf(settings.feature_m, px_per_m));
    cv::Scalar mean, deviation;
    cv::meanStdDev(band, mean, deviation);
    const double scale = deviation[0] > 1e-9 ? settings.relief_m / (4.0 * deviation[0]) : 0.0;
    return band * scale;
}

cv::Mat derivativeWrapped(const cv::Mat& image, int dx, int dy) {
    cv::Mat padded, derivative;
    cv::copyMakeBorder(image, padded, 1, 1, 1, 1, cv::BORDER_WRAP);
    cv::Sobel(padded, derivative, CV_32F, dx, dy, 3, 1.0 / 8.0);  // per pixel
    return derivative(cv::Rect(1, 1, image.cols, image.rows)).clone();
}

}  // namespace

Raster deriveNormalMap(const Raster& albedo, double px_per_m, const DeriveSettings& settings) {
    cv::Mat opaque;
    const cv::Mat height_m = heightField(luminance(albedo, opaque), px_per_m, settings);
    // Metres of height per metre along the surface.
    const cv::Mat slopeRight = derivativeWrapped(height_m, 1, 0) * px_per_m;
    const cv::Mat slopeDown = derivativeWrapped(height_m, 0, 1) * px_per_m;
    cv::Mat out(albedo.rgba.size(), CV_32FC4);
    for (int y = 0; y < out.rows; ++y) {
        for (int x = 0; x < out.cols; ++x) {
            // Up in the texture is the image's -y, so the normal leans up (+Y) where height falls downwards.
            cv::Vec3f n(-slopeRight.at<float>(y, x), slopeDown.at<float>(y, x), 1.0f);
            if (!opaque.at<unsigned char>(y, x)) n = {0.0f, 0.0f, 1.0f};
            n /= static_cast<float>(cv::norm(n));
            out.at<cv::Vec4f>(y, x) = {n[0] * 0.5f + 0.5f, n[1] * 0.5f + 0.5f, n[2] * 0.5f + 0.5f, 1.0f};
        }
    }
    return {out, albedo.px_per_m};
}

Raster deriveOrmMap(const Raster& albedo, double px_per_m, const DeriveSettings& settings) {
    cv::Mat opaque;
    const cv::Mat luma = luminance(albedo, opaque);
    const cv::Mat height_m = heightField(luma, px_per_m, settings);
    // Local contrast (coefficient of variation) at the feature scale: a plain, even surface is
    // smoother than a rough, speckled one.
    const double sigma = sigmaOf(settings.feature_m, px_per_m);
    const cv::Mat mean = blurWrapped(luma, sigma);
    const cv::Mat meanSquare = blurWrapped(luma.mul(luma), sigma);
    cv::Mat out(albedo.rgba.size(), CV_32FC4);
    const auto [smoothest, roughest] = settings.roughness;
    for (int y = 0; y < out.rows; ++y) {
        for (int x = 0; x < out.cols; ++x) {
            const float m = std::max(mean.at<float>(y, x), 1e-4f);
            const float contrast = std::sqrt(std::max(0.0f, meanSquare.at<float>(y, x) - m * m)) / m;
            float roughness = static_cast<float>(smoothest + (roughest - smoothest) * std::clamp(contrast / 0.3f, 0.0f, 1.0f));
            // Occlusion: the deepest recesses (relief_m / 2 below the surface) get half the ambient light.
            const float depth = std::max(0.0f, -height_m.at<float>(y, x)) / static_cast<float>(settings.relief_m);
            float occlusion = 1.0f - std::clamp(depth, 0.0f, 0.5f);
            if (!opaque.at<unsigned char>(y, x)) {
                occlusion = 1.0f;
                roughness = static_cast<float>(roughest);
            }
            out.at<cv::Vec4f>(y, x) = {occlusion, roughness, 0.0f, 1.0f};
        }
    }
    return {out, albedo.px_per_m};
}

}  // namespace cw::textures::detail
