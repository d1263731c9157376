// Comfort stereo's arithmetic without GL: the budget's parser, the eye separation a budget allows,
// the span of a depth image, the easing (never a step over kComfortMaxStep), and the converged
// views whose projections put zero parallax at the focus.

#include <cw/render/ComfortStereo.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "ThrownError.h"

namespace cw::render {
namespace {

using cw::test::thrownMessage;

constexpr double kDesktopWidthPerDistance = kDesktopScreenWidth_m / kDesktopViewDistance_m;

TEST(DisparityBudget, ParsesPercentOfTheImageWidth) {
    EXPECT_EQ(parseDisparityBudget("-1,2"), (DisparityBudget{-0.01, 0.02}));
    EXPECT_EQ(parseDisparityBudget("0,0.5"), (DisparityBudget{0.0, 0.005}));
    EXPECT_EQ(thrownMessage([] { parseDisparityBudget("2"); }),
              "disparity budget '2': expected MIN,MAX in percent of the eye's image width, e.g. -1,2");
    for (const char* bad : {"1,2", "-1,-0.5", "-20,2", "-1,11", "0,0", "nan,1"})
        EXPECT_EQ(thrownMessage([&] { parseDisparityBudget(bad); }),
                  std::string("disparity budget '") + bad + "': expected -10 <= MIN <= 0 <= MAX <= 10 (percent) with MIN < MAX")
            << bad;
}

TEST(ComfortStereo, TheEyeSeparationKeepsTheNearestAndTheFarthestWithinTheBudget) {
    const DisparityBudget budget;
    const double w = kDesktopWidthPerDistance;
    const double infinity = std::numeric_limits<double>::infinity();
    for (const double focus : {3.0, 80.0, 2500.0}) {
        for (const double nearShare : {0.05, 0.5, 0.9, 1.0}) {
            for (const double farShare : {1.0, 1.2, 3.0, infinity}) {
                const double nearest = focus * nearShare, farthest = focus * farShare;
                const double e = comfortEyeSeparation(budget, focus, nearest, farthest, w);
                EXPECT_GT(e, 0.0);
                EXPECT_EQ(comfortDisparity(e, focus, w, focus), 0.0) << "zero parallax at the focus";
                const double atNearest = comfortDisparity(e, focus, w, nearest);
                const double atFarthest = comfortDisparity(e, focus, w, farthest);
                const double atInfinity = comfortDisparity(e, focus, w, infinity);
                EXPECT_GE(atNearest, kComfortMargin * budget.crossed * (1.0 + 1e-12)) << focus << " " << nearest << " " << farthest;
                EXPECT_LE(atFarthest, kComfortMargin * budget.uncrossed * (1.0 + 1e-12)) << focus << " " << nearest << " " << farthest;
                // One of the limits binds: no depth is given away.
                EXPECT_NEAR(std::max({atNearest / budget.crossed, atFarthest / budget.uncrossed,
                                      atInfinity / (kComfortMaxInfinityShare * budget.uncrossed)}),
                            kComfortMargin, 1e-12);
            }
        }
    }
    // The separation grows with the focus: a city 1.5 km away gets its depth too.
    EXPECT_NEAR(comfortEyeSeparation(budget, 1500.0, 750.0, infinity, w) / comfortEyeSeparation(budget, 15.0, 7.5, infinity, w), 100.0,
                1e-9);
}

DepthImage depthOf(int width, int height, double near_m, const std::function<double(int, int)>& distance) {
    DepthImage image;
    image.width_px = width;
    image.height_px = height;
    image.near_m = near_m;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double d = distance(x, y);
            image.depth.push_back(std::isinf(d) ? 0.0f : static_cast<float>(near_m / d));
        }
    return image;
}

TEST(ComfortStereo, TheSpanIsTheCentresMedianAndTheExtremesOfTheGeometry) {
    // The ground rising toward the horizon at the top, sky above row 24, a pole at the left edge.
    const auto street = [](int x, int y) {
        if (y >= 24) return std::numeric_limits<double>::infinity();
        if (x == 0) return 2.0;
        return 10.0 + 10.0 * y;
    };
    const std::optional<DepthSpan> span = measureDepthSpan(depthOf(30, 30, 0.05, street));
    ASSERT_TRUE(span);
    EXPECT_NEAR(span->focus, 10.0 + 10.0 * 14.0, 1e-3);  // rows 10..19 of the central third: the median
    EXPECT_NEAR(span->nearest, 2.0, 1e-5);
    EXPECT_NEAR(span->farthest, 240.0, 1e-3);
    // Sky in the centre (looking over a horizon): the median of all the geometry instead.
    const std::optional<DepthSpan> overHorizon =
        measureDepthSpan(depthOf(30, 30, 0.05, [](int, int y) { return y < 6 ? 100.0 + y : std::numeric_limits<double>::infinity(); }));
    ASSERT_TRUE(overHorizon);
    EXPECT_NEAR(overHorizon->focus, 102.0, 1e-3);  // the upper median of 180 pixels
    EXPECT_FALSE(measureDepthSpan(depthOf(8, 8, 0.05, [](int, int) { return std::numeric_limits<double>::infinity(); })));
    EXPECT_FALSE(measureDepthSpan(DepthImage{}));
    EXPECT_NEAR(scaledSpan(*span, 0.01).focus, 15000.0, 0.1);
}

TEST(ComfortStereo, TheFirstSpanIsTakenAsItIsThenEveryStepIsEased) {
    const DisparityBudget budget;
    ComfortStereo comfort(budget, kDesktopWidthPerDistance);
    comfort.guess(50.0, 10.0);
    EXPECT_EQ(comfort.rig().focus, 50.0);
    EXPECT_FALSE(comfort.measured());
    comfort.update(std::nullopt, 1.0 / 30.0);
    EXPECT_EQ(comfort.rig().focus, 50.0) << "no span: the rig holds";
    comfort.update(DepthSpan{8.0, 2.0, 300.0}, 1.0 / 30.0);
    EXPECT_TRUE(comfort.measured());
    EXPECT_EQ(comfort.rig().focus, 8.0);
    EXPECT_EQ(comfort.rig().eyeSeparation, comfortEyeSeparation(budget, 8.0, 2.0, 300.0, kDesktopWidthPerDistance));
    comfort.guess(1000.0, 900.0);
    EXPECT_EQ(comfort.rig().focus, 8.0) << "a guess after a measurement is ignored";

    // A teleport from the street to 2 km in one frame (the rig's small separation stays within the
    // budget there: eased at 4 % a frame), back (too much depth: caught up, eased at 50 % a frame
    // at most), and a pole passing right by the eye (eased at 4 % again).
    const std::vector<std::pair<DepthSpan, double>> spans = {{{2000.0, 1500.0, 9000.0}, kComfortMaxStep},
                                                             {{8.0, 2.0, 300.0}, kComfortCatchUpStep},
                                                             {{8.0, 0.3, 300.0}, kComfortMaxStep}};
    ComfortRig last = comfort.rig();
    for (const auto& [span, maxStep] : spans) {
        double worstStep = 0.0;
        for (int frame = 0; frame < 600; ++frame) {
            comfort.update(span, 1.0 / 30.0);
            const ComfortRig& rig = comfort.rig();
            worstStep = std::max({worstStep, std::abs(std::log(rig.eyeSeparation / last.eyeSeparation)),
                                  std::abs(std::log(rig.focus / last.focus))});
            last = rig;
        }
        EXPECT_NEAR(last.focus, span.focus, 1e-6 * span.focus) << "settled on the span";
        const double wanted = comfortEyeSeparation(budget, span.focus, span.nearest, span.farthest, kDesktopWidthPerDistance);
        EXPECT_NEAR(last.eyeSeparation, wanted, 1e-6 * wanted);
        EXPECT_LE(worstStep, std::log(maxStep) + 1e-12) << span.focus << " " << span.nearest;
        EXPECT_GT(worstStep, std::log(maxStep) - 1e-6) << "big enough a change to be limited: " << span.focus << " " << span.nearest;
    }
    comfort.reset();
    comfort.update(DepthSpan{400.0, 100.0, 900.0}, 0.0);
    EXPECT_EQ(comfort.rig().focus, 400.0) << "after a reset the next span is taken as it is";
}

TEST(ComfortStereo, AViewThatLeftTheRigFarBehindIsCaughtUpFasterButStillEased) {
    // Settled over the city from 2 km, then walking height (a second's drop in walk mode): the
    // physical limit of 4 % a frame would show 1,000 times the separation for 176 frames.
    const DisparityBudget budget;
    ComfortStereo comfort(budget, kDesktopWidthPerDistance);
    comfort.update(DepthSpan{2000.0, 1500.0, 3000.0}, 0.0);
    const DepthSpan street{6.0, 2.5, 400.0};
    ComfortRig last = comfort.rig();
    double worstStep = 0.0;
    int frames = 0;
    for (; frames < 200; ++frames) {
        comfort.update(street, 1.0 / 30.0);
        worstStep = std::max(worstStep, std::abs(std::log(comfort.rig().eyeSeparation / last.eyeSeparation)));
        last = comfort.rig();
        if (comfortDisparity(last.eyeSeparation, last.focus, kDesktopWidthPerDistance, street.nearest) >= 2.0 * budget.crossed) break;
    }
    EXPECT_LT(frames, 30) << "back within twice the budget in under a second";
    EXPECT_GT(worstStep, std::log(kComfortMaxStep) + 1e-3);
    EXPECT_LE(worstStep, std::log(kComfortCatchUpStep) + 1e-12) << "eased, not jumped";
}

/// Where `point_wall` lands in `view`'s image, in fractions of its width from the left edge.
double imageX(const EyeView& view, const glm::dvec3& point_wall) {
    const glm::dvec4 clip = reversedZProjection(view.frustum) * view.T_eye_wall * glm::dvec4(point_wall, 1.0);
    return 0.5 * (clip.x / clip.w + 1.0);
}

TEST(ComfortStereo, ConvergedViewsHaveZeroParallaxAtTheFocusAndTheScreensFieldOfView) {
    const Screen screen = desktopScreen(1280, 720);
    const HeadPose head = desktopHead();
    const double e = 2.5, focus = 60.0;
    const std::vector<EyeView> views = convergedStereoViews(screen, head, e, focus, StereoMode::SideBySide, 0.05, 5e4);
    ASSERT_EQ(views.size(), 2u);
    const glm::dvec3 forward(0.0, 0.0, -1.0);
    for (const double z : {6.0, 60.0, 600.0, 1e7}) {
        const glm::dvec3 point = head.position_wall_m + z * forward + glm::dvec3(3.0, -1.0, 0.0) * (z / 60.0);
        const double disparity = imageX(views[1], point) - imageX(views[0], point);
        EXPECT_NEAR(disparity, comfortDisparity(e, focus, kDesktopWidthPerDistance, z), 1e-9) << z;
    }
    // The head's own view sees what the physical screen shows.
    const std::vector<EyeView> mono = convergedStereoViews(screen, head, e, focus, StereoMode::Mono, 0.05, 5e4);
    const std::vector<EyeView> physical = stereoViews(screen, head, 0.064, StereoMode::Mono, 0.05, 5e4);
    const glm::dvec3 corner = head.position_wall_m + 100.0 * (screen.pb_m - head.position_wall_m);
    EXPECT_NEAR(imageX(mono[0], corner), imageX(physical[0], corner), 1e-12);
    EXPECT_NEAR(imageX(mono[0], corner), 1.0, 1e-12);
}

}  // namespace
}  // namespace cw::render
