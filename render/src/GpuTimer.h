#pragma once
/// \file
/// GPU frame time from GL_TIME_ELAPSED queries, read back frames later without ever waiting.

#include <array>

#include "gl/GlObjects.h"

namespace cw::render::detail {

class GpuTimer {
public:
    GpuTimer();

    /// Starts timing a frame (the previous one must have ended).
    void begin() noexcept;
    /// Ends it and collects every finished earlier frame.
    void end() noexcept;
    /// The newest finished frame's GPU time, milliseconds; 0 until one has finished.
    double latest_ms() const noexcept { return m_latest_ms; }

private:
    static constexpr std::size_t kQueries = 4;
    std::array<gl::Query, kQueries> m_queries;
    std::array<bool, kQueries> m_pending{};
    std::size_t m_next = 0;
    bool m_running = false;
    double m_latest_ms = 0.0;
};

}  // namespace cw::render::detail
