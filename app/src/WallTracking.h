#pragma once
// The trackers of a wall, read once per frame on the render thread: the head target filtered,
// predicted and faulted (hold, ease to the default head) into the HeadPose the views are made
// from, and the hand target turned into navigation. Nothing here waits: a tracker that has gone
// quiet only changes what the overlay says.

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <cw/core/Clock.h>
#include <cw/render/Navigation.h>
#include <cw/render/StereoViews.h>
#include <cw/render/WallConfig.h>
#include <cw/tracking/Replay.h>
#include <cw/tracking/TargetFilter.h>
#include <cw/tracking/Tracker.h>

#include "HandNavigation.h"

namespace cw::app {

/// What the trackers say this frame.
struct TrackedFrame {
    render::HeadPose head;  ///< wall frame: tracked, or the default head
    tracking::TargetState headState = tracking::TargetState::Waiting;
    render::NavigationInput navigation;  ///< from the hand device (zero without one)
    HandActions actions;
    /// One line for the overlay while the head is not live ("head tracking lost: holding"), or
    /// empty when all is well (or the wall tracks no head).
    std::string status;
};

/// The wall's filter values as the tracking module takes them.
tracking::TargetFilterSettings filterSettingsOf(const render::WallFiltering& filtering);

class WallTracking {
public:
    /// Starts every tracker of `wall` plus `extraSpecs` (from --tracker; identity T_wall_device
    /// unless the wall lists the same spec). With `recordPath`, every sample of every tracker is
    /// recorded there (replay CSV, wall frame), committed by finishRecording().
    /// \throws cw::Error with a one-line message for a bad spec or an
    /// unwritable record file ("--record: ...").
    /// `clock` stamps every sample and times the head's hold and ease (tests drive a ManualClock);
    /// it must outlive this object.
    WallTracking(const render::WallConfig& wall, std::span<const std::string> extraSpecs,
                 const std::optional<std::filesystem::path>& recordPath, const Clock& clock = steadyClock());
    ~WallTracking();

    /// The head and hand now (on the clock given to the constructor).
    TrackedFrame update();

    /// For runs that drive the clock themselves (headless views): waits until every replay
    /// tracker has published what is due by now, so that each frame sees the same samples on
    /// every run. \throws cw::Error naming the tracker when one has not within 10 s (real time).
    void awaitPlayback() const;

    /// The newest sample of `target` from whichever tracker reports it.
    std::optional<tracking::TrackerSample> latest(std::string_view target) const;

    std::span<const std::unique_ptr<tracking::Tracker>> trackers() const noexcept { return m_trackers; }
    bool tracksHead() const noexcept { return !m_headTarget.empty(); }

    /// Renames the recording into place. \throws cw::Error ("--record: ...") when it cannot.
    void finishRecording();

private:
    const Clock& m_clock;
    std::string m_headTarget;
    std::string m_handTarget;
    tracking::TargetFilter m_headFilter;
    std::optional<HandNavigation> m_hand;
    std::mutex m_recordMutex;  // device threads record concurrently
    std::optional<tracking::ReplayWriter> m_recorder;
    std::vector<std::unique_ptr<tracking::Tracker>> m_trackers;  // last: stopped before what they use
};

}  // namespace cw::app
