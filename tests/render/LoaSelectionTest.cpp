#include <cw/render/LoaSelection.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace {

using namespace cw::render;

constexpr std::array<std::uint32_t, 4> kLevels{1, 2, 3, 4};

TEST(AutoLoa, GeometricThresholds) {
    EXPECT_DOUBLE_EQ(loaSwitchHeight_m(1), 300.0);
    EXPECT_DOUBLE_EQ(loaSwitchHeight_m(2), 750.0);
    EXPECT_DOUBLE_EQ(loaSwitchHeight_m(3), 1875.0);
    EXPECT_DOUBLE_EQ(loaSwitchHeight_m(0), 80.0);  // LOA 0 gives way to LOA 1

    EXPECT_EQ(autoLoa(0.0, kLevels), 1u);
    EXPECT_EQ(autoLoa(299.0, kLevels), 1u);
    EXPECT_EQ(autoLoa(300.0, kLevels), 2u);
    EXPECT_EQ(autoLoa(749.0, kLevels), 2u);
    EXPECT_EQ(autoLoa(750.0, kLevels), 3u);
    EXPECT_EQ(autoLoa(1875.0, kLevels), 4u);
    EXPECT_EQ(autoLoa(1e7, kLevels), 4u);  // nothing coarser available
    EXPECT_EQ(autoLoa(-5.0, kLevels), 1u);
    EXPECT_EQ(autoLoa(std::nan(""), kLevels), 1u);

    LoaThresholds custom;
    custom.firstSwitch_m = 100.0;
    custom.ratio = 2.0;
    EXPECT_EQ(autoLoa(150.0, kLevels, std::nullopt, custom), 2u);
    EXPECT_EQ(autoLoa(200.0, kLevels, std::nullopt, custom), 3u);
}

TEST(AutoLoa, CityAsItIsNearTheGroundAbstractionsAbove) {
    constexpr std::array<std::uint32_t, 4> withLoa0{0, 1, 2, 3};
    EXPECT_EQ(autoLoa(1.7, withLoa0), 0u);   // walking
    EXPECT_EQ(autoLoa(79.0, withLoa0), 0u);  // low flight
    EXPECT_EQ(autoLoa(80.0, withLoa0), 1u);
    EXPECT_EQ(autoLoa(300.0, withLoa0), 2u);
    // Hysteresis about the 80 m switch: up at 92 m, back down below 69.6 m.
    EXPECT_EQ(autoLoa(91.0, withLoa0, 0u), 0u);
    EXPECT_EQ(autoLoa(93.0, withLoa0, 0u), 1u);
    EXPECT_EQ(autoLoa(70.0, withLoa0, 1u), 1u);
    EXPECT_EQ(autoLoa(69.0, withLoa0, 1u), 0u);
    // A ceiling at or above the first switch falls back to at most half of it.
    LoaThresholds odd;
    odd.firstSwitch_m = 100.0;
    odd.loa0Ceiling_m = 150.0;
    EXPECT_DOUBLE_EQ(loaSwitchHeight_m(0, odd), 50.0);
}

TEST(AutoLoa, MissingLevelsFallBackToFinerOnes) {
    const std::vector<std::uint32_t> sparse{4, 0, 1};  // any order
    EXPECT_EQ(autoLoa(100.0, sparse), 1u);
    EXPECT_EQ(autoLoa(1000.0, sparse), 1u);  // ideal 3, not available: the finer 1
    EXPECT_EQ(autoLoa(2000.0, sparse), 4u);
    const std::vector<std::uint32_t> coarse{3, 2};
    EXPECT_EQ(autoLoa(10.0, coarse), 2u);  // all coarser than ideal: the most detailed
    EXPECT_EQ(autoLoa(10.0, std::vector<std::uint32_t>{}), 0u);
    EXPECT_EQ(autoLoa(10.0, std::vector<std::uint32_t>{0}), 0u);
}

