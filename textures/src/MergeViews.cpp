#include "MergeViews.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <cw/core/Error.h>
#include <cw/core/Srgb.h>

namespace cw::textures::detail {
namespace {

// Registration runs on a copy at most this large (its longer side): ECC converges on coarse
// structure, and the homography found there is exact up to the scale change.
constexpr int kRegistrationSize_px = 1024;
// Pixels whose views differ by more than this (linear, largest channel) after exposure matching,
// and by more than this many times the typical difference, are taken for an occluder in one view.
constexpr float kOccluderDifference = 0.06f;
constexpr float kOccluderNoiseFactor = 4.0f;
constexpr std::size_t kMaxViews = 16;

cv::Mat linearRgb(const cv::Mat& rgba) {
    cv::Mat rgb(rgba.size(), CV_32FC3);
    rgba.forEach<cv::Vec4f>([&](const cv::Vec4f& p, const int* at) {
        cv::Vec3f& out = rgb.at<cv::Vec3f>(at[0], at[1]);
        for (int c = 0; c < 3; ++c) out[c] = srgbToLinear(p[c]);
    });
    return rgb;
}

cv::Mat validMask(const cv::Mat& rgba) {
    cv::Mat alpha, mask;
    cv::extractChannel(rgba, alpha, 3);
    cv::compare(alpha, 0.5, mask, cv::CMP_GT);
    return mask;
}

// The median of `values` (reordered).
float median(std::vector<float>& values) {
    if (values.empty()) return 1.0f;
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    return values[values.size() / 2];
}

// Pixel coordinates (centres at integers) of an image scaled by `scale` from those of the original.
cv::Matx33d scaling(double scale) {
    return {scale, 0.0, 0.5 * scale - 0.5, 0.0, scale, 0.5 * scale - 0.5, 0.0, 0.0, 1.0};
}

// The homography W with view(W(x)) ~ reference(x), found by ECC on grey, blurred copies, coarse to
// fine: from a copy of about 256 pixels up to kRegistrationSize_px, each level starting from the
// last one's warp, so the fine levels converge in a few iterations.
cv::Matx33d registerPyramid(const cv::Mat& reference, const cv::Mat& view, const cv::Mat& mask, const cv::Matx33d& initial,
                            double& correlation) {
    const int longer = std::max(reference.cols, reference.rows);
    const double finest = std::min(1.0, static_cast<double>(kRegistrationSize_px) / longer);
    std::vector<double> scales{finest};
    while (scales.back() * longer > 320.0) scales.push_back(scales.back() / 2.0);
    std::reverse(scales.begin(), scales.end());
    const auto grey = [](const cv::Mat& rgba, double scale) {
        cv::Mat g, small;
        cv::cvtColor(rgba, g, cv::COLOR_RGBA2GRAY);
        cv::resize(g, small, cv::Size(), scale, scale, cv::INTER_AREA);
        cv::GaussianBlur(small, small, cv::Size(0, 0), 1.0);
        return small;
    };
    cv::Matx33d warp = initial;  // in the original's pixels
    correlation = -1.0;
    for (const double scale : scales) {
        cv::Mat smallMask;
        cv::resize(mask, smallMask, cv::Size(), scale, scale, cv::INTER_NEAREST);
        const cv::Matx33d S = scaling(scale);
        cv::Mat levelWarp(cv::Matx33f(S * warp * S.inv()));
        const cv::Mat referenceLevel = grey(reference, scale), viewLevel = grey(view, scale);
        try {
            correlation = cv::findTransformECC(referenceLevel, viewLevel, levelWarp, cv::MOTION_HOMOGRAPHY,
                                               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 60, 1e-5),
                                               smallMask, 5);
            warp = S.inv() * cv::Matx33d(cv::Matx33f(levelWarp)) * S;
        } catch (const cv::Exception&) {
            // ECC gives up where an update stops raising the correlation, as with views that are
            // already in register: keep the warp of the level before and measure it.
            cv::Mat kept(cv::Matx33f(S * warp * S.inv())), warped;
            cv::warpPerspective(viewLevel, warped, kept, referenceLevel.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
            correlation = cv::computeECC(referenceLevel, warped, smallMask);
        }
    }
    return warp;
}

// registerPyramid() twice: the second time without the pixels where the registered views still
// differ much more than is typical (occluders), which otherwise pull the fit and the correlation.
cv::Matx33d registerOnto(const cv::Mat& reference, const cv::Mat& view, const cv::Mat& mask, double& correlation) {
    const cv::Matx33d first = registerPyramid(reference, view, mask, cv::Matx33d::eye(), correlation);
    cv::Mat referenceGrey, viewGrey, warped, difference;
    cv::cvtColor(reference, referenceGrey, cv::COLOR_RGBA2GRAY);
    cv::cvtColor(view, viewGrey, cv::COLOR_RGBA2GRAY);
    cv::warpPerspective(viewGrey, warped, cv::Mat(first), referenceGrey.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    cv::GaussianBlur(cv::abs(referenceGrey - warped), difference, cv::Size(0, 0), 2.0);
    std::vector<float> typical;
    for (int y = 0; y < difference.rows; y += 4)
        for (int x = 0; x < difference.cols; x += 4)
            if (mask.at<uchar>(y, x)) typical.push_back(difference.at<float>(y, x));
    const float threshold = std::max(0.03f, 3.0f * median(typical));
    cv::Mat robust = mask & (difference < threshold);
    cv::erode(robust, robust, cv::Mat(), cv::Point(-1, -1), 2);
    if (static_cast<std::size_t>(cv::countNonZero(robust)) < robust.total() / 4) robust = mask;
    const cv::Matx33d second = registerPyramid(reference, view, robust, first, correlation);
    if (!(correlation > 0.5))
        throw Error("the views do not register onto the first (correlation " + std::to_string(correlation) +
                    "): are they rectified views of the same region?");
    return second;
}

// The views, registered onto the first and in linear light, with what each shows (alpha).
struct RegisteredViews {
    std::vector<cv::Mat> rgb;    // CV_32FC3, linear
    std::vector<cv::Mat> valid;  // CV_8U: the view shows the region there
};

RegisteredViews registerViews(const std::vector<const Raster*>& views, const std::vector<cv::Mat>& masks, MergeReport* report) {
    const cv::Size size = views.front()->rgba.size();
    const std::size_t count = views.size();
    RegisteredViews out{std::vector<cv::Mat>(count), std::vector<cv::Mat>(count)};
    std::vector<cv::Mat>& rgb = out.rgb;
    std::vector<cv::Mat>& valid = out.valid;
    rgb[0] = linearRgb(views[0]->rgba);
    valid[0] = validMask(views[0]->rgba);
    for (std::size_t k = 1; k < count; ++k) {
        double correlation = 0.0;
        cv::Mat mask = valid[0] & validMask(views[k]->rgba);
        const cv::Matx33d warp = registerOnto(views[0]->rgba, views[k]->rgba, mask, correlation);
        cv::Mat registered;
        cv::warpPerspective(views[k]->rgba, registered, cv::Mat(warp), size, cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                            cv::BORDER_CONSTANT, cv::Scalar::all(0.0));
        rgb[k] = linearRgb(registered);
        valid[k] = validMask(registered);
        if (report) report->registrationCorrelation.push_back(correlation);
    }
    for (std::size_t k = 0; k < count; ++k) {
        if (k < masks.size() && !masks[k].empty()) {
            if (masks[k].size() != size) throw Error("mask " + std::to_string(k + 1) + " is not the size of its view");
            valid[k] &= (masks[k] == 0);
        }
    }
    // Exposure: a gain per channel and view, the median ratio to the first over shared pixels.
    for (std::size_t k = 1; k < count; ++k) {
        std::array<std::vector<float>, 3> ratios;
        const cv::Mat both = valid[0] & valid[k];
        for (int y = 0; y < size.height; y += 2)
            for (int x = 0; x < size.width; x += 2) {
                if (!both.at<uchar>(y, x)) continue;
                const cv::Vec3f a = rgb[0].at<cv::Vec3f>(y, x), b = rgb[k].at<cv::Vec3f>(y, x);
                for (int c = 0; c < 3; ++c)
                    if (a[c] > 0.02f && b[c] > 0.02f) ratios[static_cast<std::size_t>(c)].push_back(a[c] / b[c]);
            }
        const cv::Scalar gain(median(ratios[0]), median(ratios[1]), median(ratios[2]));
        rgb[k] = rgb[k].mul(cv::Scalar(gain[0], gain[1], gain[2]));
        if (report) report->exposureGain.push_back((gain[0] + gain[1] + gain[2]) / 3.0);
    }
    if (report) report->exposureGain.insert(report->exposureGain.begin(), 1.0);
    return out;
}

// With three or more views: the per-pixel median of the valid views is the consensus; a view more
// than the threshold from it shows something else there.
void dropOutliersOfTheMedian(const RegisteredViews& views, std::vector<cv::Mat>& weight) {
    const std::vector<cv::Mat>& rgb = views.rgb;
    const std::vector<cv::Mat>& valid = views.valid;
    const std::size_t count = rgb.size();
    weight[0].forEach<float>([&](float&, const int* at) {
        const int y = at[0], x = at[1];
        std::array<std::array<float, kMaxViews>, 3> values;
        std::size_t shown = 0;
        for (std::size_t k = 0; k < count; ++k) {
            if (!valid[k].at<uchar>(y, x)) continue;
            const cv::Vec3f& p = rgb[k].at<cv::Vec3f>(y, x);
            for (std::size_t c = 0; c < 3; ++c) values[c][shown] = p[static_cast<int>(c)];
            ++shown;
        }
        if (shown < 3) return;
        cv::Vec3f consensus;
        for (std::size_t c = 0; c < 3; ++c) {
            std::nth_element(values[c].begin(), values[c].begin() + static_cast<std::ptrdiff_t>(shown / 2),
                             values[c].begin() + static_cast<std::ptrdiff_t>(shown));
            consensus[static_cast<int>(c)] = values[c][shown / 2];
        }
        for (std::size_t k = 0; k < count; ++k) {
            if (!valid[k].at<uchar>(y, x)) continue;
            const cv::Vec3f d = rgb[k].at<cv::Vec3f>(y, x) - consensus;
            if (std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])}) > kOccluderDifference) weight[k].at<float>(y, x) = 0.0f;
        }
    });
}

