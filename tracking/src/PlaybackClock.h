#pragma once
// Pacing recorded input (replay CSV files, recorded HID report streams) against the tracker's clock.

#include <chrono>
#include <initializer_list>
#include <string>
#include <string_view>

#include <cw/core/Clock.h>
#include <cw/tracking/TrackerSpec.h>

namespace cw::tracking::detail {

/// The `speed` option of a playback spec: a positive factor ("1", "2.5") or "max" (as fast as
/// possible, returned as +infinity). 1 when the option is absent; throws cw::Error ("speed 'X'
/// is not ...") for anything else.
double parsePlaybackSpeed(const TrackerSpec& spec);

/// A boolean option ("1", "0", "true", "false"); `fallback` when absent. Throws cw::Error naming
/// the key for anything else.
bool parseBoolOption(const TrackerSpec& spec, const std::string& key, bool fallback);

/// Throws cw::Error naming the first option of `spec` that is not in `known` (the message lists
/// the known ones).
void checkKnownOptions(const TrackerSpec& spec, std::initializer_list<std::string_view> known);

/// Maps file time to the tracker's clock (cw::Clock seconds): file time `origin_s` happens at
/// the clock time given to start(), later file times `speed` times faster. With speed +infinity
/// everything is due at once.
class PlaybackClock {
public:
    explicit PlaybackClock(double speed) noexcept : m_speed(speed) {}

    /// File time `origin_s` is clock time `now_s`.
    void start(double origin_s, double now_s) noexcept {
        m_origin_s = origin_s;
        m_start_s = now_s;
        m_started = true;
    }
    /// Forgets the start: the next poll starts the clock again (a device reopened).
    void reset() noexcept { m_started = false; }
    bool started() const noexcept { return m_started; }

    /// The clock time at which file time `file_s` is due. A time before the origin is due at start.
    double dueAt(double file_s) const noexcept;

    double speed() const noexcept { return m_speed; }

private:
    double m_speed;
    double m_origin_s = 0.0;
    double m_start_s = 0.0;
    bool m_started = false;
};

/// Waits on `clock` until clock time `due_s`, at most until `realDeadline` passes (a simulated
/// clock may not move at all). true when `due_s` was reached.
bool waitForDue(const Clock& clock, double due_s, std::chrono::steady_clock::time_point realDeadline);

}  // namespace cw::tracking::detail
