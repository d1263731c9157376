// Repair of loose line data: broken inputs built here with known answers.

#include <cw/generalization/import.h>
#include <cw/generalization/polygon.h>
#include <cw/generalization/repair.h>

#include <TestData.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <gtest/gtest.h>

namespace cw::generalization {
namespace {

std::vector<LineSegment> loopEdges(const std::vector<Point2>& ring, std::int64_t source = 0) {
    std::vector<LineSegment> edges;
    for (std::size_t i = 0; i < ring.size(); ++i) edges.push_back({ring[i], ring[(i + 1) % ring.size()], source});
    return edges;
}

void append(std::vector<LineSegment>& to, const std::vector<LineSegment>& from) {
    to.insert(to.end(), from.begin(), from.end());
}

// The ring's vertices sorted, so rings compare whatever vertex they start at.
std::vector<std::pair<double, double>> sortedVertices(const Ring& ring) {
    std::vector<std::pair<double, double>> points;
    for (const Point2& p : ring) points.emplace_back(p.x, p.y);
    std::sort(points.begin(), points.end());
    return points;
}

void expectRingNear(const Ring& actual, const std::vector<Point2>& expected, double tolerance_m) {
    ASSERT_EQ(actual.size(), expected.size());
    const auto a = sortedVertices(actual);
    const auto e = sortedVertices(expected);
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(a[i].first, e[i].first, tolerance_m) << "vertex " << i;
        EXPECT_NEAR(a[i].second, e[i].second, tolerance_m) << "vertex " << i;
    }
    EXPECT_GT(signedArea_m2(actual), 0.0) << "outer rings run counter-clockwise";
}

const std::vector<Point2> kSquare = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};

TEST(RepairFootprints, FourLooseEdgesMakeOneFootprint) {
    const FootprintRepair result = repairFootprints(loopEdges(kSquare), RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 1u);
    expectRingNear(result.footprints[0].outer, kSquare, 0.0);
    EXPECT_TRUE(result.footprints[0].holes.empty());
    EXPECT_TRUE(result.report.ambiguities.empty());
    EXPECT_EQ(result.report.snappedEndpoints, 0u);
}

TEST(RepairFootprints, GapsBelowTheToleranceAreSnapped) {
    // Each edge ends 5 cm short of the next corner and starts 3 cm off it.
    std::vector<LineSegment> edges = {
        {{0.03, 0}, {9.95, 0}, 1}, {{10, 0.03}, {10, 9.95}, 2}, {{9.97, 10}, {0.05, 10}, 3}, {{0, 9.97}, {0, 0.05}, 4}};
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 1u);
    // The corners are where the walls' lines cross, not the means of the loose ends.
    expectRingNear(result.footprints[0].outer, kSquare, 1e-12);
    EXPECT_EQ(result.report.snappedEndpoints, 8u);
    EXPECT_TRUE(result.report.ambiguities.empty());
}

TEST(RepairFootprints, OvershootsAreCutAndTheirTailsReportedDangling) {
    // Two walls run 0.5 m past their corners: cut where they cross, the tails dangle.
    const std::vector<LineSegment> edges = {
        {{-0.5, 0}, {10, 0}, 1}, {{10, 0}, {10, 10}, 2}, {{10, 10}, {0, 10}, 3}, {{0, 10}, {0, -0.5}, 4}};
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 1u);
    expectRingNear(result.footprints[0].outer, kSquare, 1e-12);
    EXPECT_EQ(result.report.count(RepairKind::SplitAtCrossing), 1u);
    EXPECT_EQ(result.report.count(AmbiguityKind::DanglingEdge), 2u);
}

TEST(RepairFootprints, OvershootOntoAWallIsCutAtTheTouch) {
    // One wall overshoots; the other ends exactly on it (a T at the corner).
    const std::vector<LineSegment> edges = {
        {{-0.5, 0}, {10, 0}, 1}, {{10, 0}, {10, 10}, 2}, {{10, 10}, {0, 10}, 3}, {{0, 10}, {0, 0}, 4}};
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 1u);
    expectRingNear(result.footprints[0].outer, kSquare, 1e-12);
    EXPECT_EQ(result.report.count(RepairKind::SplitAtTouch), 1u);
    ASSERT_EQ(result.report.count(AmbiguityKind::DanglingEdge), 1u);
    const Ambiguity& tail = result.report.ambiguities[0];
    EXPECT_EQ(tail.geometry.size(), 2u);
    EXPECT_DOUBLE_EQ(std::min(tail.geometry[0].x, tail.geometry[1].x), -0.5);
}

