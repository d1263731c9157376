#include "ClipperConvert.h"
#include "core/blocks.h"
#include "core/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace cw::generalization::core {
namespace {

Polygon rectangle(double x0, double y0, double x1, double y1) {
    Polygon polygon;
    polygon.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    return polygon;
}

struct TestBuilding {
    ClipperLib::Paths paths;
    CellBuilding view;
};

std::vector<TestBuilding> buildingsFrom(const std::vector<Polygon>& footprints, double height_m = 10.0) {
    std::vector<TestBuilding> buildings(footprints.size());
    for (std::size_t i = 0; i < footprints.size(); ++i) {
        buildings[i].paths = toOrientedClipperPaths(footprints[i]);
        buildings[i].view = {nullptr, *interiorPointOf(footprints[i]), area_m2(footprints[i]), height_m + i};
    }
    for (TestBuilding& building : buildings) building.view.footprint = &building.paths;
    return buildings;
}

std::vector<CellBuilding> views(const std::vector<TestBuilding>& buildings) {
    std::vector<CellBuilding> result;
    for (const TestBuilding& building : buildings) result.push_back(building.view);
    return result;
}

double intersectionArea_m2(const ClipperLib::Paths& a, const ClipperLib::Paths& b) {
    ClipperLib::Clipper clipper;
    clipper.AddPaths(a, ClipperLib::ptSubject, true);
    clipper.AddPaths(b, ClipperLib::ptClip, true);
    ClipperLib::Paths result;
    clipper.Execute(ClipperLib::ctIntersection, result, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    return pathsArea_m2(result);
}

TEST(Blocks, RoadBufferHasTheRoadsWidthAndRoundEnds) {
    const RoadBuffer buffer = bufferRoad({{0.0, 0.0}, {100.0, 0.0}}, 5.0);
    // 100 x 10 m plus two half discs of radius 5 m (the polygonal arcs lose a little).
    const double expected = 1000.0 + M_PI * 25.0;
    EXPECT_NEAR(area_m2(buffer.area), expected, 0.02 * expected);
    EXPECT_LT(area_m2(buffer.area), expected);
    ASSERT_EQ(buffer.chunks.size(), 1u);
    EXPECT_TRUE(bufferRoad({{1.0, 1.0}, {1.0, 1.0}}, 5.0).chunks.empty()) << "a one-point road has no buffer";
}

TEST(Blocks, LongRoadsAreChunkedAndTheChunksCoverTheWholeBuffer) {
    std::vector<Point2> line;
    for (int i = 0; i <= 10; ++i) line.push_back({10.0 * i, (i % 2) * 3.0});
    const RoadBuffer buffer = bufferRoad(line, 2.0);
    EXPECT_EQ(buffer.chunks.size(), 3u);  // 10 segments in runs of 4
    ClipperLib::Paths chunks;
    for (const ClipperLib::Paths& chunk : buffer.chunks) chunks.insert(chunks.end(), chunk.begin(), chunk.end());
    const ClipperLib::Paths whole = toOrientedClipperPaths(buffer.area);
    ClipperLib::Clipper clipper;
    clipper.AddPaths(chunks, ClipperLib::ptSubject, true);
    ClipperLib::Paths unionOfChunks;
    clipper.Execute(ClipperLib::ctUnion, unionOfChunks, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    EXPECT_NEAR(pathsArea_m2(unionOfChunks), area_m2(buffer.area), 0.5);
    EXPECT_NEAR(intersectionArea_m2(unionOfChunks, whole), area_m2(buffer.area), 0.5);
}

TEST(Blocks, NoBlockOverlapsABufferedRoad) {
    const ClipperLib::Paths cell = toOrientedClipperPaths(rectangle(0, 0, 100, 100));
    const RoadBuffer road = bufferRoad({{50.0, -10.0}, {50.0, 110.0}}, 5.0);
    const std::vector<TestBuilding> buildings =
        buildingsFrom({rectangle(10, 10, 40, 90), rectangle(60, 10, 90, 90), rectangle(15, 92, 30, 98)});
    std::vector<const ClipperLib::Paths*> obstacles;
    for (const ClipperLib::Paths& chunk : road.chunks) obstacles.push_back(&chunk);
    const CellBlocks blocks = buildCellBlocks(cell, obstacles, views(buildings), BlockParameters{});
    ASSERT_EQ(blocks.pieces.size(), 2u);
    EXPECT_FALSE(blocks.shrunk) << "coverage 4890 / 9000 is above 0.35";
    double total = 0.0;
    for (const BlockPiece& piece : blocks.pieces) {
        EXPECT_NEAR(intersectionArea_m2(piece.paths, toOrientedClipperPaths(road.area)), 0.0, 1e-3);
        total += piece.area_m2;
    }
    EXPECT_NEAR(total, 9000.0, 1.0);
    // Buildings 0 and 2 share the west piece, 1 is alone in the east one.
    ASSERT_EQ(blocks.pieceOfBuilding.size(), 3u);
    EXPECT_EQ(blocks.pieceOfBuilding[0], blocks.pieceOfBuilding[2]);
    EXPECT_NE(blocks.pieceOfBuilding[0], blocks.pieceOfBuilding[1]);
    const BlockPiece& west = blocks.pieces[static_cast<std::size_t>(blocks.pieceOfBuilding[0])];
    EXPECT_EQ(west.buildingCount, 2u);
    EXPECT_DOUBLE_EQ(west.height_m, (10.0 + 12.0) / 2.0);
    EXPECT_DOUBLE_EQ(west.footprintArea_m2, 2400.0 + 90.0);
}

TEST(Blocks, SparseCellShrinksToItsBuiltUpArea) {
    const ClipperLib::Paths cell = toOrientedClipperPaths(rectangle(0, 0, 100, 100));
    const std::vector<TestBuilding> buildings = buildingsFrom({rectangle(10, 10, 20, 20), rectangle(26, 10, 36, 20)});
    BlockParameters parameters;
    parameters.builtUpRadius_m = 12.0;
    const CellBlocks blocks = buildCellBlocks(cell, {}, views(buildings), parameters);
    EXPECT_TRUE(blocks.shrunk);
    ASSERT_EQ(blocks.pieces.size(), 1u) << "the 6 m gap closes under a 12 m closing";
    // Grown by 12 m, shrunk by 6 m: the 26 x 10 m pair with a 6 m margin, 38 x 22 m.
    EXPECT_NEAR(blocks.pieces[0].area_m2, 38.0 * 22.0, 1.0);
    EXPECT_GT(blocks.pieces[0].footprintArea_m2 / blocks.pieces[0].area_m2, parameters.minCoverage - 0.2);
    EXPECT_EQ(blocks.pieces[0].buildingCount, 2u);

    // Dense enough: no shrinking.
    parameters.minCoverage = 0.01;
    const CellBlocks dense = buildCellBlocks(cell, {}, views(buildings), parameters);
    EXPECT_FALSE(dense.shrunk);
    ASSERT_EQ(dense.pieces.size(), 1u);
    EXPECT_NEAR(dense.pieces[0].area_m2, 10000.0, 1e-6);
}

TEST(Blocks, SliverIsRemovedAndCounted) {
    // An obstacle leaves a 1 m wide, 60 m long strip along the west edge of the cell.
    const ClipperLib::Paths cell = toOrientedClipperPaths(rectangle(0, 0, 100, 100));
    const ClipperLib::Paths obstacle = toOrientedClipperPaths(rectangle(1, 0, 100, 60));
    const std::vector<TestBuilding> buildings = buildingsFrom({rectangle(10, 65, 90, 95)});
    BlockParameters parameters;
    parameters.sliverWidth_m = 2.0;
    const CellBlocks blocks = buildCellBlocks(cell, {&obstacle}, views(buildings), parameters);
    EXPECT_EQ(blocks.slivers, 1u);
    ASSERT_EQ(blocks.pieces.size(), 1u);
    EXPECT_NEAR(blocks.pieces[0].area_m2, 4000.0, 1.0);

    parameters.sliverWidth_m = 0.5;  // the strip is wider than that: it stays
    const CellBlocks kept = buildCellBlocks(cell, {&obstacle}, views(buildings), parameters);
    EXPECT_EQ(kept.slivers, 0u);
    ASSERT_EQ(kept.pieces.size(), 1u);
    EXPECT_NEAR(kept.pieces[0].area_m2, 4060.0, 1.0);
}

TEST(Blocks, SimplifiedOutlinesLoseTheirFineVerticesAndStayInside) {
    // A 100 x 60 m block whose north edge is a zigzag of 0.3 m teeth every 2 m.
    ClipperLib::Path ring{toClipper({0.0, 0.0}), toClipper({100.0, 0.0})};
    for (int i = 50; i >= 0; --i) ring.push_back(toClipper({2.0 * i, 60.0 + (i % 2 == 0 ? 0.3 : 0.0)}));
    const ClipperLib::Paths block{ring};
    const ClipperLib::Paths simplified = simplifyOutline(block, 1.0);
    ASSERT_EQ(simplified.size(), 1u);
    EXPECT_LE(simplified[0].size(), 6u) << "the teeth are gone";
    const ClipperLib::Paths outside = [&] {
        ClipperLib::Clipper clipper;
        clipper.AddPaths(simplified, ClipperLib::ptSubject, true);
        clipper.AddPaths(block, ClipperLib::ptClip, true);
        ClipperLib::Paths result;
        clipper.Execute(ClipperLib::ctDifference, result, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
        return result;
    }();
    EXPECT_TRUE(outside.empty()) << "nothing of the simplified block lies outside the block";
    // Within the tolerance: at most half a metre lost all round.
    const double area = std::abs(ClipperLib::Area(simplified[0])) / (kClipperUnitsPerMetre * kClipperUnitsPerMetre);
    EXPECT_GT(area, 99.0 * 59.0);
    EXPECT_LT(area, 100.0 * 60.3);
    EXPECT_TRUE(simplifyOutline(toOrientedClipperPaths(rectangle(0, 0, 0.4, 50)), 1.0).empty()) << "thinner than the tolerance";
}

TEST(Blocks, FragmentsUnderTheMinimumAreaAreDroppedAndCounted) {
    // The obstacle cuts off a 5 x 5 m corner as a separate piece.
    const ClipperLib::Paths cell = toOrientedClipperPaths(rectangle(0, 0, 100, 100));
    Polygon cut;
    cut.outer = {{0, 5}, {5, 5}, {5, 0}, {10, 0}, {10, 10}, {0, 10}};
    const ClipperLib::Paths obstacle = toOrientedClipperPaths(cut);
    const std::vector<TestBuilding> buildings = buildingsFrom({rectangle(20, 20, 80, 80)});
    const CellBlocks blocks = buildCellBlocks(cell, {&obstacle}, views(buildings), BlockParameters{});
    ASSERT_EQ(blocks.pieces.size(), 1u);
    EXPECT_EQ(blocks.slivers, 1u);
    EXPECT_NEAR(blocks.pieces[0].area_m2, 10000.0 - 75.0 - 25.0, 1.0);
}

TEST(Blocks, BuildingOutsideEveryPieceGoesToTheNearest) {
    // The building's own ground is covered by water: it joins the nearest remaining piece.
    const ClipperLib::Paths cell = toOrientedClipperPaths(rectangle(0, 0, 100, 100));
    const ClipperLib::Paths water = toOrientedClipperPaths(rectangle(0, 0, 100, 40));
    const std::vector<TestBuilding> buildings = buildingsFrom({rectangle(10, 50, 90, 90), rectangle(40, 10, 50, 20)});
    const CellBlocks blocks = buildCellBlocks(cell, {&water}, views(buildings), BlockParameters{});
    ASSERT_EQ(blocks.pieces.size(), 1u);
    EXPECT_EQ(blocks.pieceOfBuilding, (std::vector<int>{0, 0}));
    EXPECT_EQ(blocks.pieces[0].buildingCount, 2u);
}

TEST(Blocks, CellWithoutBuildingsHasNoBlock) {
    const ClipperLib::Paths cell = toOrientedClipperPaths(rectangle(0, 0, 100, 100));
    EXPECT_TRUE(buildCellBlocks(cell, {}, {}, BlockParameters{}).pieces.empty());
}

}  // namespace
}  // namespace cw::generalization::core

namespace cw::generalization::core {
namespace {

// The reference: Clipper's point-in-polygon ring by ring, each inside ring counted by its
// orientation: 1 inside, 0 outside, -1 on a boundary.
int pointInPaths(const ClipperLib::IntPoint& point, const ClipperLib::Paths& paths) {
    int winding = 0;
    for (const ClipperLib::Path& path : paths) {
        const int where = ClipperLib::PointInPolygon(point, path);
        if (where < 0) return -1;
        if (where > 0) winding += ClipperLib::Orientation(path) ? 1 : -1;
    }
    return winding != 0 ? 1 : 0;
}

TEST(Blocks, ThePathsLocatorAnswersAsPointInPaths) {
    // A comb with many teeth (hundreds of edges, many bands) and two holes, one in a tooth.
    Polygon comb;
    comb.outer.push_back({0.0, 0.0});
    comb.outer.push_back({400.0, 0.0});
    for (int tooth = 39; tooth >= 0; --tooth) {
        const double x = 10.0 * tooth;
        comb.outer.push_back({x + 10.0, 60.0 + 3.0 * (tooth % 7)});
        comb.outer.push_back({x + 5.0, 60.0 + 3.0 * (tooth % 7)});
        comb.outer.push_back({x + 5.0, 20.0});
        comb.outer.push_back({x, 20.0});
    }
    comb.holes.push_back({{50.0, 5.0}, {50.0, 15.0}, {150.0, 15.0}, {150.0, 5.0}});
    comb.holes.push_back({{206.0, 30.0}, {206.0, 50.0}, {209.0, 50.0}, {209.0, 30.0}});
    const ClipperLib::Paths paths = toOrientedClipperPaths(comb);
    const PathsLocator locator(paths);
    int inside = 0, outside = 0, boundary = 0;
    auto check = [&](ClipperLib::IntPoint point) {
        const int expected = pointInPaths(point, paths);
        EXPECT_EQ(locator.locate(point), expected) << point.X << ", " << point.Y;
        (expected > 0 ? inside : expected == 0 ? outside : boundary) += 1;
    };
    // A lattice over and beyond the comb: its steps hit vertices, edges and the teeth's gaps.
    for (double x = -12.5; x <= 412.5; x += 1.25)
        for (double y = -5.0; y <= 90.0; y += 1.25) check(toClipper(Point2{x, y}));
    // Every vertex and every edge's midpoint lies on the boundary.
    for (const ClipperLib::Path& path : paths)
        for (std::size_t i = 0; i < path.size(); ++i) {
            const ClipperLib::IntPoint a = path[i], b = path[(i + 1) % path.size()];
            check(a);
            if ((a.X + b.X) % 2 == 0 && (a.Y + b.Y) % 2 == 0) check({(a.X + b.X) / 2, (a.Y + b.Y) / 2});
        }
    EXPECT_GT(inside, 1000);
    EXPECT_GT(outside, 1000);
    EXPECT_GT(boundary, 100);
    EXPECT_EQ(PathsLocator(ClipperLib::Paths{}).locate({0, 0}), 0);
}

TEST(Blocks, PolygonsAreTheSameWhereverTheirRingsStart) {
    Polygon a = rectangle(0.0, 0.0, 10.0, 5.0);
    a.holes.push_back({{2.0, 2.0}, {2.0, 3.0}, {3.0, 3.0}});
    Polygon b = a;
    std::rotate(b.outer.begin(), b.outer.begin() + 2, b.outer.end());
    std::rotate(b.holes[0].begin(), b.holes[0].begin() + 1, b.holes[0].end());
    EXPECT_TRUE(samePolygon(a, b));
    Polygon reversed = a;
    std::reverse(reversed.outer.begin(), reversed.outer.end());
    EXPECT_FALSE(samePolygon(a, reversed));
    Polygon moved = a;
    moved.outer[1].x += 1e-9;
    EXPECT_FALSE(samePolygon(a, moved));
    Polygon withoutHole = a;
    withoutHole.holes.clear();
    EXPECT_FALSE(samePolygon(a, withoutHole));
}

TEST(Blocks, TiledBuiltUpAreaEqualsTheDirectClosing) {
    // 900 footprints on a jittered grid: above the tiling threshold.
    std::vector<Polygon> footprints;
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j) {
            const double x = 25.0 * i + (i * 7 % 5), y = 22.0 * j + (j * 3 % 4);
            footprints.push_back(rectangle(x, y, x + 8.0 + (i + j) % 6, y + 9.0));
        }
    const std::vector<TestBuilding> buildings = buildingsFrom(footprints);
    const ClipperLib::Paths tiled = builtUpArea(views(buildings), 12.0);
    ClipperLib::Paths all;
    for (const TestBuilding& building : buildings) all.insert(all.end(), building.paths.begin(), building.paths.end());
    ClipperLib::ClipperOffset grow;
    grow.AddPaths(all, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    ClipperLib::Paths grown, direct;
    grow.Execute(grown, 12.0 * kClipperUnitsPerMetre);
    ClipperLib::ClipperOffset shrink;
    shrink.AddPaths(grown, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    shrink.Execute(direct, -6.0 * kClipperUnitsPerMetre);
    ClipperLib::Clipper clipper;
    clipper.AddPaths(tiled, ClipperLib::ptSubject, true);
    ClipperLib::Paths merged;
    clipper.Execute(ClipperLib::ctUnion, merged, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    const double directArea = pathsArea_m2(direct);
    EXPECT_GT(directArea, 0.0);
    EXPECT_NEAR(pathsArea_m2(merged), directArea, 1e-6 * directArea + 0.01);
    EXPECT_NEAR(intersectionArea_m2(merged, direct), directArea, 1e-6 * directArea + 0.01);
    EXPECT_GT(tiled.size(), direct.size()) << "the tiled closing really ran in tiles";
}

}  // namespace
}  // namespace cw::generalization::core