// With two views: where they differ, one shows an occluder. Per region of difference, the view
// whose pixels just inside its border match the agreed facade just outside it continues the
// facade; the other has an edge there.
void dropTheOccludedOfTwo(const RegisteredViews& views, std::vector<cv::Mat>& weight) {
    const std::vector<cv::Mat>& rgb = views.rgb;
    const std::vector<cv::Mat>& valid = views.valid;
    const cv::Size size = rgb[0].size();
    cv::Mat difference(size, CV_32F);
    difference.forEach<float>([&](float& d, const int* at) {
        const cv::Vec3f e = rgb[0].at<cv::Vec3f>(at[0], at[1]) - rgb[1].at<cv::Vec3f>(at[0], at[1]);
        d = std::max({std::abs(e[0]), std::abs(e[1]), std::abs(e[2])});
    });
    const cv::Mat both = valid[0] & valid[1];
    std::vector<float> shared;
    for (int y = 0; y < size.height; y += 3)
        for (int x = 0; x < size.width; x += 3)
            if (both.at<uchar>(y, x)) shared.push_back(difference.at<float>(y, x));
    const float threshold = std::max(kOccluderDifference, kOccluderNoiseFactor * median(shared));
    cv::Mat differs = (difference > threshold) & both;
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
    cv::morphologyEx(differs, differs, cv::MORPH_OPEN, kernel);
    cv::morphologyEx(differs, differs, cv::MORPH_CLOSE, kernel, cv::Point(-1, -1), 2);
    cv::dilate(differs, differs, kernel);  // an occluder's soft edge with it
    cv::Mat labels;
    const int regions = cv::connectedComponents(differs, labels, 8, CV_32S);
    for (int region = 1; region < regions; ++region) {
        const cv::Mat inside = labels == region;
        cv::Mat grown, shrunk;
        cv::dilate(inside, grown, kernel, cv::Point(-1, -1), 2);
        cv::erode(inside, shrunk, kernel, cv::Point(-1, -1), 1);
        const cv::Mat outerRing = grown & ~inside & both & ~differs, innerRing = inside & ~shrunk;
        if (cv::countNonZero(outerRing) == 0 || cv::countNonZero(innerRing) == 0) continue;
        const cv::Scalar agreed = (cv::mean(rgb[0], outerRing) + cv::mean(rgb[1], outerRing)) * 0.5;
        double mismatch[2];
        for (int k = 0; k < 2; ++k) {
            const cv::Scalar inner = cv::mean(rgb[static_cast<std::size_t>(k)], innerRing);
            mismatch[k] = std::abs(inner[0] - agreed[0]) + std::abs(inner[1] - agreed[1]) + std::abs(inner[2] - agreed[2]);
        }
        const std::size_t occluded = mismatch[0] > mismatch[1] ? 0 : 1;
        weight[occluded].setTo(0.0f, inside);
    }
}