TEST(RepairFootprints, UndershootingPartitionWallSplitsTwoBuildings) {
    // A 20 x 10 outline with a partition wall at x = 10 that stops 4 cm short of both long walls.
    std::vector<LineSegment> edges = loopEdges({{0, 0}, {20, 0}, {20, 10}, {0, 10}}, 1);
    edges.push_back({{10, 0.04}, {10, 9.96}, 2});
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 2u);
    for (const Polygon& footprint : result.footprints) {
        EXPECT_NEAR(area_m2(footprint), 100.0, 1e-9);
        EXPECT_EQ(footprint.outer.size(), 4u);
    }
    EXPECT_EQ(result.report.count(RepairKind::SplitAtTouch), 2u);
    EXPECT_TRUE(result.report.ambiguities.empty());
}

TEST(RepairFootprints, DuplicatedAndZeroLengthEdgesAreDropped) {
    std::vector<LineSegment> edges = loopEdges(kSquare, 1);
    append(edges, loopEdges(kSquare, 2));                   // drawn twice
    edges.push_back({{10, 0}, {0, 0}, 3});                   // and once backwards
    edges.push_back({{5, 5}, {5.02, 5.01}, 4});              // a dot
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 1u);
    expectRingNear(result.footprints[0].outer, kSquare, 0.0);
    EXPECT_EQ(result.report.count(RepairKind::MergedDuplicate), 5u);
    EXPECT_EQ(result.report.count(RepairKind::RemovedZeroLength), 1u);
}

TEST(RepairFootprints, AdjacentBuildingsWithAT_JunctionShareTheirWall) {
    // A small annex leans against the middle of a long wall: the long wall is cut at its corners.
    std::vector<LineSegment> edges = loopEdges({{0, 0}, {30, 0}, {30, 10}, {0, 10}}, 1);
    append(edges, {{{10, 10}, {10, 15}, 2}, {{10, 15}, {20, 15}, 2}, {{20, 15}, {20, 10}, 2}});
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 2u);
    std::vector<double> areas;
    for (const Polygon& footprint : result.footprints) areas.push_back(area_m2(footprint));
    std::sort(areas.begin(), areas.end());
    EXPECT_NEAR(areas[0], 50.0, 1e-9);
    EXPECT_NEAR(areas[1], 300.0, 1e-9);
    // The cut points on the long wall are collinear, so the main outline is a rectangle again.
    for (const Polygon& footprint : result.footprints) EXPECT_EQ(footprint.outer.size(), 4u);
    EXPECT_EQ(result.report.count(RepairKind::SplitAtTouch), 2u);
    EXPECT_EQ(result.report.count(RepairKind::RemovedRedundantVertex), 2u);
}

TEST(RepairFootprints, RedundantCollinearVerticesAreRemoved) {
    // One wall drawn in three pieces, slightly off the line (below half the tolerance).
    const std::vector<LineSegment> edges = {{{0, 0}, {4, 0.01}, 1}, {{4, 0.01}, {7, -0.01}, 1}, {{7, -0.01}, {10, 0}, 1},
                                            {{10, 0}, {10, 10}, 1}, {{10, 10}, {0, 10}, 1},    {{0, 10}, {0, 0}, 1}};
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 1u);
    expectRingNear(result.footprints[0].outer, kSquare, 0.0);
    EXPECT_EQ(result.report.count(RepairKind::RemovedRedundantVertex), 2u);
}

TEST(RepairFootprints, IsolatedLinesAreDanglingNotFootprints) {
    std::vector<LineSegment> edges = loopEdges(kSquare, 1);
    edges.push_back({{20, 0}, {30, 0}, 2});
    edges.push_back({{10, 5}, {15, 5}, 3});  // a line sticking out of the building
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 1u);
    EXPECT_EQ(result.report.count(AmbiguityKind::DanglingEdge), 2u);
}

TEST(RepairFootprints, BridgeBetweenBuildingsIsDangling) {
    std::vector<LineSegment> edges = loopEdges(kSquare, 1);
    append(edges, loopEdges({{20, 0}, {30, 0}, {30, 10}, {20, 10}}, 2));
    edges.push_back({{10, 5}, {20, 5}, 3});
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    ASSERT_EQ(result.footprints.size(), 2u);
    for (const Polygon& footprint : result.footprints) EXPECT_EQ(footprint.outer.size(), 4u);
    // The bridge was cut into the walls it touches; it is still one dangling edge.
    EXPECT_EQ(result.report.count(AmbiguityKind::DanglingEdge), 1u);
}

