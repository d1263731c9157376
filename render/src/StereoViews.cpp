#include <cw/render/StereoViews.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

#include "NamedEnum.h"

namespace cw::render {

namespace {

bool isFinite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string screenLabel(const Screen& screen) {
    std::string label("screen '");
    label.append(screen.name);
    label.push_back('\'');
    return label;
}

constexpr std::array<detail::EnumName<StereoMode>, 5> kModeNames{{
    {StereoMode::Mono, "mono"},
    {StereoMode::SideBySide, "side-by-side"},
    {StereoMode::TopBottom, "top-bottom"},
    {StereoMode::Anaglyph, "anaglyph"},
    {StereoMode::QuadBuffer, "quad-buffer"},
}};

}  // namespace

std::optional<std::string> validateScreen(const Screen& screen, double rightAngleTolerance_rad) {
    if (!isFinite(screen.pa_m) || !isFinite(screen.pb_m) || !isFinite(screen.pc_m))
        return screenLabel(screen) + ": a corner (pa, pb or pc) is not a finite number";
    const glm::dvec3 edgeRight_m = screen.pb_m - screen.pa_m;
    const glm::dvec3 edgeUp_m = screen.pc_m - screen.pa_m;
    const double width_m = glm::length(edgeRight_m);
    const double height_m = glm::length(edgeUp_m);
    char buffer[160];
    if (width_m < kMinScreenEdge_m) {
        std::snprintf(buffer, sizeof buffer, ": pb - pa is %.6g m long, the screen has no width (pa and pb coincide)",
                      width_m);
        return screenLabel(screen) + buffer;
    }
    if (height_m < kMinScreenEdge_m) {
        std::snprintf(buffer, sizeof buffer, ": pc - pa is %.6g m long, the screen has no height (pa and pc coincide)",
                      height_m);
        return screenLabel(screen) + buffer;
    }
    const double cosAngle = std::clamp(glm::dot(edgeRight_m, edgeUp_m) / (width_m * height_m), -1.0, 1.0);
    const double angle_rad = std::acos(cosAngle);
    constexpr double kRightAngle_rad = 0.5 * std::numbers::pi;
    if (std::abs(angle_rad - kRightAngle_rad) > rightAngleTolerance_rad) {
        std::snprintf(buffer, sizeof buffer,
                      ": pb - pa and pc - pa are %.3f degrees apart, not 90 (tolerance %.3f degrees)",
                      degreesFromRadians(angle_rad), degreesFromRadians(rightAngleTolerance_rad));
        return screenLabel(screen) + buffer;
    }
    return std::nullopt;
}

ScreenBasis screenBasis(const Screen& screen) noexcept {
    ScreenBasis basis;
    const glm::dvec3 edgeRight_m = screen.pb_m - screen.pa_m;
    const glm::dvec3 edgeUp_m = screen.pc_m - screen.pa_m;
    basis.width_m = glm::length(edgeRight_m);
    basis.height_m = glm::length(edgeUp_m);
    basis.right = edgeRight_m / basis.width_m;
    basis.up = edgeUp_m / basis.height_m;
    basis.normal = glm::normalize(glm::cross(basis.right, basis.up));
    return basis;
}

Frustum offAxisFrustum(const Screen& screen, const glm::dvec3& eye_wall_m, double near_m, double far_m) noexcept {
    const ScreenBasis basis = screenBasis(screen);
    // Kooima §3: vectors from the eye to the corners, measured along the screen's own axes, give the
    // screen's extent in the eye frame; similar triangles scale it from the screen plane to the near plane.
    const glm::dvec3 toA_m = screen.pa_m - eye_wall_m;
    const glm::dvec3 toB_m = screen.pb_m - eye_wall_m;
    const glm::dvec3 toC_m = screen.pc_m - eye_wall_m;
    Frustum frustum;
    frustum.eyeToScreen_m = -glm::dot(toA_m, basis.normal);
    const double distance_m = std::max(frustum.eyeToScreen_m, kMinEyeToScreen_m);
    const double nearOverDistance = near_m / distance_m;
    frustum.left_m = glm::dot(basis.right, toA_m) * nearOverDistance;
    frustum.right_m = glm::dot(basis.right, toB_m) * nearOverDistance;
    frustum.bottom_m = glm::dot(basis.up, toA_m) * nearOverDistance;
    frustum.top_m = glm::dot(basis.up, toC_m) * nearOverDistance;
    frustum.near_m = near_m;
    frustum.far_m = far_m;
    return frustum;
}

EyeView offAxisView(const Screen& screen, const glm::dvec3& eye_wall_m, double near_m, double far_m,
                    Eye eye) noexcept {
    const Frustum frustum = offAxisFrustum(screen, eye_wall_m, near_m, far_m);
    const ScreenBasis basis = screenBasis(screen);
    EyeView view;
    view.projection =
        glm::frustum(frustum.left_m, frustum.right_m, frustum.bottom_m, frustum.top_m, frustum.near_m, frustum.far_m);
    // Rows of the rotation are the screen axes (Kooima's M transposed); GLM indexes [column][row].
    glm::dmat4 R_eye_wall(1.0);
    for (int i = 0; i < 3; ++i) {
        R_eye_wall[i][0] = basis.right[i];
        R_eye_wall[i][1] = basis.up[i];
        R_eye_wall[i][2] = basis.normal[i];
    }
    view.T_eye_wall = R_eye_wall * glm::translate(glm::dmat4(1.0), -eye_wall_m);
    view.eye_wall_m = eye_wall_m;
    view.eye = eye;
    view.frustum = frustum;
    return view;
}

glm::dmat4 reversedZProjection(const Frustum& frustum) noexcept {
    const double width = frustum.right_m - frustum.left_m;
    const double height = frustum.top_m - frustum.bottom_m;
    glm::dmat4 projection(0.0);  // GLM indexes [column][row]
    projection[0][0] = 2.0 * frustum.near_m / width;
    projection[1][1] = 2.0 * frustum.near_m / height;
    projection[2][0] = (frustum.right_m + frustum.left_m) / width;
    projection[2][1] = (frustum.top_m + frustum.bottom_m) / height;
    projection[2][3] = -1.0;
    projection[3][2] = frustum.near_m;
    return projection;
}

glm::dmat4 viewOfCity(const EyeView& view, const glm::dmat4& T_wall_city) noexcept {
    return view.T_eye_wall * T_wall_city;
}

glm::dmat4 scaledAbout(const glm::dmat4& T_wall_city, const glm::dvec3& pivot_wall_m, double factor) noexcept {
    // Scaling in the wall frame (left-multiplied) keeps the physical room fixed: only the city moves.
    const glm::dmat4 T_scale = glm::translate(glm::dmat4(1.0), pivot_wall_m) *
                               glm::scale(glm::dmat4(1.0), glm::dvec3(factor)) *
                               glm::translate(glm::dmat4(1.0), -pivot_wall_m);
    return T_scale * T_wall_city;
}

double uniformScale(const glm::dmat4& T_wall_city) noexcept { return glm::length(glm::dvec3(T_wall_city[0])); }

glm::dvec3 eyePosition(const HeadPose& head, Eye eye, double ipd_m) noexcept {
    const glm::dvec3 right_wall = head.R_wall_head * glm::dvec3(1.0, 0.0, 0.0);
    switch (eye) {
    case Eye::Left:
        return head.position_wall_m - 0.5 * ipd_m * right_wall;
    case Eye::Right:
        return head.position_wall_m + 0.5 * ipd_m * right_wall;
    case Eye::Mono:
        break;
    }
    return head.position_wall_m;
}

StereoMode parseStereoMode(std::string_view text) {
    return detail::parseEnumName<StereoMode>(kModeNames, text, "stereo mode");
}

std::string_view toString(StereoMode mode) noexcept { return detail::enumName<StereoMode>(kModeNames, mode); }

Viewport eyeViewport(StereoMode mode, Eye eye, int width_px, int height_px) noexcept {
    const bool isRight = eye == Eye::Right;
    switch (mode) {
    case StereoMode::SideBySide: {
        const int leftWidth_px = width_px / 2;
        return isRight ? Viewport{leftWidth_px, 0, width_px - leftWidth_px, height_px}
                       : Viewport{0, 0, leftWidth_px, height_px};
    }
    case StereoMode::TopBottom: {
        // GL's origin is the lower left, so the top half (left eye) starts at the bottom half's height.
        const int topHeight_px = height_px / 2;
        const int bottomHeight_px = height_px - topHeight_px;
        return isRight ? Viewport{0, 0, width_px, bottomHeight_px}
                       : Viewport{0, bottomHeight_px, width_px, topHeight_px};
    }
    case StereoMode::Mono:
    case StereoMode::Anaglyph:
    case StereoMode::QuadBuffer:
        break;
    }
    return Viewport{0, 0, width_px, height_px};
}

std::span<const Eye> eyesOf(StereoMode mode) noexcept {
    static constexpr Eye kMono[] = {Eye::Mono};
    static constexpr Eye kStereo[] = {Eye::Left, Eye::Right};
    if (mode == StereoMode::Mono) return kMono;
    return kStereo;
}

// Eric Dubois, "Conversion of a Stereo Pair to Anaglyph with the Least-Squares Projection Method"
// (University of Ottawa, March 2009; method from "A projection method to generate anaglyph stereo
// images", ICASSP 2001): the red-cyan matrices as published there, rounded to three decimals. The
// same values are used by Bino, Dolphin and other viewers. Written row by row (out = M * in), so
// transposed for GLM's column-major constructor.
glm::mat3 duboisLeftMatrix() noexcept {
    return glm::transpose(glm::mat3(0.437f, 0.449f, 0.164f,     //
                                    -0.062f, -0.062f, -0.024f,  //
                                    -0.048f, -0.050f, -0.017f));
}

glm::mat3 duboisRightMatrix() noexcept {
    return glm::transpose(glm::mat3(-0.011f, -0.032f, -0.007f,  //
                                    0.377f, 0.761f, 0.009f,     //
                                    -0.026f, -0.093f, 1.234f));
}

Screen desktopScreen(int width_px, int height_px) {
    const double height_m = kDesktopScreenWidth_m * static_cast<double>(height_px) / static_cast<double>(width_px);
    const double halfWidth_m = 0.5 * kDesktopScreenWidth_m;
    const double bottom_m = kDesktopEyeHeight_m - 0.5 * height_m;
    Screen screen;
    screen.name = "desktop";
    screen.pa_m = {-halfWidth_m, bottom_m, 0.0};
    screen.pb_m = {halfWidth_m, bottom_m, 0.0};
    screen.pc_m = {-halfWidth_m, bottom_m + height_m, 0.0};
    return screen;
}

HeadPose desktopHead() noexcept {
    HeadPose head;
    head.position_wall_m = {0.0, kDesktopEyeHeight_m, kDesktopViewDistance_m};
    return head;
}

std::vector<EyeView> stereoViews(const Screen& screen, const HeadPose& head, double ipd_m, StereoMode mode,
                                 double near_m, double far_m) {
    std::vector<EyeView> views;
    for (const Eye eye : eyesOf(mode))
        views.push_back(offAxisView(screen, eyePosition(head, eye, ipd_m), near_m, far_m, eye));
    return views;
}

Screen scaledScreen(const Screen& screen, const glm::dvec3& centre_wall_m, double factor) {
    Screen scaled = screen;
    for (glm::dvec3* corner : {&scaled.pa_m, &scaled.pb_m, &scaled.pc_m}) *corner = centre_wall_m + factor * (*corner - centre_wall_m);
    return scaled;
}

std::vector<EyeView> convergedStereoViews(const Screen& screen, const HeadPose& head, double eyeSeparation_m, double zeroParallax_m,
                                          StereoMode mode, double near_m, double far_m) {
    const ScreenBasis basis = screenBasis(screen);
    const double headToScreen_m = glm::dot(head.position_wall_m - screen.pa_m, basis.normal);
    if (!(headToScreen_m > kMinEyeToScreen_m) || !(zeroParallax_m > 0.0))
        return stereoViews(screen, head, eyeSeparation_m, mode, near_m, far_m);
    // Scaling about the head keeps every pixel's ray of the head's view: only where the eyes'
    // images coincide moves, and the picture of the centre eye is the physical one.
    return stereoViews(scaledScreen(screen, head.position_wall_m, zeroParallax_m / headToScreen_m), head, eyeSeparation_m, mode,
                       near_m, far_m);
}

}  // namespace cw::render