// The views blended by `weight`, feathered (a soft seam, no halo of an occluder), never onto a
// view's invalid pixels; in sRGB with alpha.
Raster blendViews(const RegisteredViews& views, const std::vector<cv::Mat>& weight, double px_per_m) {
    const std::vector<cv::Mat>& rgb = views.rgb;
    const std::vector<cv::Mat>& valid = views.valid;
    const std::size_t count = rgb.size();
    const cv::Size size = rgb[0].size();
    cv::Mat sum = cv::Mat::zeros(size, CV_32F);
    cv::Mat blended = cv::Mat::zeros(size, CV_32FC3);
    for (std::size_t k = 0; k < count; ++k) {
        cv::Mat soft;
        cv::erode(weight[k], soft, cv::Mat(), cv::Point(-1, -1), 2);
        cv::GaussianBlur(soft, soft, cv::Size(0, 0), 1.5);
        soft.setTo(0.0f, ~valid[k]);
        cv::Mat soft3;
        cv::merge(std::vector<cv::Mat>{soft, soft, soft}, soft3);
        blended += rgb[k].mul(soft3);
        sum += soft;
    }
    // Where feathering left no weight (a sliver), the views' plain mean.
    Raster out;
    out.px_per_m = px_per_m;
    out.rgba.create(size, CV_32FC4);
    out.rgba.forEach<cv::Vec4f>([&](cv::Vec4f& p, const int* at) {
        const int y = at[0], x = at[1];
        float total = sum.at<float>(y, x);
        cv::Vec3f colour = blended.at<cv::Vec3f>(y, x);
        if (total < 1e-3f) {
            colour = cv::Vec3f(0.0f, 0.0f, 0.0f);
            total = 0.0f;
            for (std::size_t k = 0; k < count; ++k)
                if (valid[k].at<uchar>(y, x)) colour += rgb[k].at<cv::Vec3f>(y, x), total += 1.0f;
        }
        if (total <= 0.0f) {
            p = cv::Vec4f(0.0f, 0.0f, 0.0f, 0.0f);
            return;
        }
        for (int c = 0; c < 3; ++c) p[c] = linearToSrgb(std::clamp(colour[c] / total, 0.0f, 1.0f));
        p[3] = 1.0f;
    });
    return out;
}

}  // namespace

Raster mergeViews(const std::vector<const Raster*>& views, const std::vector<cv::Mat>& masks, MergeReport* report) {
    if (views.size() < 2) throw Error("merge needs two or more inputs");
    if (views.size() > kMaxViews) throw Error("merge takes at most " + std::to_string(kMaxViews) + " views");
    const cv::Size size = views.front()->rgba.size();
    for (const Raster* view : views)
        if (view->rgba.size() != size)
            throw Error("the views differ in size (" + std::to_string(size.width) + "x" + std::to_string(size.height) + " and " +
                        std::to_string(view->rgba.cols) + "x" + std::to_string(view->rgba.rows) +
                        "): rectify them to the same size_m and px_per_m");
    if (report) *report = {};
    const RegisteredViews registered = registerViews(views, masks, report);
    std::vector<cv::Mat> weight(views.size());
    for (std::size_t k = 0; k < views.size(); ++k) registered.valid[k].convertTo(weight[k], CV_32F, 1.0 / 255.0);
    if (views.size() >= 3) dropOutliersOfTheMedian(registered, weight);
    else dropTheOccludedOfTwo(registered, weight);
    return blendViews(registered, weight, views.front()->px_per_m);
}

}  // namespace cw::textures::detail