TEST(RepairFootprints, NestedLoopsAreReportedUnlessARuleDecides) {
    std::vector<LineSegment> edges = loopEdges({{0, 0}, {30, 0}, {30, 30}, {0, 30}}, 1);
    append(edges, loopEdges({{10, 10}, {20, 10}, {20, 20}, {10, 20}}, 2));

    const FootprintRepair reported = repairFootprints(edges, RepairOptions{});
    EXPECT_TRUE(reported.footprints.empty());
    EXPECT_EQ(reported.report.count(AmbiguityKind::NestedLoop), 2u);

    RepairOptions holes;
    holes.nestedLoops = NestedLoopRule::Holes;
    const FootprintRepair courtyard = repairFootprints(edges, holes);
    ASSERT_EQ(courtyard.footprints.size(), 1u);
    ASSERT_EQ(courtyard.footprints[0].holes.size(), 1u);
    EXPECT_NEAR(area_m2(courtyard.footprints[0]), 800.0, 1e-9);
    EXPECT_LT(signedArea_m2(courtyard.footprints[0].holes[0]), 0.0) << "holes run clockwise";

    RepairOptions separate;
    separate.nestedLoops = NestedLoopRule::Separate;
    EXPECT_EQ(repairFootprints(edges, separate).footprints.size(), 2u);
}

TEST(RepairFootprints, SliversAreReported) {
    std::vector<LineSegment> edges = loopEdges(kSquare, 1);
    append(edges, loopEdges({{20, 0}, {21, 0}, {21, 0.5}, {20, 0.5}}, 2));
    const FootprintRepair result = repairFootprints(edges, RepairOptions{});
    EXPECT_EQ(result.footprints.size(), 1u);
    EXPECT_EQ(result.report.count(AmbiguityKind::SliverLoop), 1u);
}

TEST(RepairFootprints, ResultDoesNotDependOnEdgeOrientationOrOrder) {
    std::vector<LineSegment> edges = loopEdges({{0, 0}, {20, 0}, {20, 10}, {0, 10}}, 1);
    edges.push_back({{10, 0}, {10, 10}, 2});
    std::vector<LineSegment> shuffled(edges.rbegin(), edges.rend());
    for (LineSegment& edge : shuffled) std::swap(edge.a, edge.b);
    const FootprintRepair a = repairFootprints(edges, RepairOptions{});
    const FootprintRepair b = repairFootprints(shuffled, RepairOptions{});
    ASSERT_EQ(a.footprints.size(), 2u);
    ASSERT_EQ(b.footprints.size(), 2u);
    double areaA = 0.0;
    double areaB = 0.0;
    for (std::size_t i = 0; i < 2; ++i) {
        areaA += area_m2(a.footprints[i]);
        areaB += area_m2(b.footprints[i]);
    }
    EXPECT_DOUBLE_EQ(areaA, areaB);
}

}  // namespace
}  // namespace cw::generalization

