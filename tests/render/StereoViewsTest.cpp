#include <cw/render/StereoViews.h>

#include <cmath>
#include <numbers>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "ThrownError.h"

namespace {

using namespace cw::render;
using cw::test::thrownMessage;

constexpr double kPi = std::numbers::pi;
constexpr double kIpd_m = 0.064;
constexpr double kNear_m = 0.1;
constexpr double kFar_m = 100.0;

// A 0.6 m wide, 16:9 screen in the plane z = 0 of the wall frame, centred on the origin, facing +z.
constexpr double kWidth_m = 0.6;
constexpr double kHeight_m = kWidth_m * 1080.0 / 1920.0;
constexpr int kWidth_px = 1920;
constexpr int kHeight_px = 1080;

Screen centredScreen() {
    Screen screen;
    screen.name = "front";
    screen.pa_m = {-0.5 * kWidth_m, -0.5 * kHeight_m, 0.0};
    screen.pb_m = {0.5 * kWidth_m, -0.5 * kHeight_m, 0.0};
    screen.pc_m = {-0.5 * kWidth_m, 0.5 * kHeight_m, 0.0};
    return screen;
}

glm::dvec3 toNdc(const EyeView& view, const glm::dvec3& p_wall_m) {
    const glm::dvec4 clip = view.projection * view.T_eye_wall * glm::dvec4(p_wall_m, 1.0);
    EXPECT_GT(clip.w, 0.0) << "point behind the eye";
    return glm::dvec3(clip) / clip.w;
}

// Window pixels, x to the right from the left edge, y up from the bottom (GL).
glm::dvec2 toPixel(const EyeView& view, const glm::dvec3& p_wall_m) {
    const glm::dvec3 ndc = toNdc(view, p_wall_m);
    return {(ndc.x + 1.0) * 0.5 * kWidth_px, (ndc.y + 1.0) * 0.5 * kHeight_px};
}

HeadPose headAt(const glm::dvec3& position_wall_m) {
    HeadPose head;
    head.position_wall_m = position_wall_m;
    return head;
}

TEST(OffAxisProjection, CentredEyeMatchesGlmPerspective) {
    const double distance_m = 0.7;
    const EyeView view = offAxisView(centredScreen(), {0.0, 0.0, distance_m}, kNear_m, kFar_m);
    const Frustum frustum = offAxisFrustum(centredScreen(), {0.0, 0.0, distance_m}, kNear_m, kFar_m);
    EXPECT_NEAR(frustum.left_m, -frustum.right_m, 1e-15);
    EXPECT_NEAR(frustum.bottom_m, -frustum.top_m, 1e-15);
    EXPECT_NEAR(frustum.eyeToScreen_m, distance_m, 1e-15);

    const double fovY_rad = 2.0 * std::atan(0.5 * kHeight_m / distance_m);
    const glm::dmat4 expected = glm::perspective(fovY_rad, kWidth_m / kHeight_m, kNear_m, kFar_m);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(view.projection[c][r], expected[c][r], 1e-12) << c << "," << r;

    // The screen is axis-aligned with the wall, so the view is just the translation to the eye.
    const glm::dmat4 expectedView = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.0, -distance_m));
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(view.T_eye_wall[c][r], expectedView[c][r], 1e-15);
}

TEST(OffAxisProjection, OffCentreEyeGivesAsymmetricBounds) {
    const glm::dvec3 eye_wall_m{0.1, 0.05, 0.7};
    const Frustum frustum = offAxisFrustum(centredScreen(), eye_wall_m, kNear_m, kFar_m);
    const double scale = kNear_m / 0.7;
    EXPECT_NEAR(frustum.left_m, (-0.5 * kWidth_m - 0.1) * scale, 1e-14);
    EXPECT_NEAR(frustum.right_m, (0.5 * kWidth_m - 0.1) * scale, 1e-14);
    EXPECT_NEAR(frustum.bottom_m, (-0.5 * kHeight_m - 0.05) * scale, 1e-14);
    EXPECT_NEAR(frustum.top_m, (0.5 * kHeight_m - 0.05) * scale, 1e-14);
    EXPECT_GT(-frustum.left_m, frustum.right_m);  // eye right of centre: more screen to its left
    EXPECT_EQ(frustum.near_m, kNear_m);
    EXPECT_EQ(frustum.far_m, kFar_m);

    // The screen's corners land on the NDC corners whatever the eye position.
    const EyeView view = offAxisView(centredScreen(), eye_wall_m, kNear_m, kFar_m);
    const glm::dvec3 lowerLeft = toNdc(view, centredScreen().pa_m);
    const glm::dvec3 upperRight = toNdc(view, {0.5 * kWidth_m, 0.5 * kHeight_m, 0.0});
    EXPECT_NEAR(lowerLeft.x, -1.0, 1e-12);
    EXPECT_NEAR(lowerLeft.y, -1.0, 1e-12);
    EXPECT_NEAR(upperRight.x, 1.0, 1e-12);
    EXPECT_NEAR(upperRight.y, 1.0, 1e-12);
}

