#include <cw/render/LoaSelection.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace cw::render {

namespace {

LoaThresholds sanitized(const LoaThresholds& thresholds) noexcept {
    const LoaThresholds defaults;
    LoaThresholds result = thresholds;
    if (!std::isfinite(result.firstSwitch_m) || result.firstSwitch_m <= 0.0) result.firstSwitch_m = defaults.firstSwitch_m;
    if (!std::isfinite(result.ratio) || result.ratio <= 1.0) result.ratio = defaults.ratio;
    if (!std::isfinite(result.hysteresis) || result.hysteresis < 0.0) result.hysteresis = defaults.hysteresis;
    if (!std::isfinite(result.loa0Ceiling_m) || result.loa0Ceiling_m <= 0.0 ||
        result.loa0Ceiling_m >= result.firstSwitch_m) {
        result.loa0Ceiling_m = std::min(defaults.loa0Ceiling_m, 0.5 * result.firstSwitch_m);
    }
    return result;
}

// Where `level` gives way to level + 1.
double switchHeight_m(std::uint32_t level, const LoaThresholds& valid) noexcept {
    if (level == 0) return valid.loa0Ceiling_m;
    return valid.firstSwitch_m * std::pow(valid.ratio, static_cast<double>(level - 1));
}

// Where `level` takes over from level - 1: the lower end of its own range.
double switchIntoHeight_m(std::uint32_t level, const LoaThresholds& valid) noexcept {
    return level == 0 ? 0.0 : switchHeight_m(level - 1, valid);
}

bool contains(std::span<const std::uint32_t> levels, std::uint32_t level) noexcept {
    return std::find(levels.begin(), levels.end(), level) != levels.end();
}

// Without hysteresis: the most detailed available level not coarser than the ideal one for the
// height, else the most detailed available one.
std::uint32_t freshLoa(double height_m, std::span<const std::uint32_t> levels, const LoaThresholds& valid) noexcept {
    std::optional<std::uint32_t> best;
    std::uint32_t finest = std::numeric_limits<std::uint32_t>::max();
    for (const std::uint32_t level : levels) {
        finest = std::min(finest, level);
        // The ideal level is >= `level` exactly when the switch into `level` is at or below the height.
        if (switchIntoHeight_m(level, valid) <= height_m) best = std::max(best.value_or(level), level);
    }
    if (finest == std::numeric_limits<std::uint32_t>::max()) return 0;
    return best.value_or(finest);
}

double smoothstep(double x) noexcept {
    const double c = std::clamp(x, 0.0, 1.0);
    return c * c * (3.0 - 2.0 * c);
}

}  // namespace

double loaSwitchHeight_m(std::uint32_t level, const LoaThresholds& thresholds) noexcept {
    return switchHeight_m(level, sanitized(thresholds));
}

std::uint32_t autoLoa(double heightAboveGround_m, std::span<const std::uint32_t> levels,
                      std::optional<std::uint32_t> current, const LoaThresholds& thresholds) noexcept {
    const LoaThresholds valid = sanitized(thresholds);
    const bool haveCurrent = current && contains(levels, *current);
    if (!std::isfinite(heightAboveGround_m)) {
        if (haveCurrent) return *current;
        heightAboveGround_m = 0.0;
    }
    const double height_m = std::max(heightAboveGround_m, 0.0);
    if (haveCurrent) {
        // The current level's own height range is [switch into it, switch into the next available
        // coarser level); the finest level has no lower end, the coarsest no upper end.
        const std::uint32_t level = *current;
        std::uint32_t finest = level;
        std::optional<std::uint32_t> next;
        for (const std::uint32_t candidate : levels) {
            finest = std::min(finest, candidate);
            if (candidate > level && (!next || candidate < *next)) next = candidate;
        }
        const double widen = 1.0 + valid.hysteresis;
        const double low_m = level == finest ? -1.0 : switchIntoHeight_m(level, valid) / widen;
        const double high_m =
            next ? switchIntoHeight_m(*next, valid) * widen : std::numeric_limits<double>::infinity();
        if (height_m >= low_m && height_m < high_m) return level;
    }
    return freshLoa(height_m, levels, valid);
}

LoaBlend::LoaBlend(std::uint32_t level, double blendDuration_s) noexcept
    : m_from(level), m_to(level), m_duration_s(std::isfinite(blendDuration_s) && blendDuration_s > 0.0 ? blendDuration_s : 0.0) {}

void LoaBlend::request(std::uint32_t level) noexcept {
    if (!blending()) {
        m_pending.reset();
        if (level != m_to) start(level);
        return;
    }
    if (level == m_to) {
        m_pending.reset();
    } else if (level == m_from) {
        m_pending.reset();
        reverse();
    } else {
        // Only two levels can be drawn: head for the dominant one first (so nothing pops), then on.
        m_pending = level;
        if (m_progress < 0.5) reverse();
    }
}

void LoaBlend::update(double dt_s) noexcept {
    if (!std::isfinite(dt_s) || dt_s <= 0.0 || !blending()) return;
    double left_s = dt_s;
    while (blending() && left_s > 0.0) {
        const double remaining_s = (1.0 - m_progress) * m_duration_s;
        if (left_s < remaining_s) {
            m_progress += left_s / m_duration_s;
            return;
        }
        left_s -= remaining_s;
        m_from = m_to;
        m_progress = 1.0;
        if (m_pending) {
            const std::uint32_t next = *m_pending;
            m_pending.reset();
            if (next != m_to) start(next);
        }
    }
}

void LoaBlend::jumpTo(std::uint32_t level) noexcept {
    m_from = level;
    m_to = level;
    m_progress = 1.0;
    m_pending.reset();
}

double LoaBlend::t() const noexcept { return blending() ? smoothstep(m_progress) : 1.0; }

double LoaBlend::opacity(std::uint32_t level) const noexcept {
    if (level == m_to) return t();
    if (level == m_from) return 1.0 - t();
    return 0.0;
}

void LoaBlend::start(std::uint32_t level) noexcept {
    if (m_duration_s <= 0.0) {
        jumpTo(level);
        return;
    }
    m_from = m_to;
    m_to = level;
    m_progress = 0.0;
}

void LoaBlend::reverse() noexcept {
    std::swap(m_from, m_to);
    m_progress = 1.0 - m_progress;
}

}  // namespace cw::render
