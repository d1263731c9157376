#include "ShadowCascades.h"

#include <numbers>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

namespace cw::render::detail {
namespace {

constexpr double kPi = std::numbers::pi;

/// A desktop eye looking north from (x, y, height) over the city, yaw degrees clockwise from north.
CascadeEye eyeAt(const glm::dvec3& position_city, double yaw_deg = 0.0, double scale = 1.0) {
    const Screen screen = desktopScreen(1600, 900);
    const EyeView view = offAxisView(screen, desktopHead().position_wall_m, 0.05, 1e4);
    // City to wall: heading, then city z up -> wall y up, city north -> wall -z (into the screen).
    glm::dmat4 R_wall_city(0.0);
    R_wall_city[0] = {1.0, 0.0, 0.0, 0.0};
    R_wall_city[1] = {0.0, 0.0, -1.0, 0.0};
    R_wall_city[2] = {0.0, 1.0, 0.0, 0.0};
    R_wall_city[3] = {0.0, 0.0, 0.0, 1.0};
    const glm::dmat4 T_wall_city = glm::translate(glm::dmat4(1.0), desktopHead().position_wall_m) *
                                   glm::scale(glm::dmat4(1.0), glm::dvec3(scale)) * R_wall_city *
                                   glm::rotate(glm::dmat4(1.0), yaw_deg * kPi / 180.0, glm::dvec3(0.0, 0.0, 1.0)) *
                                   glm::translate(glm::dmat4(1.0), -position_city);
    return {viewOfCity(view, T_wall_city), view.frustum};
}

CascadeSettings settingsFor(int cascades = 2) {
    CascadeSettings settings;
    settings.cascades = cascades;
    settings.mapSize_px = 1024;
    settings.towardSun_city = {-0.4, -0.6, 0.7};
    settings.near_m = 10.0;
    settings.far_m = 600.0;
    settings.casterMin_m = {-2000.0, -2000.0, 0.0};
    settings.casterMax_m = {2000.0, 2000.0, 120.0};
    return settings;
}

glm::dvec3 clipOf(const glm::dmat4& clip_city, const glm::dvec3& p) {
    const glm::dvec4 clip = clip_city * glm::dvec4(p, 1.0);
    return glm::dvec3(clip) / clip.w;
}

TEST(ShadowCascades, PracticalSplitsBlendLogarithmicAndUniform) {
    const std::vector<double> uniform = practicalSplits(1.0, 101.0, 2, 0.0);
    ASSERT_EQ(uniform.size(), 3u);
    EXPECT_DOUBLE_EQ(uniform[1], 51.0);
    const std::vector<double> logarithmic = practicalSplits(1.0, 100.0, 2, 1.0);
    EXPECT_NEAR(logarithmic[1], 10.0, 1e-12);
    const std::vector<double> practical = practicalSplits(1.0, 100.0, 4, 0.7);
    ASSERT_EQ(practical.size(), 5u);
    EXPECT_DOUBLE_EQ(practical.front(), 1.0);
    EXPECT_DOUBLE_EQ(practical.back(), 100.0);
    for (std::size_t i = 1; i < practical.size(); ++i) EXPECT_GT(practical[i], practical[i - 1]);
    // Between the logarithmic and the uniform split, weighted 0.7 : 0.3.
    const double log1 = std::pow(100.0, 0.25), uni1 = 1.0 + 99.0 * 0.25;
    EXPECT_NEAR(practical[1], 0.7 * log1 + 0.3 * uni1, 1e-12);
}

TEST(ShadowCascades, EveryCascadeHoldsItsSliceOfEveryEyeAndTheCasters) {
    const CascadeEye eyes[] = {eyeAt({-0.032, -300.0, 60.0}, 20.0), eyeAt({0.032, -300.0, 60.0}, 20.0)};
    const CascadeSettings settings = settingsFor(3);
    const std::vector<ShadowCascade> cascades = fitCascades(eyes, settings);
    ASSERT_EQ(cascades.size(), 3u);
    EXPECT_DOUBLE_EQ(cascades.front().near_m, settings.near_m);
    EXPECT_DOUBLE_EQ(cascades.back().far_m, settings.far_m);
    for (std::size_t c = 0; c < cascades.size(); ++c) {
        const ShadowCascade& cascade = cascades[c];
        if (c > 0) {
            EXPECT_DOUBLE_EQ(cascade.near_m, cascades[c - 1].far_m);
            EXPECT_GT(cascade.radius_m, cascades[c - 1].radius_m) << "farther slices are larger";
        }
        for (const CascadeEye& eye : eyes) {
            const glm::dmat4 T_city_eye = glm::inverse(eye.T_eye_city);
            for (const double depth : {cascade.near_m, cascade.far_m}) {
                const double k = depth / eye.frustum.near_m;
                for (const double x : {eye.frustum.left_m * k, eye.frustum.right_m * k})
                    for (const double y : {eye.frustum.bottom_m * k, eye.frustum.top_m * k}) {
                        const glm::dvec3 corner = glm::dvec3(T_city_eye * glm::dvec4(x, y, -depth, 1.0));
                        const glm::dvec3 clip = clipOf(cascade.clip_city, corner);
                        EXPECT_LE(std::abs(clip.x), 1.0) << "cascade " << c;
                        EXPECT_LE(std::abs(clip.y), 1.0) << "cascade " << c;
                        EXPECT_GE(clip.z, 0.0);
                        EXPECT_LE(clip.z, 1.0);
                    }
            }
        }
        // Casters anywhere in the box (toward the sun from the slice) lie inside the depth range.
        for (int i = 0; i < 8; ++i) {
            const glm::dvec3 corner((i & 1) ? settings.casterMax_m.x : settings.casterMin_m.x,
                                    (i & 2) ? settings.casterMax_m.y : settings.casterMin_m.y,
                                    (i & 4) ? settings.casterMax_m.z : settings.casterMin_m.z);
            const double z = clipOf(cascade.clip_city, corner).z;
            EXPECT_GE(z, 0.0);
            EXPECT_LE(z, 1.0);
        }
        EXPECT_NEAR(cascade.texel_m, 2.0 * cascade.radius_m / settings.mapSize_px, 1e-12);
    }
}

TEST(ShadowCascades, DepthGrowsAwayFromTheSun) {
    const CascadeEye eye[] = {eyeAt({0.0, -300.0, 60.0})};
    const CascadeSettings settings = settingsFor();
    const ShadowCascade cascade = fitCascades(eye, settings).front();
    const glm::dvec3 sun = glm::normalize(settings.towardSun_city);
    const glm::dvec3 p(0.0, -200.0, 10.0);
    EXPECT_LT(clipOf(cascade.clip_city, p + 20.0 * sun).z, clipOf(cascade.clip_city, p).z);
    // Moving along the sun direction does not move the point on the map.
    EXPECT_NEAR(clipOf(cascade.clip_city, p + 20.0 * sun).x, clipOf(cascade.clip_city, p).x, 1e-9);
    EXPECT_NEAR(clipOf(cascade.clip_city, p + 20.0 * sun).y, clipOf(cascade.clip_city, p).y, 1e-9);
}

TEST(ShadowCascades, TurningTheViewKeepsTheTexelSize) {
    const CascadeSettings settings = settingsFor();
    const CascadeEye north[] = {eyeAt({0.0, -300.0, 60.0}, 0.0)};
    const CascadeEye east[] = {eyeAt({0.0, -300.0, 60.0}, 73.0)};
    const std::vector<ShadowCascade> a = fitCascades(north, settings);
    const std::vector<ShadowCascade> b = fitCascades(east, settings);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t c = 0; c < a.size(); ++c) EXPECT_DOUBLE_EQ(a[c].texel_m, b[c].texel_m);
}

TEST(ShadowCascades, MovingTheViewMovesTheMapByWholeTexels) {
    const CascadeSettings settings = settingsFor();
    const glm::dvec3 fixedPoint(13.7, -151.3, 4.2);
    double fraction0 = -1.0;
    for (int step = 0; step < 12; ++step) {
        const CascadeEye eye[] = {eyeAt({0.37 * step, -300.0 + 1.13 * step, 60.0})};
        const ShadowCascade cascade = fitCascades(eye, settings).front();
        const glm::dvec3 clip = clipOf(cascade.clip_city, fixedPoint);
        // The fixed point's position in texels keeps its fraction: texel edges stay put in the city.
        const double texelX = (0.5 * clip.x + 0.5) * settings.mapSize_px;
        const double texelY = (0.5 * clip.y + 0.5) * settings.mapSize_px;
        const double fraction = (texelX - std::floor(texelX)) + 10.0 * (texelY - std::floor(texelY));
        if (step == 0) fraction0 = fraction;
        EXPECT_NEAR(fraction, fraction0, 1e-6) << "step " << step;
    }
}

TEST(ShadowCascades, NavigationScaleIsInCityMetres) {
    // Giant mode: the same physical view with the city at 1/100 covers 100 times the city depth,
    // so a slice given in city metres is the same region.
    const CascadeSettings settings = settingsFor();
    const CascadeEye normal[] = {eyeAt({0.0, -300.0, 60.0}, 0.0, 1.0)};
    const CascadeEye giant[] = {eyeAt({0.0, -300.0, 60.0}, 0.0, 0.01)};
    const ShadowCascade a = fitCascades(normal, settings).front();
    const ShadowCascade b = fitCascades(giant, settings).front();
    EXPECT_NEAR(a.radius_m, b.radius_m, 1e-6 * a.radius_m);
    EXPECT_NEAR(glm::distance(a.centre_city_m, b.centre_city_m), 0.0, 2.0 * a.texel_m);
}

TEST(ShadowCascades, ShadowDistanceFollowsTheCameraHeight) {
    EXPECT_DOUBLE_EQ(shadowDistance_m(1.7), 150.0);
    EXPECT_DOUBLE_EQ(shadowDistance_m(200.0), 600.0);
    EXPECT_DOUBLE_EQ(shadowDistance_m(1e5), 6000.0);
    EXPECT_DOUBLE_EQ(shadowDistance_m(std::nan("")), 6000.0);
}

TEST(ShadowCascades, LightFrameLooksAlongTheSunRays) {
    for (const glm::dvec3 sun : {glm::dvec3(-0.4, -0.6, 0.7), glm::dvec3(0.0, 0.0, 1.0), glm::dvec3(0.0, 1.0, 0.01)}) {
        const glm::dmat4 T_light_city = lightFrame(sun);
        const glm::dvec3 forward = glm::dvec3(T_light_city * glm::dvec4(-glm::normalize(sun), 0.0));
        EXPECT_NEAR(forward.z, -1.0, 1e-12);
        EXPECT_NEAR(std::abs(glm::determinant(glm::dmat3(T_light_city))), 1.0, 1e-12);
    }
}

}  // namespace
}  // namespace cw::render::detail