TEST(OffAxisProjection, RotatedCaveSideWallProjectsCorrectly) {
    // Left wall of a 3 m CAVE (wall frame y up, floor at y = 0), at x = -1.5, facing +x.
    Screen side;
    side.name = "left";
    side.pa_m = {-1.5, 0.0, 1.5};
    side.pb_m = {-1.5, 0.0, -1.5};
    side.pc_m = {-1.5, 3.0, 1.5};
    ASSERT_FALSE(validateScreen(side).has_value());
    const ScreenBasis basis = screenBasis(side);
    EXPECT_NEAR(glm::distance(basis.normal, glm::dvec3(1.0, 0.0, 0.0)), 0.0, 1e-15);

    const glm::dvec3 eye_wall_m{0.2, 1.6, -0.3};
    const EyeView view = offAxisView(side, eye_wall_m, kNear_m, kFar_m);
    // 0.75 m along pb - pa from pa (a quarter of the width) and 2 m up (two thirds of the height).
    const glm::dvec3 onWall_m{-1.5, 2.0, 0.75};
    const glm::dvec3 ndc = toNdc(view, onWall_m);
    EXPECT_NEAR(ndc.x, -0.5, 1e-12);
    EXPECT_NEAR(ndc.y, 2.0 * (2.0 / 3.0) - 1.0, 1e-12);
    EXPECT_GT(ndc.z, -1.0);
    EXPECT_LT(ndc.z, 1.0);
    // The eye is at the origin of the eye frame, and the wall is 1.7 m down its -z axis.
    const glm::dvec4 eyeInEye = view.T_eye_wall * glm::dvec4(eye_wall_m, 1.0);
    EXPECT_NEAR(glm::length(glm::dvec3(eyeInEye)), 0.0, 1e-15);
    const glm::dvec4 footInEye = view.T_eye_wall * glm::dvec4(-1.5, eye_wall_m.y, eye_wall_m.z, 1.0);
    EXPECT_NEAR(footInEye.z, -1.7, 1e-12);
    EXPECT_NEAR(offAxisFrustum(side, eye_wall_m, kNear_m, kFar_m).eyeToScreen_m, 1.7, 1e-12);
    // A point just outside the wall's edge is outside [-1, 1].
    EXPECT_GT(toNdc(view, {-1.5, 3.1, 0.0}).y, 1.0);
}

TEST(StereoViews, PointOnScreenPlaneHasZeroDisparity) {
    for (const glm::dvec3& head_m : {glm::dvec3(0.0, 0.0, 0.7), glm::dvec3(0.25, -0.1, 0.4)}) {
        const auto views = stereoViews(centredScreen(), headAt(head_m), kIpd_m, StereoMode::SideBySide, kNear_m, kFar_m);
        ASSERT_EQ(views.size(), 2u);
        for (const glm::dvec3& p_m : {glm::dvec3(0.0, 0.0, 0.0), glm::dvec3(0.21, -0.1, 0.0), glm::dvec3(-0.29, 0.16, 0.0)}) {
            const glm::dvec2 left_px = toPixel(views[0], p_m);
            const glm::dvec2 right_px = toPixel(views[1], p_m);
            EXPECT_NEAR(left_px.x, right_px.x, 1e-6);
            EXPECT_NEAR(left_px.y, right_px.y, 1e-6);
            // ... and it is the pixel under the point on the physical screen.
            EXPECT_NEAR(left_px.x, (p_m.x / kWidth_m + 0.5) * kWidth_px, 1e-6);
        }
    }
}

