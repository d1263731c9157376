#include "core/hierarchy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace cw::generalization::core {
namespace {

struct Fixture {
    std::vector<Building> buildings;
    std::vector<Point2> centres;
    std::vector<double> heights;  // the salience scores: the paper's criterion
    std::vector<std::uint32_t> all() const {
        std::vector<std::uint32_t> indices(buildings.size());
        std::iota(indices.begin(), indices.end(), 0u);
        return indices;
    }
    void add(Point2 centre, double height_m) {
        Building building;
        building.height_m = height_m;
        buildings.push_back(building);
        centres.push_back(centre);
        heights.push_back(height_m);
    }
};

using Levels = std::vector<std::vector<std::uint32_t>>;
using Edges = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// Six landmarks on a line (a collinear Delaunay "triangulation" is a chain) with known votes:
// heights 1 5 2 3 6 4 -> each votes the tallest of itself and its chain neighbours.
Fixture chain() {
    Fixture fixture;
    const double heights[] = {1, 5, 2, 3, 6, 4};
    for (int i = 0; i < 6; ++i) fixture.add({10.0 * i, 0.0}, heights[i]);
    return fixture;
}

TEST(Hierarchy, ChainVotesForTheTallestNeighbour) {
    const Fixture fixture = chain();
    const LandmarkHierarchy hierarchy =
        buildLandmarkHierarchy(fixture.all(), fixture.centres, strictSalience(fixture.heights));
    EXPECT_EQ(hierarchy.levels, (Levels{{0, 1, 2, 3, 4, 5}, {1, 4}, {4}}));
    ASSERT_EQ(hierarchy.edges.size(), 3u);
    EXPECT_EQ(hierarchy.edges[0], (Edges{{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}}));
    EXPECT_EQ(hierarchy.edges[1], (Edges{{0, 1}}));
    EXPECT_TRUE(hierarchy.edges[2].empty());
}

TEST(Hierarchy, CustomComparatorChangesTheVote) {
    const Fixture fixture = chain();
    // Shorter is more salient: every vertex votes the shortest of its neighbourhood.
    std::vector<double> shorterWins;
    for (double height_m : fixture.heights) shorterWins.push_back(-height_m);
    const LandmarkHierarchy hierarchy =
        buildLandmarkHierarchy(fixture.all(), fixture.centres, strictSalience(shorterWins));
    ASSERT_GE(hierarchy.levels.size(), 2u);
    EXPECT_EQ(hierarchy.levels[1], (std::vector<std::uint32_t>{0, 2, 3, 5}));
    EXPECT_EQ(hierarchy.levels.back(), std::vector<std::uint32_t>{0});
}

TEST(Hierarchy, TiesAreBrokenByBuildingIndex) {
    Fixture fixture;
    for (int i = 0; i < 3; ++i) fixture.add({10.0 * i, 0.0}, 7.0);
    const LandmarkHierarchy hierarchy =
        buildLandmarkHierarchy(fixture.all(), fixture.centres, strictSalience(fixture.heights));
    EXPECT_EQ(hierarchy.levels, (Levels{{0, 1, 2}, {1, 2}, {2}}));
}

TEST(Hierarchy, EveryLevelStrictlyShrinksAndIsNested) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> coordinate(0.0, 1000.0);
    std::uniform_int_distribution<int> height(0, 3);  // many ties
    Fixture fixture;
    for (int i = 0; i < 300; ++i) fixture.add({coordinate(random), coordinate(random)}, height(random));
    const LandmarkHierarchy hierarchy =
        buildLandmarkHierarchy(fixture.all(), fixture.centres, strictSalience(fixture.heights));
    ASSERT_GE(hierarchy.levels.size(), 3u);
    EXPECT_EQ(hierarchy.levels.back().size(), 1u);
    for (std::size_t level = 1; level < hierarchy.levels.size(); ++level) {
        const auto& below = hierarchy.levels[level - 1];
        const auto& above = hierarchy.levels[level];
        EXPECT_LT(above.size(), below.size());
        for (std::uint32_t member : above) EXPECT_NE(std::find(below.begin(), below.end(), member), below.end());
    }
    // A planar triangulation of n points has at most 3n - 6 edges, and a connected one at least n - 1.
    const std::size_t n = hierarchy.levels[0].size();
    EXPECT_LE(hierarchy.edges[0].size(), 3 * n - 6);
    EXPECT_GE(hierarchy.edges[0].size(), n - 1);
    // The top is the tallest (index-tie-broken) landmark: the global maximum always wins its vote.
    const IndexLess less = strictSalience(fixture.heights);
    const std::vector<std::uint32_t> all = fixture.all();
    EXPECT_EQ(hierarchy.levels.back()[0], *std::max_element(all.begin(), all.end(), less));
}

