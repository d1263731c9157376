#include "StereoDepthLog.h"

#include <algorithm>

#include <cw/render/ComfortStereo.h>

namespace cw::app {

StereoDepthRecord stereoDepthOf(const FrameState& state, const render::Screen& screen, const render::DepthImage& depth) {
    StereoDepthRecord record;
    record.frame = state.frame;
    const double wallPerCity = render::uniformScale(state.T_wall_city);
    const render::ScreenBasis basis = render::screenBasis(screen);
    const double headToScreen_m = std::max(glm::dot(state.head.position_wall_m - screen.pa_m, basis.normal), render::kMinEyeToScreen_m);
    const double widthPerDistance = basis.width_m / headToScreen_m;
    record.comfort = state.comfort && state.stereo != render::StereoMode::Mono;
    if (record.comfort) {
        record.focus_city_m = state.comfortFocus_city_m;
        record.eyeSeparation_city_m = state.comfortEyeSeparation_city_m;
    } else {
        // Physical: zero parallax on the screen itself (convergedStereoViews() with the screen's distance).
        record.focus_city_m = headToScreen_m / wallPerCity;
        record.eyeSeparation_city_m = state.stereo == render::StereoMode::Mono ? 0.0 : state.ipd_m / wallPerCity;
    }
    const std::optional<render::DepthSpan> span_wall = render::measureDepthSpan(depth);
    if (!span_wall || !(record.focus_city_m > 0.0)) return record;
    const render::DepthSpan span = render::scaledSpan(*span_wall, wallPerCity);
    record.geometry = true;
    record.nearest_city_m = span.nearest;
    record.farthest_city_m = span.farthest;
    const auto percent = [&](double distance) {
        return 100.0 * render::comfortDisparity(record.eyeSeparation_city_m, record.focus_city_m, widthPerDistance, distance);
    };
    record.disparityMin_percent = percent(span.nearest);
    record.disparityMax_percent = percent(span.farthest);
    return record;
}

nlohmann::json StereoDepthLog::toJson() const {
    nlohmann::json frames = nlohmann::json::array();
    for (const StereoDepthRecord& r : m_records) {
        nlohmann::json frame = {{"frame", r.frame},
                                {"stereo", r.comfort ? "comfort" : "physical"},
                                {"focus_m", r.focus_city_m},
                                {"eye_separation_m", r.eyeSeparation_city_m},
                                {"nearest_m", nullptr},
                                {"farthest_m", nullptr},
                                {"disparity_percent", {r.disparityMin_percent, r.disparityMax_percent}}};
        if (r.geometry) {
            frame["nearest_m"] = r.nearest_city_m;
            frame["farthest_m"] = r.farthest_city_m;
        }
        frames.push_back(std::move(frame));
    }
    return frames;
}

}  // namespace cw::app