TEST(StereoViews, PointBehindScreenHasPredictedDisparity) {
    const double eyeToScreen_m = 0.7;
    const auto views = stereoViews(centredScreen(), headAt({0.0, 0.0, eyeToScreen_m}), kIpd_m, StereoMode::Anaglyph,
                                   kNear_m, kFar_m);
    ASSERT_EQ(views.size(), 2u);
    ASSERT_EQ(views[0].eye, Eye::Left);
    ASSERT_EQ(views[1].eye, Eye::Right);
    const double pxPerMetre = kWidth_px / kWidth_m;
    for (const double behind_m : {0.3, 1.0, 5.0}) {
        const glm::dvec3 p_m{0.05, 0.02, -behind_m};
        const double disparity_px = toPixel(views[1], p_m).x - toPixel(views[0], p_m).x;
        const double predicted_px = kIpd_m * behind_m / (behind_m + eyeToScreen_m) * pxPerMetre;
        EXPECT_GT(disparity_px, 0.0) << "uncrossed: the right eye sees it further right";
        EXPECT_NEAR(disparity_px, predicted_px, 1.0) << behind_m;
        EXPECT_NEAR(toPixel(views[1], p_m).y, toPixel(views[0], p_m).y, 1e-6);  // no vertical parallax
    }
    // D = 1 m: 0.064 * 1 / 1.7 m = 37.6 mm on screen, 120.5 px.
    const glm::dvec3 p_m{0.0, 0.0, -1.0};
    EXPECT_NEAR(toPixel(views[1], p_m).x - toPixel(views[0], p_m).x, 120.5, 1.0);
}

TEST(StereoViews, PointInFrontOfScreenHasCrossedDisparity) {
    const double eyeToScreen_m = 0.7;
    const auto views = stereoViews(centredScreen(), headAt({0.0, 0.0, eyeToScreen_m}), kIpd_m, StereoMode::QuadBuffer,
                                   kNear_m, kFar_m);
    ASSERT_EQ(views.size(), 2u);
    const double inFront_m = 0.2;
    const glm::dvec3 p_m{-0.03, 0.01, inFront_m};
    const double disparity_px = toPixel(views[1], p_m).x - toPixel(views[0], p_m).x;
    EXPECT_LT(disparity_px, 0.0);
    const double predicted_px = -kIpd_m * inFront_m / (eyeToScreen_m - inFront_m) * (kWidth_px / kWidth_m);
    EXPECT_NEAR(disparity_px, predicted_px, 1.0);
}

TEST(StereoViews, EyesFollowHeadRotation) {
    HeadPose head = headAt({1.0, 1.6, 2.0});
    EXPECT_NEAR(glm::distance(eyePosition(head, Eye::Left, kIpd_m), glm::dvec3(0.968, 1.6, 2.0)), 0.0, 1e-15);
    EXPECT_NEAR(glm::distance(eyePosition(head, Eye::Right, kIpd_m), glm::dvec3(1.032, 1.6, 2.0)), 0.0, 1e-15);
    EXPECT_EQ(eyePosition(head, Eye::Mono, kIpd_m), head.position_wall_m);

    // Turned 90 degrees to the left about the wall's up axis: the head's right axis is now -z.
    head.R_wall_head = glm::angleAxis(0.5 * kPi, glm::dvec3(0.0, 1.0, 0.0));
    const glm::dvec3 left_m = eyePosition(head, Eye::Left, kIpd_m);
    const glm::dvec3 right_m = eyePosition(head, Eye::Right, kIpd_m);
    EXPECT_NEAR(glm::distance(left_m, glm::dvec3(1.0, 1.6, 2.032)), 0.0, 1e-12);
    EXPECT_NEAR(glm::distance(right_m, glm::dvec3(1.0, 1.6, 1.968)), 0.0, 1e-12);
    EXPECT_NEAR(glm::distance(left_m, right_m), kIpd_m, 1e-12);

    // Rolled 90 degrees (ear to shoulder) about its viewing axis: eyes one above the other.
    head.R_wall_head = glm::angleAxis(0.5 * kPi, glm::dvec3(0.0, 0.0, 1.0));
    EXPECT_NEAR(eyePosition(head, Eye::Right, kIpd_m).y - eyePosition(head, Eye::Left, kIpd_m).y, kIpd_m, 1e-12);

    const auto views = stereoViews(centredScreen(), head, kIpd_m, StereoMode::TopBottom, kNear_m, kFar_m);
    ASSERT_EQ(views.size(), 2u);
    EXPECT_EQ(views[0].eye_wall_m, eyePosition(head, Eye::Left, kIpd_m));
    EXPECT_EQ(views[1].eye_wall_m, eyePosition(head, Eye::Right, kIpd_m));
}

