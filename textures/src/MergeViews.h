#pragma once
// The `merge` op (seed 001 §3): rectified views of one facade region into one image without the
// occluders each view has (a car, a tree, a pedestrian).

#include <vector>

#include "ImageOps.h"

namespace cw::textures::detail {

struct MergeReport {
    std::vector<double> registrationCorrelation;  ///< per view after the first: ECC's correlation (1: perfect)
    std::vector<double> exposureGain;             ///< per view: the linear gain that matched it to the first
};

/// Registers every view onto the first (ECC, a homography, sub-pixel), matches its exposure (a
/// linear gain per channel, the median ratio over the pixels both show), and blends: where the
/// views agree, their mean; where they differ, each region from the views that agree with the
/// robust consensus (three or more: the per-pixel median), or with two, from the view whose
/// content continues the surrounding facade across the region's border (an occluder's edge does
/// not). `masks` (optional, per view, CV_8U, non-zero: occluded by hand) are never taken.
/// \throws cw::Error (no prefix) for views of different sizes or a registration that fails.
Raster mergeViews(const std::vector<const Raster*>& views, const std::vector<cv::Mat>& masks, MergeReport* report = nullptr);

}  // namespace cw::textures::detail
