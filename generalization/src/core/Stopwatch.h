#pragma once
/// \file
/// The stage timings of the generalization's report (`GeneralizationStats` seconds): wall time
/// measured on the steady clock. Only reported, never decided on.

#include <chrono>

namespace cw::generalization::core {

using Clock = std::chrono::steady_clock;

/// Seconds from `start` to now.
inline double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace cw::generalization::core
