#include <cw/render/DynamicLandmarks.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace cw::render {

namespace {

constexpr std::size_t kNoComponent = std::numeric_limits<std::size_t>::max();
// Spreads the push directions of coincident pairs evenly over the circle whatever their number.
constexpr double kGoldenAngle_rad = 2.39996322972865332;
// Two centres closer than this (relative to the distance they need) have no usable direction
// between them; dividing by their distance would amplify rounding into an arbitrary direction.
constexpr double kCoincidentRelative = 1e-9;

bool finite(const glm::dvec3& v) noexcept {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The push direction from landmark i to landmark j (i < j) when their centres coincide: fixed per
// pair, so the result is deterministic and the same pair keeps being pushed the same way.
glm::dvec2 coincidentDirection(std::size_t i, std::size_t j) noexcept {
    const double pairIndex = static_cast<double>(j * (j - 1) / 2 + i);
    const double angle_rad = kGoldenAngle_rad * (pairIndex + 1.0);
    return {std::cos(angle_rad), std::sin(angle_rad)};
}

}  // namespace

double landmarkScale(double d_m, double dStart_m, double dEnd_m) noexcept {
    if (!std::isfinite(d_m) || !std::isfinite(dStart_m) || !std::isfinite(dEnd_m) || dStart_m <= 0.0 ||
        dEnd_m <= dStart_m || d_m <= dStart_m || d_m >= dEnd_m) {
        return 1.0;
    }
    // s(d) = 1 + a (d - ds)(de - d) is the quadratic with s(ds) = s(de) = 1 (its roots are where the
    // product vanishes); s'(ds) = a (de - ds) must be 1 / ds, so that d/dd (s / d) = (s' d - s) / d^2
    // vanishes at ds and the depicted size stays constant when leaving ds: a = 1 / (ds (de - ds)).
    return 1.0 + (d_m - dStart_m) * (dEnd_m - d_m) / (dStart_m * (dEnd_m - dStart_m));
}

LandmarkLayout::LandmarkLayout(std::span<const scene::SceneDynamicLandmark> landmarks,
                               const LandmarkLayoutSettings& settings)
    : m_settings(settings) {
    m_sources.reserve(landmarks.size());
    for (const scene::SceneDynamicLandmark& landmark : landmarks) {
        const double radius_m = static_cast<double>(landmark.radius_m);
        m_sources.push_back({landmark.featureId,
                             glm::dvec3(landmark.centre_m[0], landmark.centre_m[1], landmark.centre_m[2]),
                             std::isfinite(radius_m) && radius_m > 0.0 ? radius_m : 0.0,
                             static_cast<double>(landmark.dStart_m), static_cast<double>(landmark.dEnd_m)});
    }
    if (!std::isfinite(m_settings.margin_m) || m_settings.margin_m < 0.0) m_settings.margin_m = 0.0;
    if (!std::isfinite(m_settings.maxExpansion) || m_settings.maxExpansion < 1.0) m_settings.maxExpansion = 1.0;
    if (!(m_settings.timeConstant_s > 0.0)) m_settings.timeConstant_s = 0.0;
    m_settings.maxIterations = std::max(m_settings.maxIterations, 0);

    const std::size_t n = m_sources.size();
    m_scale.assign(n, 1.0);
    m_distance_m.assign(n, 0.0);
    m_radius_m.resize(n);
    for (std::size_t i = 0; i < n; ++i) m_radius_m[i] = m_sources[i].radius_m;
    m_target_m.assign(n, glm::dvec2(0.0));
    m_correction_m.assign(n, glm::dvec2(0.0));
    m_offset_m.assign(n, glm::dvec2(0.0));
    m_velocity_mps.assign(n, glm::dvec2(0.0));
    m_instances.resize(n);
    m_expanded_m.resize(n);
    m_position_m.resize(n);
    m_component.resize(n);
    m_members.reserve(n);
    publish();
}

void LandmarkLayout::computeScales(const glm::dvec3& eye_city_m) noexcept {
    for (std::size_t i = 0; i < m_sources.size(); ++i) {
        const Source& source = m_sources[i];
        // The baked centre, not the displaced one: the displacement depends on the scale, and a
        // scale that depended on the displacement would be a feedback loop.
        m_distance_m[i] = glm::length(eye_city_m - source.centre_m);
        m_scale[i] = landmarkScale(m_distance_m[i], source.dStart_m, source.dEnd_m);
        m_radius_m[i] = source.radius_m * m_scale[i];
    }
}

void LandmarkLayout::solveTarget(double relax) noexcept {
    const std::size_t n = m_sources.size();
    const double margin_m = m_settings.margin_m;
    const auto base = [&](std::size_t i) { return glm::dvec2(m_sources[i].centre_m); };
    const auto needed = [&](std::size_t i, std::size_t j) { return m_radius_m[i] + m_radius_m[j] + margin_m; };

    // 1. Uniform expansion of each overlapping group about its centroid. Groups are the connected
    // components of the overlap graph of the baked centres; a similarity keeps every bearing
    // between the group's landmarks, which the paper's pairwise pushes do not.
    std::fill(m_component.begin(), m_component.end(), kNoComponent);
    for (std::size_t i = 0; i < n; ++i) m_expanded_m[i] = base(i);
    for (std::size_t seed = 0; seed < n; ++seed) {
        if (m_component[seed] != kNoComponent) continue;
        m_members.clear();
        m_members.push_back(seed);
        m_component[seed] = seed;
        for (std::size_t k = 0; k < m_members.size(); ++k) {  // breadth first; m_members grows
            const std::size_t i = m_members[k];
            for (std::size_t j = 0; j < n; ++j) {
                if (m_component[j] == kNoComponent && glm::length(base(j) - base(i)) < needed(i, j)) {
                    m_component[j] = seed;
                    m_members.push_back(j);
                }
            }
        }
        if (m_members.size() < 2) continue;
        double expansion = 1.0;
        glm::dvec2 centroid_m(0.0);
        for (std::size_t a = 0; a < m_members.size(); ++a) {
            const std::size_t i = m_members[a];
            centroid_m += base(i);
            for (std::size_t b = a + 1; b < m_members.size(); ++b) {
                const std::size_t j = m_members[b];
                const double distance_m = glm::length(base(j) - base(i));
                // Coincident centres cannot be separated by any expansion; the pairwise step does it.
                if (distance_m > kCoincidentRelative * needed(i, j)) {
                    expansion = std::max(expansion, needed(i, j) / distance_m);
                }
            }
        }
        centroid_m /= static_cast<double>(m_members.size());
        expansion = std::min(expansion, m_settings.maxExpansion);
        for (const std::size_t i : m_members) m_expanded_m[i] = centroid_m + expansion * (base(i) - centroid_m);
    }

    // 2. Pairwise pushes along the line between centres for what the expansion left: groups
    // expanded into each other, coincident centres, the expansion limit. Warm-started from the
    // previous correction, relaxed so that a correction no longer needed fades away.
    for (std::size_t i = 0; i < n; ++i) m_position_m[i] = m_expanded_m[i] + relax * m_correction_m[i];
    const auto resolve = [&](std::size_t i, std::size_t j) {
        const double need_m = needed(i, j);
        const glm::dvec2 delta_m = m_position_m[j] - m_position_m[i];
        const double distance_m = glm::length(delta_m);
        if (distance_m >= need_m) return false;
        const glm::dvec2 direction =
            distance_m > kCoincidentRelative * need_m ? delta_m / distance_m : coincidentDirection(i, j);
        // Each moves half, so the pair's midpoint and bearing stay where they were.
        const glm::dvec2 push_m = 0.5 * (need_m - distance_m) * direction;
        m_position_m[i] -= push_m;
        m_position_m[j] += push_m;
        return true;
    };
    for (int sweep = 0; sweep < m_settings.maxIterations; ++sweep) {
        bool pushed = false;
        // Alternating sweep order, so that no landmark is systematically resolved first.
        if (sweep % 2 == 0) {
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = i + 1; j < n; ++j) pushed = resolve(i, j) || pushed;
        } else {
            for (std::size_t i = n; i-- > 0;)
                for (std::size_t j = n; j-- > i + 1;) pushed = resolve(i, j) || pushed;
        }
        if (!pushed) break;
    }
    for (std::size_t i = 0; i < n; ++i) {
        m_correction_m[i] = m_position_m[i] - m_expanded_m[i];
        m_target_m[i] = m_position_m[i] - base(i);
    }
}