TEST(AutoLoa, HysteresisStopsFlipping) {
    // Hovering around the 300 m switch: +-10 % does not flip in either direction.
    std::uint32_t level = autoLoa(280.0, kLevels);
    ASSERT_EQ(level, 1u);
    for (int i = 0; i < 100; ++i) {
        const double height_m = 300.0 + 30.0 * std::sin(0.3 * i);  // 270 .. 330
        level = autoLoa(height_m, kLevels, level);
        ASSERT_EQ(level, 1u) << height_m;
    }
    level = autoLoa(346.0, kLevels, level);  // past 300 * 1.15
    ASSERT_EQ(level, 2u);
    for (int i = 0; i < 100; ++i) {
        const double height_m = 300.0 + 30.0 * std::sin(0.3 * i);
        level = autoLoa(height_m, kLevels, level);
        ASSERT_EQ(level, 2u) << height_m;
    }
    EXPECT_EQ(autoLoa(262.0, kLevels, 2u), 2u);
    EXPECT_EQ(autoLoa(260.0, kLevels, 2u), 1u);  // below 300 / 1.15
    EXPECT_EQ(autoLoa(862.0, kLevels, 2u), 2u);
    EXPECT_EQ(autoLoa(863.0, kLevels, 2u), 3u);  // above 750 * 1.15
    // A big jump skips levels at once, hysteresis or not.
    EXPECT_EQ(autoLoa(5000.0, kLevels, 1u), 4u);
    EXPECT_EQ(autoLoa(5.0, kLevels, 4u), 1u);
    // A current level that is not available is ignored; a non-finite height keeps a valid one.
    EXPECT_EQ(autoLoa(320.0, kLevels, 7u), 2u);
    EXPECT_EQ(autoLoa(std::nan(""), kLevels, 3u), 3u);
    LoaThresholds none;
    none.hysteresis = 0.0;
    EXPECT_EQ(autoLoa(301.0, kLevels, 1u, none), 2u);
}

TEST(LoaBlend, BlendsOverTheDurationWithSmoothstep) {
    LoaBlend blend(1, 0.6);
    EXPECT_FALSE(blend.blending());
    EXPECT_EQ(blend.to(), 1u);
    EXPECT_EQ(blend.opacity(1), 1.0);
    blend.request(1);
    EXPECT_FALSE(blend.blending());

    blend.request(2);
    ASSERT_TRUE(blend.blending());
    EXPECT_EQ(blend.from(), 1u);
    EXPECT_EQ(blend.to(), 2u);
    EXPECT_EQ(blend.t(), 0.0);
    blend.update(0.15);  // a quarter: smoothstep(0.25) = 0.15625
    EXPECT_NEAR(blend.t(), 0.15625, 1e-12);
    EXPECT_NEAR(blend.opacity(1), 1.0 - 0.15625, 1e-12);
    EXPECT_NEAR(blend.opacity(2), 0.15625, 1e-12);
    EXPECT_EQ(blend.opacity(3), 0.0);
    blend.update(0.15);
    EXPECT_NEAR(blend.t(), 0.5, 1e-12);
    blend.update(0.299);
    EXPECT_TRUE(blend.blending());
    blend.update(0.002);
    EXPECT_FALSE(blend.blending());
    EXPECT_EQ(blend.from(), 2u);
    EXPECT_EQ(blend.to(), 2u);
    EXPECT_EQ(blend.t(), 1.0);

    // The same total time in different frame sizes gives the same t.
    LoaBlend a(1), b(1);
    a.request(3);
    b.request(3);
    a.update(0.2);
    for (int i = 0; i < 8; ++i) b.update(0.025);
    EXPECT_NEAR(a.t(), b.t(), 1e-12);

    LoaBlend instant(1, 0.0);
    instant.request(4);
    EXPECT_FALSE(instant.blending());
    EXPECT_EQ(instant.to(), 4u);
}

