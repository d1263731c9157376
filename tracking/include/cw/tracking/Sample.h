#pragma once
/// \file
/// What a tracker delivers: one sample per target (head, wand, body 3, ...) with a 6-DoF pose,
/// buttons and analogue axes, stamped with the tracker's clock (TrackerOptions::clock: the steady
/// clock unless a test drives one).
///
/// Frames (DESIGN.md): a device reports in its own frame; the tracker maps every pose into the
/// physical *wall* frame with its `T_wall_device` before anyone sees it, so consumers only ever get
/// wall-frame metres and unit quaternions.

#include <array>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace cw::tracking {

/// A rigid pose: position in metres and orientation as a unit quaternion (w, x, y, z).
struct Pose {
    glm::dvec3 position_m{0.0};
    glm::dquat orientation{1.0, 0.0, 0.0, 0.0};
};

/// A rigid transform T_A_B (maps B coordinates into A): p_A = rotation * p_B + translation_m.
struct RigidTransform {
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 translation_m{0.0};

    Pose apply(const Pose& pose_B) const noexcept {
        return {rotation * pose_B.position_m + translation_m, glm::normalize(rotation * pose_B.orientation)};
    }
    glm::dvec3 apply(const glm::dvec3& p_B) const noexcept { return rotation * p_B + translation_m; }
};

/// Buttons and axes a sample can carry (a Flystick has up to 8 buttons and 2 joystick axes, a
/// SpaceMouse 6 axes and up to 32 buttons).
inline constexpr std::size_t kMaxAxes = 8;

/// One target's state at one instant. Plain, trivially copyable data: it crosses threads through
/// SampleBoard's lock-free slots.
struct TrackerSample {
    /// Clock::now_s() of the tracker's clock when the sample arrived (the packet was received, the
    /// frame decoded): the one time base of samples, filters and frames.
    double time_s = 0.0;
    /// The device's own timestamp in seconds (DTrack `ts`, a replay file's time); NaN when it has none.
    double deviceTime_s = std::numeric_limits<double>::quiet_NaN();
    /// The device's frame counter (DTrack `fr`), or a running count for devices without one.
    std::uint64_t frame = 0;
    Pose pose;             ///< wall frame (see the file comment); meaningful only when hasPose
    bool hasPose = false;  ///< false for pure input devices (a SpaceMouse) and untracked bodies
    float quality = 1.0f;  ///< the device's tracking quality in [0, 1] where it gives one
    std::uint32_t buttons = 0;   ///< bit i set: button i pressed
    std::uint8_t axisCount = 0;  ///< how many of `axes` are used
    std::array<float, kMaxAxes> axes{};  ///< analogue axes, each in [-1, 1]
};
static_assert(std::is_trivially_copyable_v<TrackerSample>);

}  // namespace cw::tracking
