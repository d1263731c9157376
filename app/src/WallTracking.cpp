#include "WallTracking.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <cw/core/Error.h>
#include <cw/tracking/SpaceMouse.h>

namespace cw::app {
namespace {

tracking::Pose poseOf(const render::HeadPose& head) { return {head.position_wall_m, head.R_wall_head}; }

render::HeadPose headOf(const tracking::Pose& pose) { return {pose.position_m, pose.orientation}; }

}  // namespace

tracking::TargetFilterSettings filterSettingsOf(const render::WallFiltering& filtering) {
    tracking::TargetFilterSettings settings;
    settings.filter = filtering.filter;
    settings.position.minCutoff_hz = filtering.positionMinCutoff_hz;
    settings.position.beta = filtering.positionBeta;
    settings.orientation.minCutoff_hz = filtering.orientationMinCutoff_hz;
    settings.orientation.beta = filtering.orientationBeta;
    settings.predict = filtering.predict_ms > 0.0;
    settings.predict_ms = filtering.predict_ms;
    settings.timeout_s = filtering.timeout_s;
    settings.hold_s = filtering.hold_s;
    settings.ease_s = filtering.ease_s;
    settings.recover_s = filtering.recover_s;
    return settings;
}

WallTracking::WallTracking(const render::WallConfig& wall, std::span<const std::string> extraSpecs,
                           const std::optional<std::filesystem::path>& recordPath, const Clock& clock)
    : m_clock(clock), m_headTarget(wall.headTarget), m_handTarget(wall.handTarget),
      m_headFilter(filterSettingsOf(wall.filtering), poseOf(wall.defaultHead)) {
    if (const auto device = handDeviceOf(m_handTarget)) m_hand.emplace(*device);
    else if (!m_handTarget.empty())
        throw Error("wall '" + wall.name + "': hand_target '" + m_handTarget +
                                 "' is neither a flystick<id> nor spacemouse");
    if (recordPath) {
        // The file's message, with the option that named it.
        m_recorder = withContext("--record", [&] { return tracking::ReplayWriter::create(*recordPath); });
    }
    std::vector<render::WallTracker> all = wall.trackers;
    for (const std::string& spec : extraSpecs) {
        const bool listed = std::any_of(all.begin(), all.end(), [&](const auto& t) { return t.spec == spec; });
        if (!listed) all.push_back({spec, {1.0, 0.0, 0.0, 0.0}, glm::dvec3(0.0)});
    }
    for (const render::WallTracker& wallTracker : all) {
        tracking::TrackerOptions options;
        options.T_wall_device = {wallTracker.rotation, wallTracker.translation_m};
        options.clock = &m_clock;
        if (m_recorder)
            options.onSample = [this](std::string_view target, const tracking::TrackerSample& sample) {
                const std::lock_guard lock(m_recordMutex);
                m_recorder->write(target, sample, sample.time_s);
            };
        m_trackers.push_back(tracking::Tracker::open(wallTracker.spec, std::move(options)));
    }
}

WallTracking::~WallTracking() {
    m_trackers.clear();  // stop the device threads before the recorder they write to goes
}

std::optional<tracking::TrackerSample> WallTracking::latest(std::string_view target) const {
    std::optional<tracking::TrackerSample> newest;
    for (const auto& tracker : m_trackers)
        if (auto sample = tracker->latest(target); sample && (!newest || sample->time_s > newest->time_s))
            newest = sample;
    return newest;
}

void WallTracking::awaitPlayback() const {
    // Generous: a replay thread that is merely descheduled catches up in microseconds.
    constexpr std::chrono::seconds kPlaybackDeadline{10};
    const double now_s = m_clock.now_s();
    for (const auto& tracker : m_trackers)
        if (!tracker->awaitPlayback(now_s, kPlaybackDeadline))
            throw Error("tracker '" + tracker->name() + "': its replay did not catch up within " +
                        std::to_string(kPlaybackDeadline.count()) + " s");
}

TrackedFrame WallTracking::update() {
    const double now_s = m_clock.now_s();
    TrackedFrame frame;
    if (m_headTarget.empty()) {
        frame.head = headOf(m_headFilter.update(std::nullopt, now_s).pose);
    } else {
        const tracking::TargetEstimate estimate = m_headFilter.update(latest(m_headTarget), now_s);
        frame.head = headOf(estimate.pose);
        frame.headState = estimate.state;
        char status[160];
        switch (estimate.state) {
        case tracking::TargetState::Live: break;
        case tracking::TargetState::Waiting:
            std::snprintf(status, sizeof status, "Head tracking: waiting for '%s'", m_headTarget.c_str());
            frame.status = status;
            break;
        default:
            std::snprintf(status, sizeof status, "Head tracking lost (%.1f s): %s", estimate.age_s,
                          estimate.state == tracking::TargetState::Holding ? "holding the last pose"
                          : estimate.state == tracking::TargetState::Easing ? "returning to the default head"
                                                                           : "default head");
            frame.status = status;
            break;
        }
    }
    if (m_hand) {
        // A hand device that went away stops the motion instead of flying on: a Flystick streams
        // with every DTrack frame, so silence means it is gone; a SpaceMouse at rest is silent, so
        // only its device being closed (unplugged) counts.
        std::optional<tracking::TrackerSample> hand;
        for (const auto& tracker : m_trackers)
            if (auto sample = tracker->latest(m_handTarget); sample && (!hand || sample->time_s > hand->time_s)) {
                hand = sample;
                const bool quiet = now_s - sample->time_s > m_headFilter.settings().timeout_s;
                if (m_handTarget == tracking::kSpaceMouseTarget ? !tracker->connected() : quiet) hand.reset();
            }
        frame.navigation = m_hand->update(hand, frame.actions);
    }
    return frame;
}

void WallTracking::finishRecording() {
    if (!m_recorder) return;
    m_trackers.clear();
    withContext("--record", [&] { m_recorder->commit(); });
    m_recorder.reset();
}

}  // namespace cw::app
