#include <cw/render/ComfortStereo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <cw/core/Error.h>

namespace cw::render {
namespace {

// Time constants of the easing (see ComfortStereo::update()): the focus follows the view within
// about a second; the separation shrinks fast (too much depth hurts) and grows slowly.
constexpr double kFocusTime_s = 0.3;
constexpr double kShrinkTime_s = 0.1;
constexpr double kGrowTime_s = 0.5;
// A budget of zero on one side would ask for no separation at all: the log-space easing keeps it
// at this share of a full one instead (a billionth of the image width).
constexpr double kMinDisparity = 1e-9;

bool positiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

double eased(double current, double target, double dt_s, double time_s, double maxStep) {
    const double step = std::log(target / current) * (1.0 - std::exp(-dt_s / time_s));
    const double limit = std::log(maxStep);
    return current * std::exp(std::clamp(step, -limit, limit));
}

float medianOf(std::vector<float>& values) {
    const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return *middle;
}

}  // namespace

DisparityBudget parseDisparityBudget(std::string_view text) {
    const std::string copy(text);
    double crossed_percent = 0.0, uncrossed_percent = 0.0;
    char rest = '\0';
    const auto fail = [&](const std::string& what) -> DisparityBudget { throw Error("disparity budget '" + copy + "': " + what); };
    if (std::sscanf(copy.c_str(), "%lf,%lf%c", &crossed_percent, &uncrossed_percent, &rest) != 2)
        return fail("expected MIN,MAX in percent of the eye's image width, e.g. -1,2");
    if (!std::isfinite(crossed_percent) || !std::isfinite(uncrossed_percent) || crossed_percent > 0.0 || crossed_percent < -10.0 ||
        uncrossed_percent < 0.0 || uncrossed_percent > 10.0 || crossed_percent >= uncrossed_percent)
        return fail("expected -10 <= MIN <= 0 <= MAX <= 10 (percent) with MIN < MAX");
    return {crossed_percent / 100.0, uncrossed_percent / 100.0};
}

std::optional<DepthSpan> measureDepthSpan(const DepthImage& image) {
    if (image.empty() || image.width_px <= 0 || image.height_px <= 0) return std::nullopt;
    // Reversed Z falls with distance: the nearest geometry has the largest depth, the farthest the
    // smallest above 0, and the median distance is near / the median depth.
    const int x0 = image.width_px / 3, x1 = image.width_px - image.width_px / 3;
    const int y0 = image.height_px / 3, y1 = image.height_px - image.height_px / 3;
    std::vector<float> central, all;
    central.reserve(static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0));
    float largest = 0.0f, smallest = 1.0f;
    for (int y = 0; y < image.height_px; ++y)
        for (int x = 0; x < image.width_px; ++x) {
            const float d = image.at(x, y);
            if (!(d > 0.0f)) continue;
            largest = std::max(largest, d);
            smallest = std::min(smallest, d);
            if (x >= x0 && x < x1 && y >= y0 && y < y1) central.push_back(d);
        }
    if (!(largest > 0.0f)) return std::nullopt;
    const std::size_t centralPixels = static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0);
    if (central.size() * 10 < centralPixels) {
        all.reserve(image.depth.size());
        for (const float d : image.depth)
            if (d > 0.0f) all.push_back(d);
        central.swap(all);
    }
    DepthSpan span;
    span.focus = image.near_m / static_cast<double>(medianOf(central));
    span.nearest = image.near_m / static_cast<double>(largest);
    span.farthest = image.near_m / static_cast<double>(smallest);
    return span;
}

DepthSpan scaledSpan(const DepthSpan& span, double unitsPerDistance) noexcept {
    return {span.focus / unitsPerDistance, span.nearest / unitsPerDistance, span.farthest / unitsPerDistance};
}

double comfortDisparity(double eyeSeparation, double focus, double widthPerDistance, double distance) noexcept {
    const double atInfinity = eyeSeparation / (focus * widthPerDistance);
    return std::isinf(distance) ? atInfinity : atInfinity * (1.0 - focus / distance);
}

double comfortEyeSeparation(const DisparityBudget& budget, double focus, double nearest, double farthest,
                            double widthPerDistance) noexcept {
    // The farthest geometry bounds the uncrossed side, the nearest the crossed one; both as the
    // disparity at infinity they allow (comfortDisparity() is that times 1 - focus / distance).
    double atInfinity = kComfortMaxInfinityShare * kComfortMargin * budget.uncrossed;
    if (farthest > focus) atInfinity = std::min(atInfinity, kComfortMargin * budget.uncrossed / (1.0 - focus / farthest));
    if (nearest < focus) atInfinity = std::min(atInfinity, kComfortMargin * -budget.crossed / (focus / nearest - 1.0));
    return std::max(atInfinity, kMinDisparity) * focus * widthPerDistance;
}

ComfortStereo::ComfortStereo(const DisparityBudget& budget, double widthPerDistance) noexcept
    : m_budget(budget), m_widthPerDistance(widthPerDistance) {}

void ComfortStereo::guess(double focus, double nearest) noexcept {
    if (m_measured || !positiveFinite(focus) || !positiveFinite(nearest)) return;
    m_rig.focus = focus;
    m_rig.eyeSeparation = comfortEyeSeparation(m_budget, focus, nearest, std::numeric_limits<double>::infinity(), m_widthPerDistance);
}

void ComfortStereo::update(const std::optional<DepthSpan>& measured, double dt_s) noexcept {
    if (!measured || !positiveFinite(measured->focus) || !positiveFinite(measured->nearest)) return;
    if (!m_measured) {
        m_measured = true;
        m_rig.focus = measured->focus;
        m_rig.eyeSeparation = comfortEyeSeparation(m_budget, m_rig.focus, measured->nearest, measured->farthest, m_widthPerDistance);
        return;
    }
    if (!(dt_s > 0.0)) return;
    // Far behind the view (see kComfortCatchUpStep): the rig's own disparity of what is seen.
    const double w = m_widthPerDistance;
    const bool focusFarOff = std::abs(std::log(measured->focus / m_rig.focus)) > std::log(2.0);
    const bool overBudget = comfortDisparity(m_rig.eyeSeparation, m_rig.focus, w, measured->nearest) < 2.0 * m_budget.crossed ||
                            comfortDisparity(m_rig.eyeSeparation, m_rig.focus, w, measured->farthest) > 2.0 * m_budget.uncrossed;
    const double maxStep = focusFarOff && overBudget ? kComfortCatchUpStep : kComfortMaxStep;
    m_rig.focus = eased(m_rig.focus, measured->focus, dt_s, kFocusTime_s, maxStep);
    const double target = comfortEyeSeparation(m_budget, m_rig.focus, measured->nearest, measured->farthest, w);
    m_rig.eyeSeparation = eased(m_rig.eyeSeparation, target, dt_s, target < m_rig.eyeSeparation ? kShrinkTime_s : kGrowTime_s, maxStep);
}

}  // namespace cw::render