TEST(Hierarchy, DuplicateCentresShareOneVertexWonByTheMostSalient) {
    Fixture fixture;
    fixture.add({0.0, 0.0}, 5.0);
    fixture.add({0.0, 0.0}, 9.0);
    fixture.add({0.0, 0.0}, 7.0);
    fixture.add({50.0, 0.0}, 8.0);
    const LandmarkHierarchy hierarchy =
        buildLandmarkHierarchy(fixture.all(), fixture.centres, strictSalience(fixture.heights));
    EXPECT_EQ(hierarchy.levels, (Levels{{0, 1, 2, 3}, {1}}));
    EXPECT_EQ(hierarchy.edges[0], (Edges{{1, 3}})) << "one edge, from the duplicates' representative";
}

TEST(Hierarchy, ZeroOneAndTwoLandmarks) {
    Fixture fixture;
    const IndexLess less = strictSalience(fixture.heights);
    EXPECT_TRUE(buildLandmarkHierarchy({}, fixture.centres, less).levels.empty());
    fixture.add({3.0, 4.0}, 10.0);
    const LandmarkHierarchy one = buildLandmarkHierarchy({0}, fixture.centres, strictSalience(fixture.heights));
    EXPECT_EQ(one.levels, (Levels{{0}}));
    ASSERT_EQ(one.edges.size(), 1u);
    EXPECT_TRUE(one.edges[0].empty());
    fixture.add({30.0, 40.0}, 20.0);
    const LandmarkHierarchy two = buildLandmarkHierarchy({0, 1}, fixture.centres, strictSalience(fixture.heights));
    EXPECT_EQ(two.levels, (Levels{{0, 1}, {1}}));
}

TEST(Hierarchy, DynamicLandmarksComeFromTheTopWithTheirNeighbourDistance) {
    const Fixture fixture = chain();
    const LandmarkHierarchy hierarchy =
        buildLandmarkHierarchy(fixture.all(), fixture.centres, strictSalience(fixture.heights));
    // At most two: level 1 = {1, 4}; 4 reaches level 2 but has neighbours only up to level 1.
    const std::vector<DynamicPick> picks = pickDynamicLandmarks(hierarchy, fixture.centres, 2);
    ASSERT_EQ(picks.size(), 2u);
    EXPECT_EQ(picks[0].building, 1u);
    EXPECT_EQ(picks[0].topLevel, 1);
    EXPECT_DOUBLE_EQ(picks[0].dEnd_m, 30.0);
    EXPECT_EQ(picks[1].building, 4u);
    EXPECT_EQ(picks[1].topLevel, 2);
    EXPECT_DOUBLE_EQ(picks[1].dEnd_m, 30.0);
    // At most ten: the whole of level 0; building 0's farthest level-0 neighbour is 1 (10 m), and
    // building 1 reaches level 1 where its neighbour 4 is 30 m away.
    const std::vector<DynamicPick> wide = pickDynamicLandmarks(hierarchy, fixture.centres, 10);
    ASSERT_EQ(wide.size(), 6u);
    EXPECT_DOUBLE_EQ(wide[0].dEnd_m, 10.0);
    EXPECT_DOUBLE_EQ(wide[1].dEnd_m, 30.0);
    EXPECT_TRUE(pickDynamicLandmarks(hierarchy, fixture.centres, 0).empty());
}

}  // namespace
}  // namespace cw::generalization::core