TEST(StereoViews, ViewportsPerMode) {
    EXPECT_EQ(eyeViewport(StereoMode::SideBySide, Eye::Left, 1921, 1080), (Viewport{0, 0, 960, 1080}));
    EXPECT_EQ(eyeViewport(StereoMode::SideBySide, Eye::Right, 1921, 1080), (Viewport{960, 0, 961, 1080}));
    // Left eye on top: GL's y grows upward, so the top half starts at the bottom half's height.
    EXPECT_EQ(eyeViewport(StereoMode::TopBottom, Eye::Left, 1920, 1081), (Viewport{0, 541, 1920, 540}));
    EXPECT_EQ(eyeViewport(StereoMode::TopBottom, Eye::Right, 1920, 1081), (Viewport{0, 0, 1920, 541}));
    for (const StereoMode mode : {StereoMode::Anaglyph, StereoMode::QuadBuffer})
        for (const Eye eye : {Eye::Left, Eye::Right})
            EXPECT_EQ(eyeViewport(mode, eye, 1920, 1080), (Viewport{0, 0, 1920, 1080}));
    EXPECT_EQ(eyeViewport(StereoMode::Mono, Eye::Mono, 800, 600), (Viewport{0, 0, 800, 600}));

    EXPECT_EQ(eyesOf(StereoMode::Mono).size(), 1u);
    EXPECT_EQ(stereoViews(centredScreen(), headAt({0, 0, 1}), kIpd_m, StereoMode::Mono, kNear_m, kFar_m).size(), 1u);
    EXPECT_EQ(stereoViews(centredScreen(), headAt({0, 0, 1}), kIpd_m, StereoMode::Mono, kNear_m, kFar_m)[0].eye_wall_m,
              glm::dvec3(0, 0, 1));
}

TEST(StereoViews, ModeNamesRoundTrip) {
    for (const StereoMode mode : {StereoMode::Mono, StereoMode::SideBySide, StereoMode::TopBottom,
                                  StereoMode::Anaglyph, StereoMode::QuadBuffer}) {
        EXPECT_EQ(parseStereoMode(toString(mode)), mode);
    }
    EXPECT_EQ(toString(StereoMode::SideBySide), "side-by-side");
    EXPECT_EQ(toString(StereoMode::QuadBuffer), "quad-buffer");
    EXPECT_EQ(toString(StereoMode::TopBottom), "top-bottom");
}

TEST(StereoViews, UnknownModeIsAnErrorNamingIt) {
    const std::string error = thrownMessage([] { parseStereoMode("interlaced"); });
    EXPECT_NE(error.find("'interlaced'"), std::string::npos) << error;
    EXPECT_NE(error.find("side-by-side"), std::string::npos) << error;
    const std::string exact = thrownMessage([] { parseStereoMode("Mono"); });  // names are exact
    EXPECT_NE(exact.find("'Mono'"), std::string::npos) << exact;
}

TEST(StereoViews, DegenerateScreenErrorNamesTheScreen) {
    EXPECT_FALSE(validateScreen(centredScreen()).has_value());

    Screen noWidth = centredScreen();
    noWidth.name = "powerwall";
    noWidth.pb_m = noWidth.pa_m;
    const auto widthError = validateScreen(noWidth);
    ASSERT_TRUE(widthError.has_value());
    EXPECT_NE(widthError->find("'powerwall'"), std::string::npos) << *widthError;
    EXPECT_NE(widthError->find("width"), std::string::npos) << *widthError;

    Screen noHeight = centredScreen();
    noHeight.name = "floor";
    noHeight.pc_m = noHeight.pa_m + glm::dvec3(0.0, 1e-4, 0.0);
    const auto heightError = validateScreen(noHeight);
    ASSERT_TRUE(heightError.has_value());
    EXPECT_NE(heightError->find("'floor'"), std::string::npos) << *heightError;

    Screen skewed = centredScreen();
    skewed.name = "cave-right";
    skewed.pc_m.x += 0.05;  // about 8.4 degrees off square
    const auto skewError = validateScreen(skewed);
    ASSERT_TRUE(skewError.has_value());
    EXPECT_NE(skewError->find("'cave-right'"), std::string::npos) << *skewError;
    EXPECT_NE(skewError->find("degrees"), std::string::npos) << *skewError;
    // Within a loose tolerance it passes; a tiny measurement error passes the default one.
    EXPECT_FALSE(validateScreen(skewed, 10.0 * kPi / 180.0).has_value());
    Screen measured = centredScreen();
    measured.pc_m.x += 0.001;
    EXPECT_FALSE(validateScreen(measured).has_value());

    Screen notFinite = centredScreen();
    notFinite.name = "nan";
    notFinite.pb_m.y = std::nan("");
    const auto nanError = validateScreen(notFinite);
    ASSERT_TRUE(nanError.has_value());
    EXPECT_NE(nanError->find("'nan'"), std::string::npos) << *nanError;
}

