#include "FrameStatistics.h"

#include <algorithm>
#include <numeric>

namespace cw::app {
namespace {

template <typename T>
T medianOf(std::vector<T> values) {
    if (values.empty()) return T{};
    const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return *middle;
}

}  // namespace

void FrameStatistics::add(double frame_ms, const render::FrameStats& stats) {
    m_frame_ms.push_back(frame_ms);
    m_stats.push_back(stats);
}

double FrameStatistics::min_ms() const {
    return m_frame_ms.empty() ? 0.0 : *std::min_element(m_frame_ms.begin(), m_frame_ms.end());
}
double FrameStatistics::max_ms() const {
    return m_frame_ms.empty() ? 0.0 : *std::max_element(m_frame_ms.begin(), m_frame_ms.end());
}
double FrameStatistics::median_ms() const { return medianOf(m_frame_ms); }
double FrameStatistics::mean_ms() const {
    return m_frame_ms.empty() ? 0.0 : std::accumulate(m_frame_ms.begin(), m_frame_ms.end(), 0.0) / double(m_frame_ms.size());
}

std::uint32_t FrameStatistics::medianDrawCalls() const {
    std::vector<std::uint32_t> values;
    for (const render::FrameStats& stats : m_stats) values.push_back(stats.drawCalls);
    return medianOf(values);
}

std::uint32_t FrameStatistics::medianTriangles() const {
    std::vector<std::uint32_t> values;
    for (const render::FrameStats& stats : m_stats) values.push_back(stats.triangles);
    return medianOf(values);
}

double FrameStatistics::minPass_ms(render::Pass pass) const {
    double least = 0.0;
    for (std::size_t i = 0; i < m_stats.size(); ++i) {
        const double ms = m_stats[i].pass_ms[static_cast<std::size_t>(pass)];
        least = i == 0 ? ms : std::min(least, ms);
    }
    return least;
}

nlohmann::json FrameStatistics::toJson() const {
    nlohmann::json perFrame = nlohmann::json::array();
    std::vector<std::uint32_t> culled;
    for (std::size_t i = 0; i < m_frame_ms.size(); ++i) {
        perFrame.push_back({{"ms", m_frame_ms[i]},
                            {"draw_calls", m_stats[i].drawCalls},
                            {"triangles", m_stats[i].triangles},
                            {"culled_nodes", m_stats[i].nodesCulled}});
        culled.push_back(m_stats[i].nodesCulled);
    }
    const double median = median_ms();
    return {{"frames", frames()},
            {"fps_median", median > 0.0 ? 1000.0 / median : 0.0},
            {"frame_ms", {{"min", min_ms()}, {"median", median}, {"max", max_ms()}, {"mean", mean_ms()}}},
            {"draw_calls", medianDrawCalls()},
            {"triangles", medianTriangles()},
            {"culled_nodes", medianOf(culled)},
            {"per_frame", perFrame}};
}

}  // namespace cw::app