void LandmarkLayout::update(const glm::dvec3& eye_city_m, double dt_s) noexcept {
    if (!finite(eye_city_m)) return;
    const bool advance = std::isfinite(dt_s) && dt_s > 0.0;
    const double timeConstant_s = m_settings.timeConstant_s;
    computeScales(eye_city_m);
    // The correction relaxes with the spring's time constant: where it is still needed the pairwise
    // step restores it at once, where it is not it decays, and the spring smooths either way.
    solveTarget(!advance ? 1.0 : (timeConstant_s > 0.0 ? std::exp(-dt_s / timeConstant_s) : 0.0));
    if (advance) {
        if (timeConstant_s > 0.0) {
            // Exact solution of x'' = -2 w x' - w^2 x (x = offset - target, held over the step): exact,
            // so the motion does not depend on the frame rate; critically damped, so it never
            // overshoots into a neighbour and is as fast as that allows.
            const double omega = 1.0 / timeConstant_s;
            const double decay = std::exp(-omega * dt_s);
            for (std::size_t i = 0; i < m_sources.size(); ++i) {
                const glm::dvec2 x_m = m_offset_m[i] - m_target_m[i];
                const glm::dvec2 v_mps = m_velocity_mps[i];
                const glm::dvec2 c_mps = v_mps + omega * x_m;
                m_offset_m[i] = m_target_m[i] + (x_m + c_mps * dt_s) * decay;
                m_velocity_mps[i] = (v_mps - omega * c_mps * dt_s) * decay;
            }
        } else {
            m_offset_m = m_target_m;
            std::fill(m_velocity_mps.begin(), m_velocity_mps.end(), glm::dvec2(0.0));
        }
    }
    publish();
}