TEST(StereoViews, DuboisMatricesArePublishedValues) {
    const glm::mat3 left = duboisLeftMatrix();
    const glm::mat3 right = duboisRightMatrix();
    // GLM is [column][row]: left[c][r] is row r, column c of the published matrix.
    const float publishedLeft[3][3] = {{0.437f, 0.449f, 0.164f}, {-0.062f, -0.062f, -0.024f}, {-0.048f, -0.050f, -0.017f}};
    const float publishedRight[3][3] = {{-0.011f, -0.032f, -0.007f}, {0.377f, 0.761f, 0.009f}, {-0.026f, -0.093f, 1.234f}};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            EXPECT_FLOAT_EQ(left[c][r], publishedLeft[r][c]) << r << "," << c;
            EXPECT_FLOAT_EQ(right[c][r], publishedRight[r][c]) << r << "," << c;
        }
}

TEST(StereoViews, DuboisMapsWhiteSensibly) {
    const glm::vec3 white(1.0f);
    // The left eye drives the red channel, the right eye green and blue.
    const glm::vec3 fromLeft = duboisLeftMatrix() * white;  // row sums
    const glm::vec3 fromRight = duboisRightMatrix() * white;
    EXPECT_NEAR(fromLeft.r, 1.050f, 1e-5f);
    EXPECT_LT(fromLeft.g, 0.0f);
    EXPECT_LT(fromLeft.b, 0.0f);
    EXPECT_NEAR(fromRight.g, 1.147f, 1e-5f);
    EXPECT_NEAR(fromRight.b, 1.115f, 1e-5f);
    EXPECT_LT(fromRight.r, 0.0f);
    // White in both eyes stays (almost exactly) white: the least-squares fit preserves grey.
    const glm::vec3 both = fromLeft + fromRight;
    EXPECT_NEAR(both.r, 1.0f, 0.01f);
    EXPECT_NEAR(both.g, 1.0f, 0.01f);
    EXPECT_NEAR(both.b, 1.0f, 0.01f);
    // Red seen by the right eye only hardly reaches the red channel (no ghosting into the wrong eye).
    EXPECT_LT(std::abs((duboisRightMatrix() * glm::vec3(1.0f, 0.0f, 0.0f)).r), 0.02f);
}

TEST(StereoViews, DesktopDefaultIsAMonitorAtArmsLength) {
    const Screen screen = desktopScreen(1920, 1200);
    ASSERT_FALSE(validateScreen(screen).has_value());
    const ScreenBasis basis = screenBasis(screen);
    EXPECT_NEAR(basis.width_m, 0.6, 1e-12);
    EXPECT_NEAR(basis.height_m, 0.6 * 1200.0 / 1920.0, 1e-12);
    const HeadPose head = desktopHead();
    const glm::dvec3 centre_m = 0.5 * (screen.pb_m + screen.pc_m);
    EXPECT_NEAR(centre_m.y, head.position_wall_m.y, 1e-12);  // at eye height
    EXPECT_NEAR(glm::distance(centre_m, head.position_wall_m), 0.7, 1e-12);
    const Frustum frustum = offAxisFrustum(screen, head.position_wall_m, kNear_m, kFar_m);
    EXPECT_NEAR(frustum.eyeToScreen_m, 0.7, 1e-12);
    EXPECT_NEAR(frustum.left_m, -frustum.right_m, 1e-15);
    EXPECT_NEAR(2.0 * std::atan(frustum.right_m / kNear_m) * 180.0 / kPi, 46.4, 0.1);
}

