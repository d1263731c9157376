#include <cw/render/Navigation.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include <cw/core/Angles.h>
#include <cw/core/Error.h>

#include "NamedEnum.h"

namespace cw::render {

namespace {

constexpr std::array<detail::EnumName<NavigationMode>, 3> kModeNames{{
    {NavigationMode::Fly, "fly"},
    {NavigationMode::Walk, "walk"},
    {NavigationMode::Giant, "giant"},
}};

double finiteOr0(double value) noexcept { return std::isfinite(value) ? value : 0.0; }

double axis(double value) noexcept { return std::clamp(finiteOr0(value), -1.0, 1.0); }

double clampPitch(double pitch_rad) noexcept {
    return std::clamp(finiteOr0(pitch_rad), -kMaxPitch_rad, kMaxPitch_rad);
}

std::string_view trim(std::string_view text) noexcept {
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
    return text;
}

void sanitizePositive(double& value, double fallback) noexcept {
    if (!std::isfinite(value) || value <= 0.0) value = fallback;
}

void sanitizeNonNegative(double& value, double fallback) noexcept {
    if (!std::isfinite(value) || value < 0.0) value = fallback;
}

// "camera pose '<text><detail>": detail starts with the closing quote. Appended piecewise: GCC 12
// warns falsely (-Wrestrict) on "literal" + std::string.
[[noreturn]] void throwPoseError(std::string_view text, std::string_view detail) {
    std::string message("camera pose '");
    message.append(text);
    message.append(detail);
    throw Error(message);
}

// The camera's axes in the city frame, from the pose's yaw and pitch.
struct CameraAxes {
    glm::dvec3 right;
    glm::dvec3 up;
    glm::dvec3 forward;
};

CameraAxes cameraAxes(const CameraPose& pose) noexcept {
    CameraAxes axes;
    axes.forward = viewDirection_city(pose.yaw_rad, pose.pitch_rad);
    axes.right = {std::cos(pose.yaw_rad), -std::sin(pose.yaw_rad), 0.0};
    axes.up = glm::cross(axes.right, axes.forward);
    return axes;
}

}  // namespace

glm::dvec3 viewDirection_city(double yaw_rad, double pitch_rad) noexcept {
    const double cosPitch = std::cos(pitch_rad);
    return {std::sin(yaw_rad) * cosPitch, std::cos(yaw_rad) * cosPitch, std::sin(pitch_rad)};
}

CameraPose parseCameraPose(std::string_view text) {
    static constexpr std::array<std::string_view, 5> kNames{"x", "y", "z", "yaw", "pitch"};
    std::array<double, 5> values{};
    std::size_t count = 0;
    std::string_view rest = text;
    while (true) {
        const std::size_t comma = rest.find(',');
        const std::string_view item = trim(rest.substr(0, comma));
        if (count == values.size()) {
            throwPoseError(text, "': more than five values (expected x,y,z,yaw,pitch: metres, degrees)");
        }
        const std::string_view name = kNames[count];
        double value = 0.0;
        const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
        if (item.empty() || ec != std::errc() || end != item.data() + item.size() || !std::isfinite(value)) {
            std::string detail("': ");
            detail.append(name);
            detail.append(" '");
            detail.append(item);
            detail.append("' is not a finite number (expected x,y,z,yaw,pitch: metres, degrees)");
            throwPoseError(text, detail);
        }
        values[count++] = value;
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
    }
    if (count != values.size()) {
        std::string detail("': ");
        detail.append(std::to_string(count));
        detail.append(" values, expected five: x,y,z,yaw,pitch (metres, degrees)");
        throwPoseError(text, detail);
    }
    if (std::abs(values[4]) > 89.0) {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer, "': pitch %g degrees is outside [-89, 89]", values[4]);
        throwPoseError(text, buffer);
    }
    CameraPose pose;
    pose.position_city_m = {values[0], values[1], values[2]};
    pose.yaw_rad = wrapAngle_rad(values[3] * kDegToRad);
    pose.pitch_rad = clampPitch(values[4] * kDegToRad);
    return pose;
}

NavigationMode parseNavigationMode(std::string_view text) {
    return detail::parseEnumName<NavigationMode>(kModeNames, text, "navigation mode");
}

std::string_view toString(NavigationMode mode) noexcept { return detail::enumName<NavigationMode>(kModeNames, mode); }

