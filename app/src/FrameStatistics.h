#pragma once
// Frame times and counts of a headless or benchmark run, summarised as the stats JSON of
// `citywall view --headless --stats FILE.json`.

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include <cw/render/Renderer.h>

namespace cw::app {

class FrameStatistics {
public:
    /// One frame: its wall time (render + glFinish, no file writing) and the renderer's counts.
    void add(double frame_ms, const render::FrameStats& stats);

    std::size_t frames() const noexcept { return m_frame_ms.size(); }
    double min_ms() const;
    double median_ms() const;
    double max_ms() const;
    double mean_ms() const;
    /// Medians over the frames (counts vary with culling along a path).
    std::uint32_t medianDrawCalls() const;
    std::uint32_t medianTriangles() const;
    /// The least of one pass's times over the frames (render::FrameStats::pass_ms; 0 unless its
    /// passes were timed): on a shared machine, the figure least disturbed by other work.
    double minPass_ms(render::Pass pass) const;

    /// {"frames", "fps_median", "frame_ms": {"min", "median", "max", "mean"}, "draw_calls",
    /// "triangles", "culled_nodes", "per_frame": [{"ms", "draw_calls", "triangles"}, ...]}.
    nlohmann::json toJson() const;

private:
    std::vector<double> m_frame_ms;
    std::vector<render::FrameStats> m_stats;
};

}  // namespace cw::app
