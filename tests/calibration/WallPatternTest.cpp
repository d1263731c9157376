#include <cw/calibration/WallPattern.h>

#include <map>
#include <set>

#include <gtest/gtest.h>

#include <cw/tracking/AprilTagDetector.h>

#include "ThrownError.h"

namespace cw::calibration {
namespace {

ScreenToCalibrate screenOfSize(const std::string& name, int width_px, int height_px) {
    ScreenToCalibrate screen;
    screen.name = name;
    screen.width_px = width_px;
    screen.height_px = height_px;
    return screen;
}

TEST(WallPattern, FillsEachScreenWithAMarginAndWholePixelCells) {
    const std::vector<ScreenToCalibrate> screens = {screenOfSize("left", 1280, 1024), screenOfSize("front", 1280, 1024),
                                                    screenOfSize("right", 1920, 1080)};
    const std::vector<ScreenPattern> patterns = planWallPatterns(screens);
    ASSERT_EQ(patterns.size(), 3u);
    for (const ScreenPattern& pattern : patterns) {
        SCOPED_TRACE(pattern.screenName);
        EXPECT_GE(pattern.cell_px, kMinPatternCell_px);
        EXPECT_DOUBLE_EQ(pattern.board.size, 8.0 * pattern.cell_px);  // the tag edge is 8 cells
        // About an eighth of the smaller side, and the board stays at least 2 cells off each edge.
        EXPECT_NEAR(pattern.board.size, std::min(pattern.width_px, pattern.height_px) / 8.0, pattern.board.size * 0.2);
        double maxX = 0.0, maxY = 0.0, minX = 1e9, minY = 1e9;
        for (const PatternCorner& corner : patternCorners(pattern)) {
            minX = std::min(minX, corner.p_px.x), maxX = std::max(maxX, corner.p_px.x);
            minY = std::min(minY, corner.p_px.y), maxY = std::max(maxY, corner.p_px.y);
        }
        EXPECT_GE(minX, 2.0 * pattern.cell_px);
        EXPECT_GE(minY, 2.0 * pattern.cell_px);
        EXPECT_LE(maxX, pattern.width_px - 2.0 * pattern.cell_px);
        EXPECT_LE(maxY, pattern.height_px - 2.0 * pattern.cell_px);
        // Filling: less than one tag pitch plus the margins is left over either way.
        EXPECT_GT(maxX - minX, pattern.width_px - 12.0 * pattern.cell_px - 4.0 * pattern.cell_px);
        EXPECT_GT(maxY - minY, pattern.height_px - 12.0 * pattern.cell_px - 4.0 * pattern.cell_px);
    }
    // 1280x1024: 16 px cells, 128 px tags, 5 rows of 6.
    EXPECT_EQ(patterns[0].cell_px, 16);
    EXPECT_EQ(patterns[0].board.rows, 5);
    EXPECT_EQ(patterns[0].board.cols, 6);
}

TEST(WallPattern, IdRangesRunOnOverTheScreensInWallOrder) {
    const std::vector<ScreenToCalibrate> screens = {screenOfSize("a", 1280, 1024), screenOfSize("b", 800, 600),
                                                    screenOfSize("c", 1280, 1024)};
    int expectedFirst = 0;
    std::set<int> ids;
    for (const ScreenPattern& pattern : planWallPatterns(screens)) {
        EXPECT_EQ(pattern.board.firstId, expectedFirst);
        for (const PatternCorner& corner : patternCorners(pattern)) ids.insert(corner.id);
        expectedFirst += pattern.board.tagCount();
    }
    EXPECT_EQ(static_cast<int>(ids.size()), expectedFirst);
    EXPECT_EQ(*ids.rbegin(), expectedFirst - 1);
}

TEST(WallPattern, TooManyTagsForTag36h11IsAnError) {
    std::vector<ScreenToCalibrate> screens;
    for (int i = 0; i < 12; ++i) screens.push_back(screenOfSize("s" + std::to_string(i), 1920, 1080));  // 50 tags each
    const std::string error = test::thrownMessage([&] { planWallPatterns(screens); });
    EXPECT_NE(error.find("587"), std::string::npos) << error;
    EXPECT_NE(error.find("screen 's11'"), std::string::npos) << error;
}

TEST(WallPattern, TooSmallOrEmptyViewportIsAnError) {
    const std::vector<ScreenToCalibrate> tiny = {screenOfSize("tiny", 120, 100)};
    const std::string tooSmall = test::thrownMessage([&] { planWallPatterns(tiny); });
    EXPECT_NE(tooSmall.find("screen 'tiny': the 120x100 px viewport is too small"), std::string::npos) << tooSmall;
    const std::vector<ScreenToCalibrate> empty = {screenOfSize("empty", 0, 100)};
    const std::string noPixels = test::thrownMessage([&] { planWallPatterns(empty); });
    EXPECT_NE(noPixels.find("screen 'empty'"), std::string::npos) << noPixels;
}

TEST(WallPattern, RenderedPatternIsDetectedAtItsPixelCorners) {
    const std::vector<ScreenToCalibrate> screens = {screenOfSize("first", 640, 512), screenOfSize("second", 800, 600)};
    tracking::AprilTagDetector detector({.threads = 1, .quadDecimate = 1.0f, .borderCells = 1});
    for (const ScreenPattern& pattern : planWallPatterns(screens)) {
        SCOPED_TRACE(pattern.screenName);
        const GrayImage image = renderPattern(pattern);
        ASSERT_EQ(image.width_px, pattern.width_px);
        ASSERT_EQ(image.height_px, pattern.height_px);
        ASSERT_EQ(image.pixels.size(), static_cast<std::size_t>(image.width_px * image.height_px));
        std::map<std::pair<int, int>, glm::dvec2> expected;
        for (const PatternCorner& corner : patternCorners(pattern)) expected[{corner.id, corner.corner}] = corner.p_px;
        const auto detections = detector.detect({image.width_px, image.height_px, image.width_px, image.pixels.data()});
        EXPECT_EQ(static_cast<int>(detections.size()), pattern.board.tagCount());
        double worst = 0.0;
        for (const tracking::AprilTagDetection& tag : detections) {
            EXPECT_GE(tag.id, pattern.board.firstId);
            EXPECT_LT(tag.id, pattern.board.firstId + pattern.board.tagCount());
            EXPECT_EQ(tag.hamming, 0);
            for (int c = 0; c < 4; ++c) {
                // The detector puts pixel centres at integers, the pattern frame pixel edges.
                const glm::dvec2 edge = tag.corners_px[c] + glm::dvec2(0.5);
                worst = std::max(worst, glm::length(edge - expected.at({tag.id, c})));
            }
        }
        EXPECT_LT(worst, 0.5);
    }
}

}  // namespace
}  // namespace cw::calibration