Navigator::Navigator(const NavigationSettings& settings) : m_settings(settings) {
    const NavigationSettings defaults;
    sanitizePositive(m_settings.flyMinSpeed_mps, defaults.flyMinSpeed_mps);
    sanitizeNonNegative(m_settings.flySpeedPerHeight_per_s, defaults.flySpeedPerHeight_per_s);
    sanitizeNonNegative(m_settings.flyMinClearance_m, defaults.flyMinClearance_m);
    sanitizePositive(m_settings.walkSpeed_mps, defaults.walkSpeed_mps);
    sanitizePositive(m_settings.jogSpeed_mps, defaults.jogSpeed_mps);
    sanitizePositive(m_settings.boostFactor, defaults.boostFactor);
    sanitizeNonNegative(m_settings.velocityTimeConstant_s, defaults.velocityTimeConstant_s);
    sanitizePositive(m_settings.giantFactor, defaults.giantFactor);
    sanitizePositive(m_settings.giantEyeHeight_m, defaults.giantEyeHeight_m);
    if (!std::isfinite(m_settings.giantPitch_rad)) m_settings.giantPitch_rad = defaults.giantPitch_rad;
    m_settings.giantPitch_rad = clampPitch(m_settings.giantPitch_rad);
    sanitizePositive(m_settings.giantWalkSpeed_mps, defaults.giantWalkSpeed_mps);
    if (!std::isfinite(m_settings.zoomStepFactor) || m_settings.zoomStepFactor <= 1.0)
        m_settings.zoomStepFactor = defaults.zoomStepFactor;
    sanitizeNonNegative(m_settings.giantGrowRate_per_s, defaults.giantGrowRate_per_s);
    sanitizeNonNegative(m_settings.zoomTimeConstant_s, defaults.zoomTimeConstant_s);
    setGiantFactor(m_settings.giantFactor);
}

void Navigator::update(const NavigationInput& input, double dt_s, const GroundHeight& ground) {
    const bool advance = std::isfinite(dt_s) && dt_s > 0.0;
    const double step_s = advance ? dt_s : 0.0;

    m_pose.yaw_rad =
        wrapAngle_rad(m_pose.yaw_rad + finiteOr0(input.yawDelta_rad) + finiteOr0(input.yawRate_radps) * step_s);
    m_pose.pitch_rad =
        clampPitch(m_pose.pitch_rad + finiteOr0(input.pitchDelta_rad) + finiteOr0(input.pitchRate_radps) * step_s);
    if (!advance) return;

    const double forward = axis(input.forward);
    const double right = axis(input.right);
    const double up = axis(input.up);

    if (m_mode == NavigationMode::Giant) {
        const double logMin = std::log(kMinGiantFactor);
        const double logMax = std::log(kMaxGiantFactor);
        m_logGiantTarget += -finiteOr0(input.zoomInSteps) * std::log(m_settings.zoomStepFactor) +
                            up * m_settings.giantGrowRate_per_s * step_s;
        m_logGiantTarget = std::clamp(m_logGiantTarget, logMin, logMax);
        const double keep =
            m_settings.zoomTimeConstant_s > 0.0 ? std::exp(-step_s / m_settings.zoomTimeConstant_s) : 0.0;
        m_logGiant = m_logGiantTarget + (m_logGiant - m_logGiantTarget) * keep;
    }

    // Target velocity in the city frame.
    const CameraAxes axes = cameraAxes(m_pose);
    glm::dvec3 direction(0.0);
    double speed_mps = 0.0;
    switch (m_mode) {
    case NavigationMode::Fly: {
        direction = forward * axes.forward + right * axes.right + up * glm::dvec3(0.0, 0.0, 1.0);
        const double height_m = heightAboveGround_m(ground);
        speed_mps = std::max(m_settings.flyMinSpeed_mps, m_settings.flySpeedPerHeight_per_s * height_m);
        if (input.boost) speed_mps *= m_settings.boostFactor;
        break;
    }
    case NavigationMode::Walk:
    case NavigationMode::Giant: {
        // Pitch does not tilt the motion: forward is the heading on the ground.
        const glm::dvec3 heading(std::sin(m_pose.yaw_rad), std::cos(m_pose.yaw_rad), 0.0);
        direction = forward * heading + right * axes.right;
        if (m_mode == NavigationMode::Walk) {
            speed_mps = input.boost ? m_settings.jogSpeed_mps : m_settings.walkSpeed_mps;
        } else {
            speed_mps = giantFactor() * m_settings.giantWalkSpeed_mps;
            if (input.boost) speed_mps *= m_settings.boostFactor;
        }
        break;
    }
    }
    // Diagonal input is no faster than straight input.
    const double length = glm::length(direction);
    if (length > 1.0) direction /= length;
    const glm::dvec3 target_mps = speed_mps * direction;

    // v(t) = target + (v0 - target) e^(-t/tau), integrated exactly: the result depends only on the
    // total time while the target stays put, which is what makes the motion frame-rate independent.
    const double tau_s = m_settings.velocityTimeConstant_s;
    if (tau_s > 0.0) {
        const double keep = std::exp(-step_s / tau_s);
        const glm::dvec3 excess_mps = m_velocity_city_mps - target_mps;
        m_pose.position_city_m += target_mps * step_s + excess_mps * (tau_s * (1.0 - keep));
        m_velocity_city_mps = target_mps + excess_mps * keep;
    } else {
        m_pose.position_city_m += target_mps * step_s;
        m_velocity_city_mps = target_mps;
    }
    applyHeightRule(ground);
}

