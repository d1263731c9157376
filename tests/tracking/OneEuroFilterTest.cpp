#include <cw/tracking/OneEuroFilter.h>

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace cw::tracking {
namespace {

TEST(OneEuroFilter, AlphaIsTheFirstOrderLowPassFactor) {
    // tau = 1 / (2 pi fc); alpha = 1 / (1 + tau / dt).
    EXPECT_NEAR(lowPassAlpha(1.0, 0.01), 1.0 / (1.0 + 1.0 / (2.0 * std::numbers::pi * 0.01)), 1e-15);
    EXPECT_GT(lowPassAlpha(100.0, 0.01), lowPassAlpha(1.0, 0.01));
}

TEST(OneEuroFilter, PassesTheFirstValueAndHoldsAConstant) {
    OneEuroVectorFilter filter;
    EXPECT_EQ(filter.filter({1.0, 2.0, 3.0}, 0.0), glm::dvec3(1.0, 2.0, 3.0));
    for (int i = 1; i < 100; ++i) EXPECT_EQ(filter.filter({1.0, 2.0, 3.0}, i * 0.01), glm::dvec3(1.0, 2.0, 3.0));
    EXPECT_EQ(filter.velocity(), glm::dvec3(0.0));
}

TEST(OneEuroFilter, QuietsJitterAtRestAndFollowsFastMotion) {
    std::mt19937 random(42);
    std::normal_distribution<double> noise(0.0, 0.002);
    OneEuroVectorFilter filter({.minCutoff_hz = 1.0, .beta = 3.0, .derivativeCutoff_hz = 1.0});
    double rawSquares = 0.0, filteredSquares = 0.0;
    for (int i = 0; i < 600; ++i) {
        const glm::dvec3 raw(noise(random), noise(random), noise(random));
        const glm::dvec3 out = filter.filter(raw, i / 60.0);
        if (i >= 60) {
            rawSquares += glm::dot(raw, raw);
            filteredSquares += glm::dot(out, out);
        }
    }
    EXPECT_LT(std::sqrt(filteredSquares / rawSquares), 0.4) << "jitter at rest falls below 40 %";

    // A steady 1 m/s: the speed raises the cutoff, so the lag is far below the 1 Hz rest cutoff's
    // 1 / (2 pi) = 160 ms.
    OneEuroVectorFilter moving({.minCutoff_hz = 1.0, .beta = 3.0, .derivativeCutoff_hz = 1.0});
    glm::dvec3 out(0.0);
    for (int i = 0; i < 300; ++i) out = moving.filter({i / 60.0, 0.0, 0.0}, i / 60.0);
    const double lag_s = 299 / 60.0 - out.x;
    EXPECT_LT(lag_s, 0.05);
    EXPECT_NEAR(moving.velocity().x, 1.0, 0.01);
}

TEST(OneEuroFilter, RotationVectorRoundTrips) {
    const glm::dvec3 v(0.3, -0.2, 0.9);
    const glm::dvec3 back = rotationVector(quaternionOf(v));
    EXPECT_NEAR(glm::distance(v, back), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(rotationVector(glm::dquat(1.0, 0.0, 0.0, 0.0))), 0.0, 1e-15);
    // -q is the same rotation: the vector must not flip.
    EXPECT_NEAR(glm::distance(rotationVector(-quaternionOf(v)), v), 0.0, 1e-12);
}

TEST(OneEuroFilter, RotationFilterEstimatesAngularVelocity) {
    OneEuroRotationFilter filter({.minCutoff_hz = 1.0, .beta = 1.0, .derivativeCutoff_hz = 1.0});
    const glm::dvec3 axis = glm::normalize(glm::dvec3(0.0, 1.0, 0.2));
    glm::dquat out;
    for (int i = 0; i < 300; ++i) out = filter.filter(quaternionOf(axis * (0.5 * i / 60.0)), i / 60.0);
    EXPECT_NEAR(glm::distance(filter.angularVelocity(), axis * 0.5), 0.0, 0.01);
    const double trueAngle = 0.5 * 299 / 60.0;
    const double lagAngle = trueAngle - glm::dot(rotationVector(out), axis);
    // A first-order low-pass trails a ramp by its time constant: 1 / (2 pi (1 Hz + 1 * 0.5 rad/s)).
    const double expectedLag_s = 1.0 / (2.0 * std::numbers::pi * 1.5);
    EXPECT_NEAR(lagAngle / 0.5, expectedLag_s, 0.1 * expectedLag_s);
}

}  // namespace
}  // namespace cw::tracking
