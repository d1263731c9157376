#include <cw/render/DynamicLandmarks.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

namespace cw::render {
namespace {

constexpr double kStart_m = 100.0;
constexpr double kEnd_m = 900.0;
constexpr double kMid_m = 0.5 * (kStart_m + kEnd_m);  // where the scale peaks: 1 + 800 / 400 = 3
constexpr double kFrame_s = 1.0 / 60.0;

scene::SceneDynamicLandmark landmark(std::uint32_t id, double x_m, double y_m, double radius_m) {
    scene::SceneDynamicLandmark result{};
    result.featureId = id;
    result.centre_m[0] = static_cast<float>(x_m);
    result.centre_m[1] = static_cast<float>(y_m);
    result.centre_m[2] = 0.0f;
    result.height_m = 100.0f;
    result.radius_m = static_cast<float>(radius_m);
    result.dStart_m = static_cast<float>(kStart_m);
    result.dEnd_m = static_cast<float>(kEnd_m);
    return result;
}

glm::dvec2 drawnCentre(const scene::SceneDynamicLandmark& source, const LandmarkInstance& instance) {
    return {double(source.centre_m[0]) + instance.offset_m[0], double(source.centre_m[1]) + instance.offset_m[1]};
}

glm::dvec2 offset(const LandmarkInstance& instance) { return {instance.offset_m[0], instance.offset_m[1]}; }

// The largest overlap of two enlarged circles (negative: the smallest gap).
double worstOverlap_m(std::span<const scene::SceneDynamicLandmark> sources, const LandmarkLayout& layout) {
    double worst_m = -std::numeric_limits<double>::infinity();
    const auto instances = layout.instances();
    for (std::size_t i = 0; i < sources.size(); ++i) {
        for (std::size_t j = i + 1; j < sources.size(); ++j) {
            const double distance_m =
                glm::length(drawnCentre(sources[j], instances[j]) - drawnCentre(sources[i], instances[i]));
            worst_m = std::max(worst_m, double(instances[i].radius_m) + instances[j].radius_m - distance_m);
        }
    }
    return worst_m;
}

// Ten landmarks 44-56 m apart with radius 20 (one 22): apart (with margin) at their own size, heavily overlapping at
// scale 3 (enlarged radius 60, so each needs about 122 m to its neighbours).
std::vector<scene::SceneDynamicLandmark> tenLandmarks() {
    std::vector<scene::SceneDynamicLandmark> result;
    const double jitter_m[10][2] = {{0, 0},  {3, -2}, {-3, 3}, {2, 2},  {-2, -3},
                                    {3, 3},  {-3, 0}, {0, -3}, {2, -2}, {-2, 2}};
    for (std::uint32_t k = 0; k < 10; ++k) {
        result.push_back(landmark(100 + k, 50.0 * (k % 5) + jitter_m[k][0], 50.0 * (k / 5) + jitter_m[k][1],
                                  k == 3 ? 22.0 : 20.0));
    }
    return result;
}

std::vector<scene::SceneDynamicLandmark> ring(std::size_t count, double ringRadius_m, double radius_m) {
    std::vector<scene::SceneDynamicLandmark> result;
    for (std::size_t k = 0; k < count; ++k) {
        const double angle_rad = 2.0 * std::numbers::pi * double(k) / double(count);
        result.push_back(landmark(std::uint32_t(k), ringRadius_m * std::cos(angle_rad),
                                  ringRadius_m * std::sin(angle_rad), radius_m));
    }
    return result;
}

// The eye straight above (x, y) at the distance `distance_m` from a point `fromCentre_m` off it.
glm::dvec3 eyeAbove(double x_m, double y_m, double distance_m, double fromCentre_m = 0.0) {
    return {x_m, y_m, std::sqrt(distance_m * distance_m - fromCentre_m * fromCentre_m)};
}

double angleDifference_deg(double a_rad, double b_rad) {
    double difference = std::remainder(a_rad - b_rad, 2.0 * std::numbers::pi);
    return std::abs(difference) * 180.0 / std::numbers::pi;
}

scene::SceneDynamicLandmark tower(std::uint32_t id, float x, float y, float height_m, float radius_m) {
    scene::SceneDynamicLandmark landmark{};
    landmark.featureId = id;
    landmark.centre_m[0] = x;
    landmark.centre_m[1] = y;
    landmark.height_m = height_m;
    landmark.radius_m = radius_m;
    return landmark;
}

TEST(LandmarkOnRay, TheNearestCylinderAsDrawnIsHit) {
    const std::vector<scene::SceneDynamicLandmark> table{tower(1, 0, 100, 50, 5), tower(2, 0, 200, 150, 5)};
    const glm::dvec3 eye(0.0, 0.0, 20.0);
    // Level: the near tower hides the far one; above the near one's top, the far one.
    EXPECT_EQ(landmarkOnRay(eye, {0.0, 1.0, 0.0}, table, {}), std::optional<std::size_t>(0));
    EXPECT_EQ(landmarkOnRay(eye, {0.0, 1.0, 0.4}, table, {}), std::optional<std::size_t>(1));  // z 60 at y 100
    EXPECT_EQ(landmarkOnRay(eye, {0.0, 1.0, 1.0}, table, {}), std::nullopt);                    // z 220 at y 200
    EXPECT_EQ(landmarkOnRay(eye, {0.0, -1.0, 0.0}, table, {}), std::nullopt) << "behind the eye";
    EXPECT_EQ(landmarkOnRay(eye, {0.06, 1.0, 0.0}, table, {}), std::nullopt) << "6 m beside the near one";
    // Through the top cap of the near one, looking down.
    EXPECT_EQ(landmarkOnRay({0.0, 98.0, 80.0}, {0.0, 0.0, -1.0}, table, {}), std::optional<std::size_t>(0));

    // Enlarged twice and moved 20 m east this frame: hit where it is drawn, not where it stands.
    std::vector<LandmarkInstance> instances(2);
    for (LandmarkInstance& instance : instances) instance.scale = 1.0f;
    instances[0] = {{20.0f, 0.0f}, 2.0f, 10.0f, {20.0f, 100.0f}, 1u, 100.0f};
    instances[1].radius_m = 5.0f;
    EXPECT_EQ(landmarkOnRay(eye, {0.0, 1.0, 0.0}, table, instances), std::optional<std::size_t>(1));
    EXPECT_EQ(landmarkOnRay(eye, {0.2, 1.0, 0.0}, table, instances), std::optional<std::size_t>(0));
    EXPECT_EQ(landmarkOnRay(eye, {0.2, 1.0, 0.75}, table, instances), std::optional<std::size_t>(0)) << "z 95 of 100";
}

TEST(LandmarkScale, IsExactlyOneOutsideTheInterval) {
    for (const double d_m : {0.0, 1.0, 50.0, 99.999, kStart_m}) EXPECT_EQ(landmarkScale(d_m, kStart_m, kEnd_m), 1.0);
    for (const double d_m : {kEnd_m, 900.001, 5000.0, 1e9}) EXPECT_EQ(landmarkScale(d_m, kStart_m, kEnd_m), 1.0);
}

TEST(LandmarkScale, IsContinuousAtBothEnds) {
    const double epsilon_m = 1e-7;
    EXPECT_NEAR(landmarkScale(kStart_m + epsilon_m, kStart_m, kEnd_m), 1.0, 1e-8);
    EXPECT_NEAR(landmarkScale(kEnd_m - epsilon_m, kStart_m, kEnd_m), 1.0, 1e-8);
    EXPECT_GT(landmarkScale(kStart_m + 1.0, kStart_m, kEnd_m), 1.0);
    EXPECT_GT(landmarkScale(kEnd_m - 1.0, kStart_m, kEnd_m), 1.0);
}

TEST(LandmarkScale, SlopeAtStartIsOneOverStart) {
    for (const double start_m : {100.0, 2500.0}) {
        const double end_m = 4.0 * start_m;
        const double h_m = start_m * 1e-6;
        // One-sided second-order difference: the function is 1 left of start.
        const double slope = (-3.0 * landmarkScale(start_m, start_m, end_m) +
                              4.0 * landmarkScale(start_m + h_m, start_m, end_m) -
                              landmarkScale(start_m + 2.0 * h_m, start_m, end_m)) /
                             (2.0 * h_m);
        EXPECT_NEAR(slope * start_m, 1.0, 1e-6) << start_m;
    }
}

TEST(LandmarkScale, DepictedSizeHeldJustPastStart) {
    // s(d) / d is constant to first order at d_start: its change over a small step is second order.
    const double depictedAtStart = landmarkScale(kStart_m, kStart_m, kEnd_m) / kStart_m;
    for (const double step_m : {0.1, 0.01}) {
        const double depicted = landmarkScale(kStart_m + step_m, kStart_m, kEnd_m) / (kStart_m + step_m);
        const double relativeChange = std::abs(depicted / depictedAtStart - 1.0);
        // Without the scale it would change by step / d_start (1e-3, 1e-4).
        EXPECT_LT(relativeChange, 2.0 * (step_m / kStart_m) * (step_m / kStart_m)) << step_m;
    }
}

TEST(LandmarkScale, PeaksInTheMiddle) {
    const double peak = landmarkScale(kMid_m, kStart_m, kEnd_m);
    EXPECT_NEAR(peak, 1.0 + (kEnd_m - kStart_m) / (4.0 * kStart_m), 1e-12);
    for (double d_m = kStart_m; d_m <= kEnd_m; d_m += 7.0) EXPECT_LE(landmarkScale(d_m, kStart_m, kEnd_m), peak);
    EXPECT_LT(landmarkScale(kMid_m - 50.0, kStart_m, kEnd_m), landmarkScale(kMid_m - 10.0, kStart_m, kEnd_m));
    EXPECT_LT(landmarkScale(kMid_m + 50.0, kStart_m, kEnd_m), landmarkScale(kMid_m + 10.0, kStart_m, kEnd_m));
}

TEST(LandmarkScale, DegenerateIntervalsGiveOne) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double infinity = std::numeric_limits<double>::infinity();
    EXPECT_EQ(landmarkScale(150.0, 200.0, 200.0), 1.0);
    EXPECT_EQ(landmarkScale(150.0, 200.0, 100.0), 1.0);
    EXPECT_EQ(landmarkScale(50.0, 0.0, 100.0), 1.0);
    EXPECT_EQ(landmarkScale(50.0, -10.0, 100.0), 1.0);
    EXPECT_EQ(landmarkScale(150.0, nan, 300.0), 1.0);
    EXPECT_EQ(landmarkScale(150.0, 100.0, infinity), 1.0);
    EXPECT_EQ(landmarkScale(nan, 100.0, 300.0), 1.0);
}

TEST(LandmarkLayout, ScalesFollowTheDistanceToTheBaseCentre) {
    const std::vector<scene::SceneDynamicLandmark> sources{landmark(7, 1000.0, 2000.0, 10.0)};
    LandmarkLayout layout(sources);
    const glm::dvec3 eye_m(1000.0 + 300.0, 2000.0 + 400.0, 0.0);  // 500 m away
    layout.settle(eye_m);
    ASSERT_EQ(layout.size(), 1u);
    const LandmarkInstance& instance = layout.instances()[0];
    EXPECT_EQ(instance.featureId, 7u);
    EXPECT_NEAR(instance.distance_m, 500.0, 1e-3);
    EXPECT_NEAR(instance.scale, landmarkScale(500.0, kStart_m, kEnd_m), 1e-6);
    EXPECT_NEAR(instance.radius_m, 10.0 * instance.scale, 1e-5);
    EXPECT_EQ(instance.offset_m[0], 0.0f);  // alone: nothing to avoid
    EXPECT_EQ(instance.clipCentre_m[0], 1000.0f);
    EXPECT_EQ(instance.clipCentre_m[1], 2000.0f);
}

TEST(LandmarkLayout, SettledTenLandmarksDoNotOverlap) {
    const std::vector<scene::SceneDynamicLandmark> sources = tenLandmarks();
    LandmarkLayout layout(sources);
    layout.settle(eyeAbove(100.0, 25.0, kEnd_m + 100.0));
    EXPECT_LT(worstOverlap_m(sources, layout), -LandmarkLayoutSettings{}.margin_m) << "apart at their own size";
    // From many eye positions, so the scales differ between landmarks and groups form and merge.
    int overlapping = 0;
    for (double x_m = -600.0; x_m <= 800.0; x_m += 50.0) {
        for (const double height_m : {50.0, 300.0, 500.0}) {
            const glm::dvec3 eye_m(x_m, 25.0 + 0.3 * x_m, height_m);
            layout.settle(eye_m);
            double worstBefore_m = -1.0;
            for (std::size_t i = 0; i < sources.size(); ++i) {
                for (std::size_t j = i + 1; j < sources.size(); ++j) {
                    const glm::dvec2 a(sources[i].centre_m[0], sources[i].centre_m[1]);
                    const glm::dvec2 b(sources[j].centre_m[0], sources[j].centre_m[1]);
                    worstBefore_m = std::max(worstBefore_m, double(layout.instances()[i].radius_m) +
                                                                layout.instances()[j].radius_m - glm::length(b - a));
                }
            }
            overlapping += worstBefore_m > 20.0 ? 1 : 0;
            EXPECT_LE(worstOverlap_m(sources, layout), 1e-6) << x_m << ", " << height_m;
        }
    }
    EXPECT_GT(overlapping, 30) << "the test must include heavy overlaps";
}

TEST(LandmarkLayout, RingKeepsItsAngles) {
    const std::vector<scene::SceneDynamicLandmark> sources = ring(6, 60.0, 20.0);
    LandmarkLayout layout(sources);
    // Straight above the ring's centre (all scales 3) and off to one side (scales differ).
    for (const glm::dvec3& eye_m : {eyeAbove(0.0, 0.0, kMid_m, 60.0), glm::dvec3(350.0, 120.0, 150.0)}) {
        layout.settle(eye_m);
        ASSERT_GT(layout.instances()[0].scale, 2.0f);
        EXPECT_LE(worstOverlap_m(sources, layout), 1e-6);
        for (std::size_t i = 0; i < sources.size(); ++i) {
            for (std::size_t j = 0; j < sources.size(); ++j) {
                if (i == j) continue;
                const glm::dvec2 before(sources[j].centre_m[0] - sources[i].centre_m[0],
                                        sources[j].centre_m[1] - sources[i].centre_m[1]);
                const glm::dvec2 after = drawnCentre(sources[j], layout.instances()[j]) -
                                         drawnCentre(sources[i], layout.instances()[i]);
                EXPECT_LT(angleDifference_deg(std::atan2(after.y, after.x), std::atan2(before.y, before.x)), 3.0)
                    << i << " to " << j;
            }
        }
        // The angular order around the ring is kept.
        for (std::size_t i = 0; i < sources.size(); ++i) {
            const glm::dvec2 p = drawnCentre(sources[i], layout.instances()[i]);
            const double expected_rad = 2.0 * std::numbers::pi * double(i) / 6.0;
            EXPECT_LT(angleDifference_deg(std::atan2(p.y, p.x), expected_rad), 3.0) << i;
        }
    }
}

TEST(LandmarkLayout, MovementPerFrameIsBoundedWhenTheEyeJumps) {
    const std::vector<scene::SceneDynamicLandmark> sources = tenLandmarks();
    const glm::dvec3 far_m = eyeAbove(100.0, 25.0, 2000.0);
    const glm::dvec3 near_m = eyeAbove(100.0, 25.0, kMid_m);

    LandmarkLayout reference(sources);
    reference.settle(near_m);
    double jump_m = 0.0;
    for (const LandmarkInstance& instance : reference.instances()) jump_m = std::max(jump_m, glm::length(offset(instance)));
    ASSERT_GT(jump_m, 50.0) << "the jump must need a large displacement";

    LandmarkLayout layout(sources);
    layout.settle(far_m);
    // A critically damped spring with w = 1 / 0.25 s moves at most w / e of a step per second.
    const double bound_m = jump_m * (kFrame_s / 0.25) / std::numbers::e * 1.1;
    for (int cycle = 0; cycle < 3; ++cycle) {  // near, far, near: jumps both ways, also mid-motion
        for (int frame = 0; frame < 40; ++frame) {
            std::vector<glm::dvec2> before;
            for (const LandmarkInstance& instance : layout.instances()) before.push_back(offset(instance));
            layout.update(cycle % 2 == 0 ? near_m : far_m, kFrame_s);
            for (std::size_t i = 0; i < sources.size(); ++i) {
                EXPECT_LE(glm::length(offset(layout.instances()[i]) - before[i]), bound_m)
                    << "cycle " << cycle << " frame " << frame << " landmark " << i;
            }
        }
    }
    // And it does get there.
    for (int frame = 0; frame < 300; ++frame) layout.update(near_m, kFrame_s);
    for (std::size_t i = 0; i < sources.size(); ++i) {
        EXPECT_LT(glm::length(offset(layout.instances()[i]) - offset(reference.instances()[i])), 0.05) << i;
    }
    EXPECT_LE(worstOverlap_m(sources, layout), 1e-6);
}

TEST(LandmarkLayout, MotionDoesNotDependOnTheFrameRate) {
    const std::vector<scene::SceneDynamicLandmark> sources = ring(6, 60.0, 20.0);
    const glm::dvec3 near_m = eyeAbove(0.0, 0.0, kMid_m, 60.0);
    LandmarkLayout slow(sources);
    LandmarkLayout fast(sources);
    slow.settle(glm::dvec3(0.0, 0.0, 5000.0));
    fast.settle(glm::dvec3(0.0, 0.0, 5000.0));
    for (int frame = 0; frame < 6; ++frame) slow.update(near_m, 1.0 / 24.0);    // 0.25 s
    for (int frame = 0; frame < 36; ++frame) fast.update(near_m, 1.0 / 144.0);  // 0.25 s
    const double full_m = glm::length(glm::dvec2(slow.targetOffsets()[0]));
    ASSERT_GT(full_m, 10.0);
    for (std::size_t i = 0; i < sources.size(); ++i) {
        const double moved_m = glm::length(offset(slow.instances()[i]));
        EXPECT_GT(moved_m, 0.1 * full_m) << "mid-motion, not at rest";
        EXPECT_LT(moved_m, 0.9 * full_m) << "mid-motion, not at rest";
        EXPECT_LT(glm::length(offset(slow.instances()[i]) - offset(fast.instances()[i])), 1e-3) << i;
    }
}

// Two pairs in a column: separate groups, each expanded along the column into the other, so the
// pairwise step (and its warm-started correction) has to separate them.
std::vector<scene::SceneDynamicLandmark> twoGroups() {
    return {landmark(1, 0.0, 0.0, 20.0), landmark(2, 0.0, 45.0, 20.0), landmark(3, 0.0, 170.0, 20.0),
            landmark(4, 0.0, 215.0, 20.0)};
}

TEST(LandmarkLayout, OffsetsRelaxWhenNoLongerNeeded) {
    for (const std::vector<scene::SceneDynamicLandmark>& sources : {tenLandmarks(), twoGroups()}) {
        const glm::dvec2 centre_m(sources[0].centre_m[0], sources[0].centre_m[1]);
        LandmarkLayout layout(sources);
        const glm::dvec3 near_m = eyeAbove(centre_m.x, centre_m.y, kMid_m);
        for (int frame = 0; frame < 5 * 60; ++frame) layout.update(near_m, kFrame_s);
        ASSERT_GT(glm::length(offset(layout.instances()[0])), 10.0);
        EXPECT_LE(worstOverlap_m(sources, layout), 1e-3);
        const glm::dvec3 beyond_m = eyeAbove(centre_m.x, centre_m.y, kEnd_m + 400.0);
        for (int frame = 0; frame < 5 * 60; ++frame) layout.update(beyond_m, kFrame_s);
        for (std::size_t i = 0; i < sources.size(); ++i) {
            const LandmarkInstance& instance = layout.instances()[i];
            EXPECT_EQ(instance.scale, 1.0f);
            EXPECT_LT(glm::length(offset(instance)), 1e-3) << i;
            EXPECT_LT(glm::length(layout.targetOffsets()[i]), 1e-3) << i;
        }
        EXPECT_LT(worstOverlap_m(sources, layout), 0.0);
    }
}

TEST(LandmarkLayout, CoincidentCentresArePushedApartDeterministically) {
    std::vector<scene::SceneDynamicLandmark> sources{landmark(1, 10.0, 20.0, 15.0), landmark(2, 10.0, 20.0, 15.0),
                                              landmark(3, 10.0, 20.0, 5.0)};
    LandmarkLayout first(sources);
    LandmarkLayout second(sources);
    for (const glm::dvec3& eye_m : {glm::dvec3(10.0, 20.0, 50.0), eyeAbove(10.0, 20.0, kMid_m)}) {
        first.settle(eye_m);
        second.settle(eye_m);
        EXPECT_LE(worstOverlap_m(sources, first), 1e-6);
        for (std::size_t i = 0; i < sources.size(); ++i) {
            const LandmarkInstance& a = first.instances()[i];
            EXPECT_TRUE(std::isfinite(a.offset_m[0]) && std::isfinite(a.offset_m[1]));
            EXPECT_EQ(std::memcmp(&a, &second.instances()[i], sizeof(LandmarkInstance)), 0) << i;
        }
    }
    // Updating frame by frame from coincident, still-unseparated offsets stays finite and separates them.
    LandmarkLayout layout(sources);
    for (int frame = 0; frame < 600; ++frame) layout.update(eyeAbove(10.0, 20.0, kMid_m), kFrame_s);
    for (const LandmarkInstance& instance : layout.instances()) {
        EXPECT_TRUE(std::isfinite(instance.offset_m[0]) && std::isfinite(instance.offset_m[1]));
    }
    EXPECT_LE(worstOverlap_m(sources, layout), 1e-6);
}

TEST(LandmarkLayout, InvalidInputLeavesTheLayoutUnchanged) {
    const std::vector<scene::SceneDynamicLandmark> sources = tenLandmarks();
    LandmarkLayout layout(sources);
    layout.settle(eyeAbove(100.0, 25.0, kMid_m));
    const std::vector<LandmarkInstance> before(layout.instances().begin(), layout.instances().end());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    layout.update(glm::dvec3(nan, 0.0, 0.0), kFrame_s);
    layout.update(eyeAbove(100.0, 25.0, kMid_m), nan);
    layout.update(eyeAbove(100.0, 25.0, kMid_m), 0.0);
    for (std::size_t i = 0; i < sources.size(); ++i) {
        EXPECT_EQ(std::memcmp(&before[i], &layout.instances()[i], sizeof(LandmarkInstance)), 0) << i;
    }
    LandmarkLayout empty(std::span<const scene::SceneDynamicLandmark>{});
    empty.update(glm::dvec3(0.0), kFrame_s);
    EXPECT_EQ(empty.size(), 0u);
}

}  // namespace
}  // namespace cw::render