void Navigator::applyHeightRule(const GroundHeight& ground) {
    glm::dvec3& position = m_pose.position_city_m;
    const double ground_m = ground(position.x, position.y);
    if (!std::isfinite(ground_m)) return;
    switch (m_mode) {
    case NavigationMode::Walk:
        position.z = ground_m + kWalkEyeHeight_m;
        m_velocity_city_mps.z = 0.0;
        break;
    case NavigationMode::Giant:
        position.z = ground_m + giantFactor() * m_settings.giantEyeHeight_m;
        m_velocity_city_mps.z = 0.0;
        break;
    case NavigationMode::Fly:
        if (position.z < ground_m + m_settings.flyMinClearance_m) {
            position.z = ground_m + m_settings.flyMinClearance_m;
            m_velocity_city_mps.z = std::max(m_velocity_city_mps.z, 0.0);
        }
        break;
    }
}

glm::dmat4 Navigator::T_wall_city(const HeadPose& origin) const noexcept {
    const CameraAxes axes = cameraAxes(m_pose);
    // Rows of R_camera_city are the camera axes in the city frame (x right, y up, z back, as the
    // head's); GLM indexes [column][row].
    glm::dmat4 R_camera_city(1.0);
    for (int i = 0; i < 3; ++i) {
        R_camera_city[i][0] = axes.right[i];
        R_camera_city[i][1] = axes.up[i];
        R_camera_city[i][2] = -axes.forward[i];
    }
    const glm::dmat4 T_camera_city = R_camera_city * glm::translate(glm::dmat4(1.0), -m_pose.position_city_m);
    const glm::dmat4 T_wall_origin =
        glm::translate(glm::dmat4(1.0), origin.position_wall_m) * glm::mat4_cast(glm::normalize(origin.R_wall_head));
    // Scaling about the camera (the origin of the camera frame) keeps the camera on the head.
    return T_wall_origin * glm::scale(glm::dmat4(1.0), glm::dvec3(worldScale())) * T_camera_city;
}

double Navigator::worldScale() const noexcept { return 1.0 / giantFactor(); }

double Navigator::giantFactor() const noexcept {
    return m_mode == NavigationMode::Giant ? std::exp(m_logGiant) : 1.0;
}

double Navigator::heightAboveGround_m(const GroundHeight& ground) const {
    const glm::dvec3& position = m_pose.position_city_m;
    const double height_m = position.z - ground(position.x, position.y);
    return std::isfinite(height_m) ? std::max(height_m, 0.0) : 0.0;
}

void Navigator::setPose(const CameraPose& pose) noexcept {
    const glm::dvec3& p = pose.position_city_m;
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) m_pose.position_city_m = p;
    m_pose.yaw_rad = wrapAngle_rad(pose.yaw_rad);
    m_pose.pitch_rad = clampPitch(pose.pitch_rad);
    m_velocity_city_mps = glm::dvec3(0.0);
}

void Navigator::setMode(NavigationMode mode, const GroundHeight& ground) {
    if (mode == NavigationMode::Giant && m_mode != NavigationMode::Giant) m_pose.pitch_rad = m_settings.giantPitch_rad;
    m_mode = mode;
    m_velocity_city_mps = glm::dvec3(0.0);
    m_logGiant = m_logGiantTarget;  // a zoom still easing in lands at once
    applyHeightRule(ground);
}

void Navigator::setGiantFactor(double giantFactor) noexcept {
    const double clamped =
        std::isfinite(giantFactor) ? std::clamp(giantFactor, kMinGiantFactor, kMaxGiantFactor) : kMinGiantFactor;
    m_logGiant = std::log(clamped);
    m_logGiantTarget = m_logGiant;
}

}  // namespace cw::render
