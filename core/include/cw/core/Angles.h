#pragma once
/// \file
/// Angles: degrees to radians and back from std::numbers::pi, and the one wrap into (-pi, pi].

#include <cmath>
#include <numbers>

namespace cw {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

constexpr double radiansFromDegrees(double angle_deg) noexcept { return angle_deg * kDegToRad; }
constexpr double degreesFromRadians(double angle_rad) noexcept { return angle_rad * kRadToDeg; }

/// `angle_rad` wrapped into (-pi, pi]. A non-finite angle gives 0: navigation must never turn a
/// NaN from a device or a degenerate drag into a NaN view; readers that must refuse such input
/// (a camera path file) check it before they wrap.
inline double wrapAngle_rad(double angle_rad) noexcept {
    if (!std::isfinite(angle_rad)) return 0.0;
    double wrapped = std::remainder(angle_rad, 2.0 * std::numbers::pi);  // [-pi, pi]
    if (wrapped <= -std::numbers::pi) wrapped += 2.0 * std::numbers::pi;
    return wrapped;
}

}  // namespace cw
