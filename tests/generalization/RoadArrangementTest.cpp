#include "ClipperConvert.h"
#include "core/RoadArrangement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::generalization::core {
namespace {

constexpr double kTolerance_m2 = 1e-3;

// Four horizontal and four vertical streets at 0, 100, 200, 300 m: nine 100 m square cells.
std::vector<Segment2> streetGrid() {
    std::vector<Segment2> segments;
    for (int i = 0; i <= 3; ++i) {
        const double at = 100.0 * i;
        segments.push_back({{0.0, at}, {300.0, at}});
        segments.push_back({{at, 0.0}, {at, 300.0}});
    }
    return segments;
}

const Box2 kFrame{{-50.0, -50.0}, {350.0, 350.0}};

std::vector<double> sortedAreas(const RoadArrangement& arrangement) {
    std::vector<double> areas;
    for (const Polygon& cell : arrangement.cells()) areas.push_back(area_m2(cell));
    std::sort(areas.begin(), areas.end());
    return areas;
}

int cellContaining(const RoadArrangement& arrangement, Point2 inside) {
    for (std::size_t c = 0; c < arrangement.cells().size(); ++c)
        if (containsStrictly(arrangement.cells()[c], inside)) return static_cast<int>(c);
    return -1;
}

TEST(RoadArrangement, StreetGridGivesNineSquaresAndTheFrameRing) {
    const RoadArrangement arrangement = RoadArrangement::build(streetGrid(), kFrame);
    const std::vector<double> areas = sortedAreas(arrangement);
    ASSERT_EQ(areas.size(), 10u);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(areas[i], 10000.0, kTolerance_m2);
    EXPECT_NEAR(areas[9], 400.0 * 400.0 - 300.0 * 300.0, kTolerance_m2);  // the frame minus the grid
    for (const Polygon& cell : arrangement.cells()) {
        EXPECT_GT(signedArea_m2(cell.outer), 0.0) << "outer rings run counter-clockwise";
        const bool ring = area_m2(cell) > 20000.0;
        EXPECT_EQ(cell.holes.size(), ring ? 1u : 0u);
        if (!ring) {
            EXPECT_EQ(cell.outer.size(), 4u);
        }
    }
}

TEST(RoadArrangement, DanglingRoadLeavesNoSpikeInItsCell) {
    std::vector<Segment2> segments = streetGrid();
    segments.push_back({{150.0, 100.0}, {150.0, 160.0}});  // dead end into the centre cell
    segments.push_back({{150.0, 160.0}, {170.0, 170.0}});
    const RoadArrangement arrangement = RoadArrangement::build(segments, kFrame);
    ASSERT_EQ(arrangement.cells().size(), 10u);
    const int centre = cellContaining(arrangement, {120.0, 120.0});
    ASSERT_GE(centre, 0);
    const Polygon& cell = arrangement.cells()[static_cast<std::size_t>(centre)];
    EXPECT_NEAR(area_m2(cell), 10000.0, kTolerance_m2);
    EXPECT_TRUE(cell.holes.empty());
    for (const Point2& vertex : cell.outer) EXPECT_FALSE(vertex.x == 150.0 && vertex.y > 100.0) << "spike vertex left";
}

TEST(RoadArrangement, DetachedRoadLoopBecomesAHoleAndACell) {
    std::vector<Segment2> segments = streetGrid();
    const Point2 square[4] = {{120.0, 120.0}, {180.0, 120.0}, {180.0, 180.0}, {120.0, 180.0}};
    for (int i = 0; i < 4; ++i) segments.push_back({square[i], square[(i + 1) % 4]});
    const RoadArrangement arrangement = RoadArrangement::build(segments, kFrame);
    ASSERT_EQ(arrangement.cells().size(), 11u);
    const int around = cellContaining(arrangement, {110.0, 110.0});
    const int inside = cellContaining(arrangement, {150.0, 150.0});
    ASSERT_GE(around, 0);
    ASSERT_GE(inside, 0);
    EXPECT_NE(around, inside);
    EXPECT_NEAR(area_m2(arrangement.cells()[static_cast<std::size_t>(around)]), 10000.0 - 3600.0, kTolerance_m2);
    EXPECT_EQ(arrangement.cells()[static_cast<std::size_t>(around)].holes.size(), 1u);
    EXPECT_NEAR(area_m2(arrangement.cells()[static_cast<std::size_t>(inside)]), 3600.0, kTolerance_m2);
}

TEST(RoadArrangement, LocatesPointsInFacesOnEdgesAndOnVertices) {
    const RoadArrangement arrangement = RoadArrangement::build(streetGrid(), kFrame);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<Point2> points = {{50.0, 50.0},  {250.0, 150.0}, {150.0, 100.0}, {100.0, 100.0},
                                        {-20.0, -20.0}, {1000.0, 0.0}, {nan, 1.0},     {50.0, 50.0}};
    const std::vector<int> cells = arrangement.locate(points);
    ASSERT_EQ(cells.size(), points.size());
    EXPECT_EQ(cells[0], cellContaining(arrangement, {50.0, 50.0}));
    EXPECT_EQ(cells[1], cellContaining(arrangement, {250.0, 150.0}));
    // On the street between two cells: one of them.
    EXPECT_TRUE(cells[2] == cellContaining(arrangement, {150.0, 90.0}) || cells[2] == cellContaining(arrangement, {150.0, 110.0}));
    // On a junction: one of the four cells around it.
    const std::vector<int> around = {cellContaining(arrangement, {90.0, 90.0}), cellContaining(arrangement, {110.0, 90.0}),
                                     cellContaining(arrangement, {90.0, 110.0}), cellContaining(arrangement, {110.0, 110.0})};
    EXPECT_NE(std::find(around.begin(), around.end(), cells[3]), around.end());
    EXPECT_EQ(cells[4], cellContaining(arrangement, {-20.0, -20.0}));
    EXPECT_EQ(cells[5], -1) << "outside the frame";
    EXPECT_EQ(cells[6], -1) << "non-finite";
    EXPECT_EQ(cells[7], cells[0]) << "repeated points locate alike";
}

TEST(RoadArrangement, NoRoadsGiveTheFrameAsTheOnlyCell) {
    const RoadArrangement arrangement = RoadArrangement::build({}, kFrame);
    ASSERT_EQ(arrangement.cells().size(), 1u);
    EXPECT_NEAR(area_m2(arrangement.cells()[0]), 400.0 * 400.0, kTolerance_m2);
    EXPECT_EQ(arrangement.locate({{0.0, 0.0}})[0], 0);
}

TEST(RoadArrangement, CrossingAndOverlappingRoadsAreSplitExactly) {
    // Two diagonals crossing at a computed point, and a street drawn twice (overlapping curves).
    const std::vector<Segment2> segments = {{{0.0, 0.0}, {100.0, 100.0}}, {{0.0, 100.0}, {100.0, 0.0}},
                                            {{0.0, 0.0}, {100.0, 0.0}},   {{20.0, 0.0}, {60.0, 0.0}}};
    const RoadArrangement arrangement = RoadArrangement::build(segments, {{0.0, 0.0}, {100.0, 100.0}});
    const std::vector<double> areas = sortedAreas(arrangement);
    ASSERT_EQ(areas.size(), 4u);
    for (double area : areas) EXPECT_NEAR(area, 2500.0, kTolerance_m2);
}

}  // namespace
}  // namespace cw::generalization::core