namespace cw::generalization {
namespace {

Road street(std::string id, std::vector<Point2> line, int weight = 2) {
    Road road;
    road.sourceId = std::move(id);
    road.line = std::move(line);
    road.weight = weight;
    return road;
}

double totalLength_m(const std::vector<Road>& roads) {
    double length_m = 0.0;
    for (const Road& road : roads) {
        for (std::size_t i = 0; i + 1 < road.line.size(); ++i) length_m += glm::length(road.line[i + 1] - road.line[i]);
    }
    return length_m;
}

std::vector<std::string> repairTexts(const RepairReport& report, RepairKind kind) {
    std::vector<std::string> texts;
    for (const Repair& repair : report.repairs) {
        if (repair.kind == kind) texts.push_back(repair.what);
    }
    return texts;
}

TEST(RepairStreets, StreetStoppingTwoMetresShortOfACrossingIsExtended) {
    const std::vector<Road> roads = {street("A", {{-50, 0}, {50, 0}}), street("B", {{0, -50}, {0, -2}})};
    const StreetRepair result = repairStreets(roads, {}, RepairOptions{});
    EXPECT_EQ(repairTexts(result.report, RepairKind::ExtendedStreet),
              std::vector<std::string>{"extended street B by 2.0 m to meet street A"});
    ASSERT_EQ(result.streets.size(), 3u);  // A cut at the new junction, B reaching it
    for (const Road& road : result.streets) {
        ASSERT_EQ(road.line.size(), 2u) << road.sourceId;
        if (road.sourceId == "B") {
            EXPECT_EQ(road.line.back(), Point2(0, 0));
            EXPECT_EQ(road.line.front(), Point2(0, -50));
        } else {
            EXPECT_EQ(road.sourceId, "A");
        }
    }
    EXPECT_DOUBLE_EQ(totalLength_m(result.streets), 150.0);
    EXPECT_TRUE(result.report.ambiguities.empty());
}

TEST(RepairStreets, StreetEndingOnAnotherIsCutThereAsATJunction) {
    // B ends 4 cm past A's centre line: within the snap tolerance, so a touch, not an extension.
    const std::vector<Road> roads = {street("A", {{-10, 0}, {10, 0}}), street("B", {{0, -10}, {0, 0.04}})};
    const StreetRepair result = repairStreets(roads, {}, RepairOptions{});
    EXPECT_EQ(result.report.count(RepairKind::SplitAtTouch), 1u);
    EXPECT_EQ(result.report.count(RepairKind::ExtendedStreet), 0u);
    ASSERT_EQ(result.streets.size(), 3u);
    for (const Road& road : result.streets) {
        EXPECT_TRUE(road.line.front() == Point2(0, 0) || road.line.back() == Point2(0, 0)) << road.sourceId;
    }
}

TEST(RepairStreets, ProperCrossingsAreCut) {
    const std::vector<Road> roads = {street("A", {{-10, 0}, {10, 0}}), street("B", {{0, -10}, {0, 10}})};
    const StreetRepair result = repairStreets(roads, {}, RepairOptions{});
    EXPECT_EQ(result.streets.size(), 4u);
    for (const Road& road : result.streets) {
        EXPECT_TRUE(road.line.front() == Point2(0, 0) || road.line.back() == Point2(0, 0)) << road.sourceId;
    }
    EXPECT_EQ(repairTexts(result.report, RepairKind::SplitAtCrossing),
              std::vector<std::string>{"cut street A and street B where they cross"});
}

TEST(RepairStreets, DuplicatesAndOverlapsMerge) {
    const std::vector<Road> roads = {street("A", {{0, 0}, {10, 0}}), street("A2", {{0, 0.02}, {10, -0.01}}),
                                     street("C", {{20, 0}, {30, 0}}), street("C2", {{25, 0}, {35, 0}})};
    const StreetRepair result = repairStreets(roads, {}, RepairOptions{});
    EXPECT_NEAR(totalLength_m(result.streets), 10.0 + 15.0, 0.01);
    EXPECT_EQ(result.report.count(RepairKind::MergedDuplicate), 2u);
}

TEST(RepairStreets, EndsBeyondTheToleranceAreReportedOnlyWhenSomethingIsNear) {
    const std::vector<Road> roads = {street("A", {{-50, 0}, {50, 0}}), street("B", {{0, -50}, {0, -7}}),
                                     street("C", {{30, -50}, {30, -20}})};
    const StreetRepair result = repairStreets(roads, {}, RepairOptions{});
    EXPECT_EQ(result.report.count(RepairKind::ExtendedStreet), 0u);
    ASSERT_EQ(result.report.count(AmbiguityKind::DeadEndNearStreet), 1u);  // B (7 m), not C (20 m)
    EXPECT_EQ(result.report.ambiguities[0].why,
              "street B ends 7.0 m short of street A, beyond the extension tolerance of 5.0 m");
    EXPECT_EQ(result.streets.size(), 3u);
}

TEST(RepairStreets, ManualJoinsAreAppliedFirst) {
    const std::vector<Road> roads = {street("A", {{-50, 0}, {-4, 0}}, 3), street("B", {{4, 0}, {50, 0}}, 3)};
    const StreetRepair unjoined = repairStreets(roads, {}, RepairOptions{});
    EXPECT_EQ(unjoined.report.count(AmbiguityKind::DeadEndNearStreet), 2u);  // 8 m apart: both ends asked about

    const std::vector<ManualJoin> joins = {{{-4.1, 0.2}, {4.3, -0.1}}};
    const StreetRepair joined = repairStreets(roads, joins, RepairOptions{});
    EXPECT_TRUE(joined.report.ambiguities.empty());
    EXPECT_EQ(repairTexts(joined.report, RepairKind::ManualJoin),
              std::vector<std::string>{"join#1 joins street A to street B (8.0 m)"});
    ASSERT_EQ(joined.streets.size(), 3u);
    EXPECT_DOUBLE_EQ(totalLength_m(joined.streets), 100.0);
    for (const Road& road : joined.streets) {
        if (road.sourceId == "join#1") {
            EXPECT_EQ(road.weight, 3);
        }
    }
}

TEST(RepairStreets, JoinFarFromAnyStreetIsReported) {
    const std::vector<Road> roads = {street("A", {{0, 0}, {10, 0}})};
    const std::vector<ManualJoin> joins = {{{10, 0}, {10, 40}}};
    const StreetRepair result = repairStreets(roads, joins, RepairOptions{});
    EXPECT_EQ(result.report.count(AmbiguityKind::UnmatchedJoin), 1u);
    EXPECT_NEAR(totalLength_m(result.streets), 50.0, 1e-9);
}

TEST(RepairStreets, ManualJoinsFileIsReadAndCheckedWithOneLineErrors) {
    const std::filesystem::path directory = std::filesystem::temp_directory_path() / ("citywall-repair-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(directory);
    const std::filesystem::path good = directory / "joins.json";
    std::ofstream(good) << R"({"joins": [{"from": [1, 2], "to": [3.5, 4]}]})";
    const std::vector<ManualJoin> joins = readManualJoins(good);
    ASSERT_EQ(joins.size(), 1u);
    EXPECT_EQ(joins[0].from, Point2(1, 2));
    EXPECT_EQ(joins[0].to, Point2(3.5, 4));

    const std::filesystem::path bad = directory / "bad.json";
    std::ofstream(bad) << R"({"joins": [{"from": [1, 2], "to": [3]}]})";
    try {
        readManualJoins(bad);
        FAIL() << "expected an InputError";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), bad.string() + ": join 1 to: expected [x, y]");
    }
    std::filesystem::remove_all(directory);
}

// Found by FuzzManualJoins: a number past a double's range threw nlohmann's out_of_range, not an
// InputError naming the file.
TEST(RepairStreets, ManualJoinsNumberTooLargeIsAnInputError) {
    try {
        parseManualJoins(R"({"joins": [{"from": [11e999, 2.3], "to": [1]}]})", "joins.json");
        FAIL() << "expected an InputError";
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_EQ(message.rfind("joins.json: not JSON: ", 0), 0u) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace cw::generalization

namespace cw::generalization {
namespace {

struct DatasetCloser {
    void operator()(GDALDataset* dataset) const { GDALClose(dataset); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

std::vector<std::string> layerNames(GDALDataset& dataset) {
    std::vector<std::string> names;
    for (OGRLayer* layer : dataset.GetLayers()) names.emplace_back(layer->GetName());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(RepairGeoPackage, LooseLinesRoundTripThroughGdal) {
    const std::filesystem::path directory = test::scratchDirectory("RepairGeoPackage");
    // A DXF-like input: one line layer with building outlines as loose edges, one with streets.
    const std::filesystem::path input = directory / "loose.gpkg";
    {
        GDALAllRegister();
        DatasetPtr dataset(GetGDALDriverManager()->GetDriverByName("GPKG")->Create(input.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
        ASSERT_TRUE(dataset);
        OGRSpatialReference srs;
        srs.importFromEPSG(25832);
        OGRLayer* walls = dataset->CreateLayer("gebaeude", &srs, wkbLineString, nullptr);
        OGRLayer* roads = dataset->CreateLayer("strassen", &srs, wkbLineString, nullptr);
        ASSERT_TRUE(walls && roads);
        const auto addLine = [](OGRLayer& layer, std::vector<Point2> points) {
            OGRFeature feature(layer.GetLayerDefn());
            OGRLineString line;
            for (const Point2& p : points) line.addPoint(294000.0 + p.x, 5628000.0 + p.y);
            feature.SetGeometry(&line);
            ASSERT_EQ(layer.CreateFeature(&feature), OGRERR_NONE);
        };
        for (const LineSegment& edge : loopEdges(kSquare)) addLine(*walls, {edge.a, edge.b});
        addLine(*walls, {{20, 0}, {25, 0}});  // a loose end
        addLine(*roads, {{-50, -20}, {50, -20}});
        addLine(*roads, {{0, -60}, {0, -22}});
    }
    const std::vector<std::string> inputs = {input.string()};
    const LineInput lines = readLineInputs(inputs, LineLayers{});
    EXPECT_EQ(lines.crs, "EPSG:25832");
    EXPECT_EQ(lines.buildingEdges.size(), 5u);
    ASSERT_EQ(lines.streets.size(), 2u);

    const FootprintRepair buildings = repairFootprints(lines.buildingEdges, RepairOptions{});
    const StreetRepair streets = repairStreets(lines.streets, {}, RepairOptions{});
    ASSERT_EQ(buildings.footprints.size(), 1u);
    ASSERT_EQ(streets.report.count(RepairKind::ExtendedStreet), 1u);

    const std::filesystem::path output = directory / "repaired.gpkg";
    writeRepairedGeoPackage(output, lines.crs, buildings, streets);
    for (const auto& entry : std::filesystem::directory_iterator(directory)) {
        EXPECT_TRUE(entry.path() == input || entry.path() == output) << "left behind: " << entry.path();
    }
    DatasetPtr dataset(GDALDataset::Open(output.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
    ASSERT_TRUE(dataset);
    EXPECT_EQ(layerNames(*dataset), (std::vector<std::string>{"ambiguous", "buildings", "dangling", "streets"}));
    OGRLayer* footprints = dataset->GetLayerByName("buildings");
    ASSERT_EQ(footprints->GetFeatureCount(), 1);
    const std::unique_ptr<OGRFeature, decltype(&OGRFeature::DestroyFeature)> footprint(footprints->GetNextFeature(),
                                                                                     &OGRFeature::DestroyFeature);
    EXPECT_NEAR(footprint->GetGeometryRef()->toPolygon()->get_Area(), 100.0, 1e-6);
    const char* authority = footprints->GetSpatialRef()->GetAuthorityCode(nullptr);
    EXPECT_STREQ(authority, "25832");
    EXPECT_EQ(dataset->GetLayerByName("streets")->GetFeatureCount(), 3);
    EXPECT_EQ(dataset->GetLayerByName("dangling")->GetFeatureCount(), 1);
    EXPECT_EQ(dataset->GetLayerByName("ambiguous")->GetFeatureCount(), 0);
}

TEST(RepairGeoPackage, DxfLinesAreSortedByTheirDxfLayer) {
    const std::filesystem::path directory = test::scratchDirectory("RepairDxf");
    const std::filesystem::path dxf = directory / "loose.dxf";
    {
        std::ofstream file(dxf);
        file << "0\nSECTION\n2\nENTITIES\n";
        const auto line = [&](const char* layer, Point2 a, Point2 b) {
            file << "0\nLINE\n8\n" << layer << "\n10\n" << a.x << "\n20\n" << a.y << "\n30\n0\n11\n" << b.x << "\n21\n"
                 << b.y << "\n31\n0\n";
        };
        for (const LineSegment& edge : loopEdges(kSquare)) line("GEBAEUDE", edge.a, edge.b);
        line("STRASSE", {-50, -20}, {50, -20});
        line("FLURSTUECK", {-50, 50}, {50, 50});  // parcels: neither buildings nor streets
        file << "0\nENDSEC\n0\nEOF\n";
    }
    const std::vector<std::string> inputs = {dxf.string()};
    const LineInput lines = readLineInputs(inputs, LineLayers{});
    EXPECT_EQ(lines.crs, "LOCAL");
    EXPECT_EQ(lines.buildingEdges.size(), 4u);
    EXPECT_EQ(lines.streets.size(), 1u);
    const FootprintRepair buildings = repairFootprints(lines.buildingEdges, RepairOptions{});
    ASSERT_EQ(buildings.footprints.size(), 1u);
    expectRingNear(buildings.footprints[0].outer, kSquare, 1e-9);
}

TEST(RepairGeoPackage, FailedWriteLeavesNoFile) {
    const std::filesystem::path directory = test::scratchDirectory("RepairGeoPackageFailure");
    const std::filesystem::path output = directory / "repaired.gpkg";
    FootprintRepair buildings;
    buildings.footprints.push_back(Polygon{kSquare, {}});
    EXPECT_THROW(writeRepairedGeoPackage(output, "EPSG:nonsense", buildings, StreetRepair{}), std::runtime_error);
    EXPECT_TRUE(std::filesystem::is_empty(directory));
}

TEST(RepairGeoPackage, UnreadableInputIsAnInputErrorNamingTheFile) {
    const std::vector<std::string> inputs = {"/nonexistent/loose.dxf"};
    try {
        readLineInputs(inputs, LineLayers{});
        FAIL() << "expected an InputError";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), "/nonexistent/loose.dxf: unknown or unreadable format");
    }
}

}  // namespace
}  // namespace cw::generalization
