#pragma once
/// \file
/// What the render thread does with a target's newest sample each frame: filter it (One Euro),
/// predict it forward (constant velocity, to cover the pipeline's latency), and ride out faults.
/// When no sample has come for longer than `timeout_s` the last pose is held for `hold_s`, then
/// eased over `ease_s` to the configured default pose (a user who walked out of the tracked volume
/// should not leave the image frozen in a strange perspective); when samples come back the shown
/// pose eases to them over `recover_s` instead of jumping. Plain, single-threaded, never blocks.
///
///     TargetFilter head(settings, wall.defaultHead);
///     const TargetEstimate estimate = head.update(tracker.latest("body0"), clock.now_s());

#include <optional>
#include <string_view>

#include <cw/tracking/OneEuroFilter.h>
#include <cw/tracking/Sample.h>

namespace cw::tracking {

struct TargetFilterSettings {
    bool filter = true;  ///< One Euro on position and orientation
    /// Head tracking defaults: 1 Hz at rest removes millimetre jitter of optical trackers; beta 3
    /// per m/s raises the cutoff to ~4 Hz at a walking head's 1 m/s.
    OneEuroSettings position{.minCutoff_hz = 1.0, .beta = 3.0, .derivativeCutoff_hz = 1.0};
    OneEuroSettings orientation{.minCutoff_hz = 1.0, .beta = 1.0, .derivativeCutoff_hz = 1.0};
    bool predict = false;  ///< constant-velocity prediction by predict_ms past the frame time
    double predict_ms = 0.0;
    /// Prediction never reaches further than this past the sample, whatever the sample's age (a
    /// stalled device must not send the head flying).
    double maxPrediction_ms = 100.0;
    double timeout_s = 0.25;  ///< no sample for longer: the target is lost
    double hold_s = 1.0;      ///< then the last pose is held this long
    double ease_s = 1.0;      ///< then eased to the default pose over this long
    double recover_s = 0.25;  ///< back from a dropout: eased onto the live pose over this long
};

enum class TargetState {
    Waiting,     ///< no sample yet: the default pose
    Live,        ///< fresh samples (maybe still easing back from a dropout)
    Holding,     ///< lost, holding the last pose
    Easing,      ///< lost, easing to the default pose
    Default,     ///< lost for good: the default pose
};

/// "waiting", "live", "holding", "easing", "default".
std::string_view toString(TargetState state) noexcept;

struct TargetEstimate {
    Pose pose;
    TargetState state = TargetState::Waiting;
    double age_s = 0.0;  ///< since the newest sample arrived (0 while Waiting)
    std::optional<TrackerSample> sample;  ///< the newest raw sample (buttons, axes), if any
};

class TargetFilter {
public:
    TargetFilter(TargetFilterSettings settings, Pose defaultPose);

    /// Advances to `now_s` (the samples' clock) with `newest`, the target's newest sample (the same
    /// sample again, or std::nullopt, when nothing new came). Samples without a pose count as
    /// arrivals for buttons and axes but leave the pose alone.
    TargetEstimate update(const std::optional<TrackerSample>& newest, double now_s);

    const TargetFilterSettings& settings() const noexcept { return m_settings; }
    void setDefaultPose(const Pose& pose) noexcept { m_defaultPose = pose; }

private:
    Pose livePose(double now_s) const;

    TargetFilterSettings m_settings;
    Pose m_defaultPose;
    OneEuroVectorFilter m_position;
    OneEuroRotationFilter m_orientation;
    std::optional<TrackerSample> m_newest;  // newest sample with a pose
    Pose m_filtered;                        // its filtered pose
    double m_lastArrival_s = -1.0;
    Pose m_shown;                           // what the last update returned
    Pose m_held;                            // the last live pose shown: held, then eased from
    Pose m_recoverFrom;
    double m_recoverStart_s = -1.0;
    bool m_lost = true;
};

/// Interpolates positions linearly and orientations by slerp, t in [0, 1].
Pose interpolate(const Pose& a, const Pose& b, double t) noexcept;

}  // namespace cw::tracking
