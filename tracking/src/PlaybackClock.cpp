#include "PlaybackClock.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include <cw/core/Error.h>

namespace cw::tracking::detail {

double parsePlaybackSpeed(const TrackerSpec& spec) {
    const std::optional<std::string> text = spec.option("speed");
    if (!text) return 1.0;
    if (*text == "max") return std::numeric_limits<double>::infinity();
    double speed = 0.0;
    const char* end = text->data() + text->size();
    const auto [stop, ec] = std::from_chars(text->data(), end, speed);
    if (ec != std::errc{} || stop != end || !std::isfinite(speed) || speed <= 0.0)
        throw Error("speed '" + *text + "' is not a positive number or 'max'");
    return speed;
}

bool parseBoolOption(const TrackerSpec& spec, const std::string& key, bool fallback) {
    const std::optional<std::string> text = spec.option(key);
    if (!text) return fallback;
    if (*text == "1" || *text == "true") return true;
    if (*text == "0" || *text == "false") return false;
    throw Error(key + " '" + *text + "' is not 1, 0, true or false");
}

void checkKnownOptions(const TrackerSpec& spec, std::initializer_list<std::string_view> known) {
    for (const auto& [key, value] : spec.options) {
        if (std::find(known.begin(), known.end(), key) != known.end()) continue;
        std::string list;
        for (const std::string_view name : known) {
            if (!list.empty()) list += ", ";
            list += name;
        }
        throw Error("unknown option '" + key + "' (known: " + list + ")");
    }
}

double PlaybackClock::dueAt(double file_s) const noexcept {
    // Clamped: a day is as good as forever for a poll that waits at most its timeout.
    constexpr double kMaxWait_s = 86400.0;
    const double wait_s = std::clamp((file_s - m_origin_s) / m_speed, 0.0, kMaxWait_s);
    if (!(wait_s > 0.0)) return m_start_s;  // also NaN (an infinite speed over an infinite gap)
    return m_start_s + wait_s;
}

bool waitForDue(const Clock& clock, double due_s, std::chrono::steady_clock::time_point realDeadline) {
    while (clock.now_s() < due_s) {
        const auto left = realDeadline - std::chrono::steady_clock::now();
        if (left <= std::chrono::steady_clock::duration::zero()) return false;
        clock.waitUntil(due_s, left);
    }
    return true;
}

}  // namespace cw::tracking::detail