// The opacities of levels 1..4 now.
std::array<double, 4> opacities(const LoaBlend& blend) {
    return {blend.opacity(1), blend.opacity(2), blend.opacity(3), blend.opacity(4)};
}

void expectContinuous(const std::array<double, 4>& before, const std::array<double, 4>& after, double tolerance,
                      const char* what) {
    for (std::size_t i = 0; i < before.size(); ++i)
        EXPECT_NEAR(before[i], after[i], tolerance) << what << ": level " << i + 1;
}

TEST(LoaBlend, RequestBackToFromReversesWithoutPopping) {
    LoaBlend blend(1, 0.6);
    blend.request(2);
    blend.update(0.2);
    const std::array<double, 4> before = opacities(blend);
    blend.request(1);
    expectContinuous(before, opacities(blend), 1e-12, "reverse");
    EXPECT_EQ(blend.to(), 1u);
    EXPECT_EQ(blend.from(), 2u);
    blend.update(0.2);  // the 0.2 s it had gone, back
    EXPECT_FALSE(blend.blending());
    EXPECT_EQ(blend.to(), 1u);
}

TEST(LoaBlend, ThirdLevelMidBlendContinuesSmoothly) {
    constexpr double kDuration_s = 0.6;
    constexpr double kDt_s = 1.0 / 60.0;
    // smoothstep's steepest slope is 1.5 / duration: no level may change faster than that.
    const double maxStep = 1.5 * kDt_s / kDuration_s + 1e-9;
    for (const double requestAt_s : {0.1, 0.45}) {  // from dominant, then to dominant
        LoaBlend blend(1, kDuration_s);
        blend.request(2);
        std::array<double, 4> previous = opacities(blend);
        bool requested = false;
        bool sawThree = false;
        for (int frame = 0; frame < 200; ++frame) {
            if (!requested && frame * kDt_s >= requestAt_s) {
                const std::uint32_t dominant = blend.t() >= 0.5 ? blend.to() : blend.from();
                blend.request(3);
                requested = true;
                expectContinuous(previous, opacities(blend), 1e-12, "at the request");
                ASSERT_TRUE(blend.pending());
                EXPECT_EQ(*blend.pending(), 3u);
                EXPECT_EQ(blend.to(), dominant) << "heads for the dominant level first";
            }
            blend.update(kDt_s);
            const std::array<double, 4> now = opacities(blend);
            for (std::size_t i = 0; i < now.size(); ++i)
                ASSERT_LE(std::abs(now[i] - previous[i]), maxStep) << "frame " << frame << " level " << i + 1;
            double sum = 0.0;
            for (const double opacity : now) sum += opacity;
            ASSERT_NEAR(sum, 1.0, 1e-12);
            sawThree = sawThree || now[2] > 0.0;
            previous = now;
        }
        EXPECT_TRUE(sawThree);
        EXPECT_FALSE(blend.blending());
        EXPECT_EQ(blend.to(), 3u);
        EXPECT_FALSE(blend.pending());
    }
}

TEST(LoaBlend, PendingBlendStartsWithTheLeftoverTime) {
    LoaBlend blend(1, 0.6);
    blend.request(2);
    blend.update(0.4);
    blend.request(3);  // 2 dominates: finish 1 -> 2 (0.2 s left), then 2 -> 3
    EXPECT_EQ(blend.to(), 2u);
    blend.update(0.35);  // 0.2 s to finish, 0.15 s into 2 -> 3
    ASSERT_TRUE(blend.blending());
    EXPECT_EQ(blend.from(), 2u);
    EXPECT_EQ(blend.to(), 3u);
    EXPECT_NEAR(blend.t(), 0.15625, 1e-12);
    // A later request replaces the pending one; requesting the target drops it.
    blend.request(4);
    blend.request(3);
    EXPECT_FALSE(blend.pending());
    blend.jumpTo(1);
    EXPECT_FALSE(blend.blending());
    EXPECT_EQ(blend.opacity(1), 1.0);
}

}  // namespace