TEST(StereoViews, GiantModeScalesTheCityNotTheWall) {
    // City z up to wall y up, city origin 2 m in front of the screen on the floor.
    const glm::dmat4 T_wall_city = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.0, -2.0)) *
                                   glm::rotate(glm::dmat4(1.0), -0.5 * kPi, glm::dvec3(1.0, 0.0, 0.0));
    const glm::dvec3 pivot_wall_m{0.3, 0.0, -1.0};
    const glm::dmat4 T_wall_giant = scaledAbout(T_wall_city, pivot_wall_m, 0.01);
    EXPECT_NEAR(uniformScale(T_wall_city), 1.0, 1e-12);
    EXPECT_NEAR(uniformScale(T_wall_giant), 0.01, 1e-12);

    const Screen screen = centredScreen();
    const HeadPose head = headAt({0.0, 0.0, 0.7});
    const auto views = stereoViews(screen, head, kIpd_m, StereoMode::SideBySide, kNear_m, kFar_m);

    // A 50 m tall tower in the city becomes 0.5 m tall in the wall frame.
    const glm::dvec4 foot_city(10.0, 20.0, 0.0, 1.0);
    const glm::dvec4 top_city(10.0, 20.0, 50.0, 1.0);
    EXPECT_NEAR(glm::distance(glm::dvec3(T_wall_city * foot_city), glm::dvec3(T_wall_city * top_city)), 50.0, 1e-9);
    EXPECT_NEAR(glm::distance(glm::dvec3(T_wall_giant * foot_city), glm::dvec3(T_wall_giant * top_city)), 0.5, 1e-9);

    // The city point at the pivot stays at the pivot.
    const glm::dvec4 pivot_city = glm::inverse(T_wall_city) * glm::dvec4(pivot_wall_m, 1.0);
    EXPECT_NEAR(glm::distance(glm::dvec3(T_wall_giant * pivot_city), pivot_wall_m), 0.0, 1e-12);

    // Eyes and screen are physical: the wall-frame views do not depend on navigation at all, only
    // their composition with it does.
    for (const EyeView& view : views) {
        const glm::dmat4 T_eye_city = viewOfCity(view, T_wall_city);
        const glm::dmat4 T_eye_giant = viewOfCity(view, T_wall_giant);
        EXPECT_EQ(T_eye_city, view.T_eye_wall * T_wall_city);
        const glm::dvec4 pivotInEye = T_eye_giant * pivot_city;
        const glm::dvec4 expected = view.T_eye_wall * glm::dvec4(pivot_wall_m, 1.0);
        EXPECT_NEAR(glm::distance(pivotInEye, expected), 0.0, 1e-12);
        const double height_m = glm::distance(glm::dvec3(T_eye_giant * foot_city), glm::dvec3(T_eye_giant * top_city));
        EXPECT_NEAR(height_m, 0.5, 1e-9);
    }
    const auto viewsAgain = stereoViews(screen, head, kIpd_m, StereoMode::SideBySide, kNear_m, kFar_m);
    EXPECT_EQ(viewsAgain[0].eye_wall_m, views[0].eye_wall_m);
    EXPECT_NEAR(glm::distance(viewsAgain[0].eye_wall_m, viewsAgain[1].eye_wall_m), kIpd_m, 1e-15);
}

}  // namespace

TEST(ReversedZProjection, MapsNearToOneInfinityToZeroAndKeepsTheOffAxisEdges) {
    Frustum frustum;
    frustum.left_m = -0.2;
    frustum.right_m = 0.1;
    frustum.bottom_m = -0.05;
    frustum.top_m = 0.15;
    frustum.near_m = 0.5;
    const glm::dmat4 projection = reversedZProjection(frustum);
    const auto ndc = [&](const glm::dvec3& p) {
        const glm::dvec4 clip = projection * glm::dvec4(p, 1.0);
        return glm::dvec3(clip) / clip.w;
    };
    EXPECT_NEAR(ndc({0.0, 0.0, -0.5}).z, 1.0, 1e-12);
    EXPECT_NEAR(ndc({0.0, 0.0, -5.0}).z, 0.1, 1e-12);
    EXPECT_LT(ndc({0.0, 0.0, -1e9}).z, 1e-8);
    EXPECT_NEAR(ndc({-0.2, -0.05, -0.5}).x, -1.0, 1e-12);
    EXPECT_NEAR(ndc({-0.2, -0.05, -0.5}).y, -1.0, 1e-12);
    EXPECT_NEAR(ndc({0.2, 0.3, -1.0}).x, 1.0, 1e-12);   // right edge scaled to twice the near distance
    EXPECT_NEAR(ndc({0.2, 0.3, -1.0}).y, 1.0, 1e-12);
}
