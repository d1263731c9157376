#pragma once
// The stereo depth of each frame of a headless run, for `view --stats` ("stereo_depth"): comfort
// or physical, the zero-parallax distance, the eye separation and the disparity range that the
// frame's depth (Renderer::probedDepth()) shows under them, in percent of the eye's image width
// (negative crossed, in front of the zero-parallax plane).

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include <cw/render/DepthImage.h>
#include <cw/render/StereoViews.h>

#include "FrameState.h"

namespace cw::app {

struct StereoDepthRecord {
    std::uint64_t frame = 0;
    bool comfort = false;
    double focus_city_m = 0.0;          ///< the zero-parallax distance (physical: the screen's)
    double eyeSeparation_city_m = 0.0;  ///< the eyes' separation in the city
    bool geometry = false;              ///< the depth showed some (else the range is 0 to 0)
    double nearest_city_m = 0.0;
    double farthest_city_m = 0.0;
    double disparityMin_percent = 0.0;  ///< of the nearest geometry
    double disparityMax_percent = 0.0;  ///< of the farthest
};

/// The record of `state` drawn on `screen` (from state.head), with `depth` its probed depth.
StereoDepthRecord stereoDepthOf(const FrameState& state, const render::Screen& screen, const render::DepthImage& depth);

class StereoDepthLog {
public:
    void add(const StereoDepthRecord& record) { m_records.push_back(record); }
    const std::vector<StereoDepthRecord>& records() const noexcept { return m_records; }
    /// [{"frame", "stereo": "comfort" | "physical", "focus_m", "eye_separation_m", "nearest_m",
    /// "farthest_m", "disparity_percent": [min, max]}, ...]; city metres, nearest and farthest
    /// null where the frame showed sky alone.
    nlohmann::json toJson() const;

private:
    std::vector<StereoDepthRecord> m_records;
};

}  // namespace cw::app