void LandmarkLayout::settle(const glm::dvec3& eye_city_m) noexcept {
    if (!finite(eye_city_m)) return;
    computeScales(eye_city_m);
    solveTarget(0.0);  // cold start: the layout depends on the eye alone
    m_offset_m = m_target_m;
    std::fill(m_velocity_mps.begin(), m_velocity_mps.end(), glm::dvec2(0.0));
    publish();
}

void LandmarkLayout::publish() noexcept {
    for (std::size_t i = 0; i < m_sources.size(); ++i) {
        const Source& source = m_sources[i];
        LandmarkInstance& instance = m_instances[i];
        instance.offset_m[0] = static_cast<float>(m_offset_m[i].x);
        instance.offset_m[1] = static_cast<float>(m_offset_m[i].y);
        instance.scale = static_cast<float>(m_scale[i]);
        instance.radius_m = static_cast<float>(m_radius_m[i]);
        instance.clipCentre_m[0] = static_cast<float>(source.centre_m.x + m_offset_m[i].x);
        instance.clipCentre_m[1] = static_cast<float>(source.centre_m.y + m_offset_m[i].y);
        instance.featureId = source.featureId;
        instance.distance_m = static_cast<float>(m_distance_m[i]);
    }
}

namespace {

// The smallest t >= 0 where origin + t direction lies in the upright cylinder (centre xy, radius,
// z from base to top), or a negative number for none.
double cylinderHit(const glm::dvec3& origin, const glm::dvec3& direction, glm::dvec2 centre, double radius,
                   double base, double top) noexcept {
    const auto inside = [&](double t) {
        const glm::dvec3 p = origin + t * direction;
        const glm::dvec2 d(p.x - centre.x, p.y - centre.y);
        return d.x * d.x + d.y * d.y <= radius * radius * (1.0 + 1e-9) && p.z >= base - 1e-9 && p.z <= top + 1e-9;
    };
    if (inside(0.0)) return 0.0;
    double best = -1.0;
    const auto consider = [&](double t) {
        if (t >= 0.0 && std::isfinite(t) && inside(t) && (best < 0.0 || t < best)) best = t;
    };
    // The side: |o + t d - c|^2 = r^2 in xy.
    const glm::dvec2 o(origin.x - centre.x, origin.y - centre.y), d(direction.x, direction.y);
    const double a = d.x * d.x + d.y * d.y, b = 2.0 * (o.x * d.x + o.y * d.y), c = o.x * o.x + o.y * o.y - radius * radius;
    if (a > 0.0) {
        const double discriminant = b * b - 4.0 * a * c;
        if (discriminant >= 0.0) {
            const double root = std::sqrt(discriminant);
            consider((-b - root) / (2.0 * a));
            consider((-b + root) / (2.0 * a));
        }
    }
    // The caps.
    if (direction.z != 0.0) {
        consider((top - origin.z) / direction.z);
        consider((base - origin.z) / direction.z);
    }
    return best;
}

}  // namespace

std::optional<std::size_t> landmarkOnRay(const glm::dvec3& origin_city_m, const glm::dvec3& direction_city,
                                         std::span<const scene::SceneDynamicLandmark> landmarks,
                                         std::span<const LandmarkInstance> instances) noexcept {
    std::optional<std::size_t> nearest;
    double nearestT = 0.0;
    for (std::size_t i = 0; i < landmarks.size(); ++i) {
        const scene::SceneDynamicLandmark& landmark = landmarks[i];
        const bool drawn = i < instances.size();
        const double scale = drawn ? instances[i].scale : 1.0;
        const glm::dvec2 centre(landmark.centre_m[0] + (drawn ? instances[i].offset_m[0] : 0.0f),
                                landmark.centre_m[1] + (drawn ? instances[i].offset_m[1] : 0.0f));
        const double radius = drawn ? instances[i].radius_m : landmark.radius_m;
        const double base = landmark.centre_m[2];
        const double t = cylinderHit(origin_city_m, direction_city, centre, radius, base, base + scale * landmark.height_m);
        if (t >= 0.0 && (!nearest || t < nearestT)) {
            nearest = i;
            nearestT = t;
        }
    }
    return nearest;
}

}  // namespace cw::render
