#include <cw/generalization/bake.h>

#include "ClipperConvert.h"
#include "OutputFixture.h"

#include <algorithm>
#include <limits>
#include <array>
#include <cmath>
#include <map>
#include <tuple>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace cw::generalization {
namespace {

using test::rectangle;
using test::reversed;

double triangleArea(const TriangleMesh& mesh, std::size_t t) {
    const glm::dvec3 a = mesh.positions_m[mesh.indices[3 * t]];
    const glm::dvec3 b = mesh.positions_m[mesh.indices[3 * t + 1]];
    const glm::dvec3 c = mesh.positions_m[mesh.indices[3 * t + 2]];
    return 0.5 * glm::length(glm::cross(b - a, c - a));
}

/// Sum of the triangles' signed areas in the xy plane (positive when counter-clockwise from +z).
double signedAreaXy(const TriangleMesh& mesh) {
    double sum = 0.0;
    for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
        const glm::dvec3 a = mesh.positions_m[mesh.indices[3 * t]];
        const glm::dvec3 b = mesh.positions_m[mesh.indices[3 * t + 1]];
        const glm::dvec3 c = mesh.positions_m[mesh.indices[3 * t + 2]];
        sum += 0.5 * ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
    }
    return sum;
}

void expectFlatTriangulation(const Polygon& polygon, double z_m) {
    const TriangleMesh mesh = triangulatePolygon(polygon, z_m);
    ASSERT_FALSE(mesh.indices.empty());
    ASSERT_EQ(mesh.indices.size() % 3, 0u);
    ASSERT_EQ(mesh.normals.size(), mesh.positions_m.size());
    const double expected = area_m2(polygon);
    double total = 0.0;
    for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) total += triangleArea(mesh, t);
    EXPECT_NEAR(total, expected, 1e-6 * expected);
    // Every triangle counter-clockwise seen from above: the signed sum equals the unsigned one.
    EXPECT_NEAR(signedAreaXy(mesh), expected, 1e-6 * expected);
    for (const glm::vec3& p : mesh.positions_m) EXPECT_FLOAT_EQ(p.z, static_cast<float>(z_m));
    for (const glm::vec3& n : mesh.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
}

TEST(BakeTriangulate, SquareWithHoleAreaMatches) {
    Polygon polygon{rectangle(0, 0, 10, 10), {reversed(rectangle(2, 2, 5, 6))}};
    expectFlatTriangulation(polygon, 0.05);
    EXPECT_NEAR(area_m2(polygon), 88.0, 1e-12);
}

TEST(BakeTriangulate, LShapeAreaMatches) {
    expectFlatTriangulation(Polygon{{{0, 0}, {30, 0}, {30, 10}, {10, 10}, {10, 25}, {0, 25}}, {}}, 3.0);
}

TEST(BakeTriangulate, ConcaveCombWithTwoHolesAreaMatches) {
    // A comb (deeply concave) with two holes, in city-like coordinates away from the origin.
    Ring comb{{1000, 2000}, {1060, 2000}, {1060, 2040}, {1050, 2040}, {1050, 2010}, {1040, 2010},
              {1040, 2040}, {1030, 2040}, {1030, 2010}, {1020, 2010}, {1020, 2040}, {1000, 2040}};
    Polygon polygon{comb, {reversed(rectangle(1002, 2002, 1008, 2008)), reversed(rectangle(1010, 2020, 1018, 2035))}};
    expectFlatTriangulation(polygon, 0.0);
}

TEST(BakeTriangulate, HoleOrientationDoesNotMatter) {
    const Polygon clockwiseHole{rectangle(0, 0, 10, 10), {reversed(rectangle(2, 2, 5, 6))}};
    const Polygon counterClockwiseHole{rectangle(0, 0, 10, 10), {rectangle(2, 2, 5, 6)}};
    EXPECT_NEAR(signedAreaXy(triangulatePolygon(counterClockwiseHole, 0)), 88.0, 1e-9);
    EXPECT_NEAR(signedAreaXy(triangulatePolygon(clockwiseHole, 0)), 88.0, 1e-9);
}

TEST(BakeTriangulate, HoleAlongTheOuterRingIsLeftOut) {
    // The hole shares parts of two outer edges (a notch Clipper might give as a touching hole).
    const Polygon polygon{rectangle(0, 0, 10, 10), {reversed(rectangle(0, 0, 5, 5))}};
    EXPECT_NEAR(signedAreaXy(triangulatePolygon(polygon, 0)), 75.0, 1e-9);
    // Touching at a single vertex.
    const Polygon corner{rectangle(0, 0, 10, 10), {reversed(Ring{{0, 0}, {4, 2}, {2, 4}})}};
    EXPECT_NEAR(signedAreaXy(triangulatePolygon(corner, 0)), 100.0 - 6.0, 1e-9);
}

TEST(BakeTriangulate, DuplicateAndCollinearPointsAreHarmless) {
    Ring ring{{0, 0}, {0, 0}, {5, 0}, {10, 0}, {10, 0}, {10, 10}, {5, 10}, {0, 10}, {0, 0}};
    EXPECT_NEAR(signedAreaXy(triangulatePolygon(Polygon{ring, {}}, 0)), 100.0, 1e-9);
}

TEST(BakeTriangulate, DegenerateInputGivesAnEmptyMesh) {
    EXPECT_TRUE(triangulatePolygon(Polygon{}, 0).indices.empty());
    EXPECT_TRUE(triangulatePolygon(Polygon{{{0, 0}, {1, 1}}, {}}, 0).indices.empty());
    EXPECT_TRUE(triangulatePolygon(Polygon{{{0, 0}, {1, 1}, {2, 2}, {3, 3}}, {}}, 0).indices.empty());
    EXPECT_TRUE(triangulatePolygon(Polygon{{{1, 1}, {1, 1}, {1, 1}}, {}}, 0).indices.empty());
    EXPECT_TRUE(triangulatePolygon(Polygon{{{0, 0}, {NAN, 1}, {2, INFINITY}}, {}}, 0).indices.empty());
    // A ring that doubles back on itself encloses nothing.
    EXPECT_TRUE(triangulatePolygon(Polygon{{{0, 0}, {5, 0}, {5, 5}, {5, 0}}, {}}, 0).indices.empty());
    EXPECT_TRUE(extrudePolygon(Polygon{{{0, 0}, {1, 1}, {2, 2}}, {}}, 0, 10).indices.empty());
    EXPECT_TRUE(extrudePolygon(Polygon{rectangle(0, 0, 1, 1), {}}, 5, 5).indices.empty());
    EXPECT_TRUE(extrudePolygon(Polygon{rectangle(0, 0, 1, 1), {}}, 5, 2).indices.empty());
}

TEST(BakeTriangulate, SelfCrossingRingDoesNotCrash) {
    // A bow tie: two triangles meeting at an intersection CGAL has to construct.
    const TriangleMesh mesh = triangulatePolygon(Polygon{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}, {}}, 0);
    EXPECT_NEAR(std::abs(signedAreaXy(mesh)), 50.0, 1e-6);
}

using Position = std::tuple<float, float, float>;
Position key(const glm::vec3& p) { return {p.x, p.y, p.z}; }

/// Checks closedness (with Floor::Omit: open only along its base), orientation and flat normals of a
/// prism; returns its signed volume (for an open prism exact when its base is at z = 0, where the
/// missing floor contributes nothing).
double checkPrism(const TriangleMesh& mesh, Floor floor) {
    float baseZ_m = std::numeric_limits<float>::max();
    for (const glm::vec3& position : mesh.positions_m) baseZ_m = std::min(baseZ_m, position.z);
    std::vector<float> zOfId;
    // Weld by position: flat shading duplicates vertices, the surface must still close.
    std::map<Position, int> welded;
    std::vector<int> id(mesh.positions_m.size());
    for (std::size_t i = 0; i < mesh.positions_m.size(); ++i) {
        const auto [where, added] = welded.emplace(key(mesh.positions_m[i]), static_cast<int>(welded.size()));
        if (added) zOfId.push_back(mesh.positions_m[i].z);
        id[i] = where->second;
    }
    std::map<std::pair<int, int>, int> directed;
    double volume = 0.0;
    for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
        const std::array<std::uint32_t, 3> v{mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]};
        for (int e = 0; e < 3; ++e) ++directed[{id[v[e]], id[v[(e + 1) % 3]]}];
        const glm::dvec3 a = mesh.positions_m[v[0]], b = mesh.positions_m[v[1]], c = mesh.positions_m[v[2]];
        volume += glm::dot(a, glm::cross(b, c)) / 6.0;
        // The flat normal agrees with the winding.
        const glm::dvec3 faceNormal = glm::normalize(glm::cross(b - a, c - a));
        for (const std::uint32_t corner : v) {
            EXPECT_NEAR(glm::dot(faceNormal, glm::dvec3(mesh.normals[corner])), 1.0, 1e-5);
        }
    }
    for (const auto& [edge, count] : directed) {
        // Manifold and consistently oriented: each directed edge once, its twin once.
        EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second;
        const auto twin = directed.find({edge.second, edge.first});
        const bool alongTheOpenBase =
            floor == Floor::Omit && zOfId[edge.first] == baseZ_m && zOfId[edge.second] == baseZ_m;
        EXPECT_TRUE((twin != directed.end() && twin->second == 1) || alongTheOpenBase)
            << "open edge " << edge.first << "-" << edge.second;
    }
    return volume;
}

double checkClosedPrism(const TriangleMesh& mesh) { return checkPrism(mesh, Floor::Include); }

TEST(BakeExtrude, PrismIsClosedManifoldAndOutward) {
    const Polygon polygon{{{0, 0}, {30, 0}, {30, 10}, {10, 10}, {10, 25}, {0, 25}}, {reversed(rectangle(2, 2, 6, 6))}};
    const TriangleMesh mesh = extrudePolygon(polygon, 2.0, 14.0);
    ASSERT_FALSE(mesh.indices.empty());
    const double volume = checkClosedPrism(mesh);
    EXPECT_NEAR(volume, area_m2(polygon) * 12.0, 1e-6 * area_m2(polygon) * 12.0);
    EXPECT_GT(volume, 0.0);

    bool floor = false, roof = false, wall = false;
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
        const glm::vec3 n = mesh.normals[i];
        if (n == glm::vec3(0, 0, -1)) floor = floor || mesh.positions_m[i].z == 2.0f;
        if (n == glm::vec3(0, 0, 1)) roof = roof || mesh.positions_m[i].z == 14.0f;
        if (n.z == 0.0f) {
            wall = true;
            EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
        }
    }
    EXPECT_TRUE(floor && roof && wall);
}

TEST(BakeExtrude, WallNormalsPointOutward) {
    const TriangleMesh mesh = extrudePolygon(Polygon{rectangle(0, 0, 4, 2), {}}, 0, 3);
    // Outer walls face away from the centre (2, 1).
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
        const glm::vec3 n = mesh.normals[i];
        if (n.z != 0.0f) continue;
        const glm::vec3 fromCentre = mesh.positions_m[i] - glm::vec3(2, 1, mesh.positions_m[i].z);
        EXPECT_GT(glm::dot(n, fromCentre), 0.0f);
    }
    EXPECT_NEAR(checkClosedPrism(mesh), 24.0, 1e-9);
}

TEST(BakeExtrude, TouchingHoleStaysClosed) {
    const Polygon polygon{rectangle(0, 0, 10, 10), {reversed(rectangle(0, 0, 5, 5))}};
    EXPECT_NEAR(checkClosedPrism(extrudePolygon(polygon, 0, 4)), 75.0 * 4.0, 1e-6);
}

const FeatureMesh* find(const std::vector<FeatureMesh>& meshes, FeatureId id) {
    const auto it = std::find_if(meshes.begin(), meshes.end(), [&](const FeatureMesh& m) { return m.id == id; });
    return it == meshes.end() ? nullptr : &*it;
}

TEST(BakeExtrude, WithoutFloorIsOpenOnlyAtItsBase) {
    const Polygon polygon{rectangle(0, 0, 4, 2), {}};
    const TriangleMesh open = extrudePolygon(polygon, 0, 3, Floor::Omit);
    const TriangleMesh closed = extrudePolygon(polygon, 0, 3);
    EXPECT_NEAR(checkPrism(open, Floor::Omit), 24.0, 1e-9);
    EXPECT_EQ(closed.indices.size() - open.indices.size(), 6u);  // the floor's two triangles
    for (const glm::vec3& normal : open.normals) EXPECT_GT(normal.z, -0.5f);  // nothing faces down
}

TEST(BakeMeshes, FlagsMasksAndHeights) {
    const CityModel city = test::outputTestCity();
    const GeneralizedCity generalized = test::outputTestGeneralization();
    const std::vector<FeatureMesh> meshes = bakeMeshes(city, generalized);
    // 2 landmarks + LOA1 (3 blocks, 1 road, 1 water) + LOA2 (1 block, 1 road, 1 water).
    ASSERT_EQ(meshes.size(), 10u);
    for (const FeatureMesh& mesh : meshes) EXPECT_FALSE(mesh.mesh.indices.empty()) << mesh.id;

    const FeatureMesh* tower = find(meshes, 4);
    ASSERT_NE(tower, nullptr);
    EXPECT_EQ(tower->kind, FeatureKind::Landmark);
    EXPECT_TRUE(tower->isLandmark);
    EXPECT_TRUE(tower->isDynamicLandmark);
    EXPECT_EQ(tower->loaMask, loaBit(1) | loaBit(2));
    EXPECT_EQ(tower->cadModel, -1);
    float top = 0.0f;
    for (const glm::vec3& p : tower->mesh.positions_m) top = std::max(top, p.z);
    EXPECT_FLOAT_EQ(top, 80.0f);

    const FeatureMesh* hall = find(meshes, 5);
    ASSERT_NE(hall, nullptr);
    EXPECT_TRUE(hall->isLandmark);
    EXPECT_FALSE(hall->isDynamicLandmark);
    EXPECT_EQ(hall->loaMask, loaBit(1));
    EXPECT_EQ(hall->cadModel, 0);

    for (const FeatureId id : {8u, 9u, 10u, 14u}) {
        const FeatureMesh* block = find(meshes, id);
        ASSERT_NE(block, nullptr);
        EXPECT_EQ(block->kind, FeatureKind::Block);
        EXPECT_FALSE(block->isLandmark);
        EXPECT_FALSE(block->isDynamicLandmark);
        EXPECT_EQ(block->loaMask, id == 14u ? loaBit(2) : loaBit(1));
        checkPrism(block->mesh, Floor::Omit);
    }
    // Block 10 aggregates building 3, whose base is at 2 m: the block stands on it.
    const FeatureMesh* raised = find(meshes, 10);
    float low = 1e9f, high = -1e9f;
    for (const glm::vec3& p : raised->mesh.positions_m) low = std::min(low, p.z), high = std::max(high, p.z);
    EXPECT_FLOAT_EQ(low, 2.0f);
    EXPECT_FLOAT_EQ(high, 20.0f);

    const FeatureMesh* road = find(meshes, 11);
    const FeatureMesh* water = find(meshes, 12);
    ASSERT_TRUE(road && water);
    EXPECT_EQ(road->kind, FeatureKind::Road);
    EXPECT_EQ(water->kind, FeatureKind::Water);
    EXPECT_EQ(road->loaMask, loaBit(0) | loaBit(1));  // the finest LOA's streets are LOA 0's too
    EXPECT_EQ(water->loaMask, loaBit(0) | loaBit(1));
    EXPECT_EQ(find(meshes, 15)->loaMask, loaBit(2));
    for (const glm::vec3& p : road->mesh.positions_m) EXPECT_FLOAT_EQ(p.z, 0.05f);
    for (const glm::vec3& p : water->mesh.positions_m) EXPECT_FLOAT_EQ(p.z, 0.02f);
    EXPECT_NEAR(signedAreaXy(water->mesh), 95.0 * 45.0 - 400.0, 1e-3);  // the island is left out
}

TEST(BakeMeshes, ResultDoesNotDependOnThreads) {
    // Enough features for the parallel path; two bakes must agree exactly and keep the input order.
    const CityModel city = test::outputTestCity();
    GeneralizedCity generalized = test::outputTestGeneralization();
    Loa& loa = generalized.loas[0];
    for (int i = 0; i < 2000; ++i) {
        const double x = (i % 50) * 8.0, y = (i / 50) * 8.0;
        loa.blocks.push_back(Block{static_cast<FeatureId>(100 + i), kNoFeature, 6, {rectangle(x, y, x + 5, y + 3 + i % 4), {}},
                                   5.0 + i % 7, 0.5, 1});
    }
    const std::vector<FeatureMesh> first = bakeMeshes(city, generalized);
    const std::vector<FeatureMesh> second = bakeMeshes(city, generalized);
    ASSERT_EQ(first.size(), second.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
        EXPECT_EQ(first[i].id, second[i].id);
        EXPECT_EQ(first[i].mesh.positions_m, second[i].mesh.positions_m);
        EXPECT_EQ(first[i].mesh.indices, second[i].mesh.indices);
    }
    const FeatureMesh* last = find(first, 2099);
    ASSERT_NE(last, nullptr);
    EXPECT_NEAR(checkPrism(last->mesh, Floor::Omit), 5.0 * (3 + 1999 % 4) * (5.0 + 1999 % 7), 1e-3);
}

/// A terrain over [0, 400] x [0, 200] m: a grid of `step_m` squares, two triangles each, z = x / 10
/// (a slope), with the triangles of squares whose x < 20 m streets and those with y > 180 m water.
TerrainMesh slopeTerrain(double step_m = 20.0) {
    TerrainMesh terrain;
    const int columns = static_cast<int>(400.0 / step_m), rows = static_cast<int>(200.0 / step_m);
    for (int j = 0; j <= rows; ++j)
        for (int i = 0; i <= columns; ++i) terrain.vertices.push_back({i * step_m, j * step_m, i * step_m / 10.0});
    const auto vertex = [&](int i, int j) { return static_cast<std::uint32_t>(j * (columns + 1) + i); };
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < columns; ++i) {
            const GroundClass ground = i * step_m < 20.0 ? GroundClass::Street
                                       : (j + 1) * step_m > 180.0 ? GroundClass::Water : GroundClass::Open;
            terrain.triangles.push_back({vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1)});
            terrain.triangles.push_back({vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1)});
            terrain.classes.insert(terrain.classes.end(), 2, ground);
        }
    }
    return terrain;
}

TEST(BakeTerrain, TilesAndClassesCoverEveryTriangleOnce) {
    const TerrainMesh terrain = slopeTerrain();
    const std::vector<TerrainTileMesh> tiles = bakeTerrain(terrain, 200.0);
    // Tiles x 0..1, y 0 (200 m tiles); street only in tile x 0, water and open in both.
    std::map<std::tuple<int, int, GroundClass>, std::size_t> triangles;
    std::size_t total = 0;
    double area = 0.0;
    for (const TerrainTileMesh& tile : tiles) {
        ASSERT_EQ(tile.mesh.indices.size() % 3, 0u);
        ASSERT_EQ(tile.mesh.normals.size(), tile.mesh.positions_m.size());
        triangles[{tile.tileX, tile.tileY, tile.groundClass}] += tile.mesh.indices.size() / 3;
        total += tile.mesh.indices.size() / 3;
        area += signedAreaXy(tile.mesh);
        for (const glm::vec3& p : tile.mesh.positions_m) {
            EXPECT_NEAR(p.z, p.x / 10.0, 1e-4);  // positions unchanged
            EXPECT_GE(p.x, tile.tileX * 200.0 - 20.0);
            EXPECT_LE(p.x, (tile.tileX + 1) * 200.0 + 20.0);
        }
        // The slope's normal: (-0.1, 0, 1) normalized, upward.
        for (const glm::vec3& n : tile.mesh.normals) EXPECT_NEAR(n.x, -0.1 / std::sqrt(1.01), 1e-5);
    }
    EXPECT_EQ(total, terrain.triangles.size());
    EXPECT_NEAR(area, 400.0 * 200.0, 1e-3);  // counter-clockwise from above, nothing lost
    EXPECT_EQ(tiles.size(), 5u);
    EXPECT_EQ((triangles[{0, 0, GroundClass::Street}]), 2u * 10u);
    EXPECT_EQ((triangles[{0, 0, GroundClass::Water}]), 2u * 9u);
    EXPECT_EQ((triangles[{1, 0, GroundClass::Water}]), 2u * 10u);
    EXPECT_EQ((triangles[{1, 0, GroundClass::Open}]), 2u * 90u);
    EXPECT_TRUE(bakeTerrain(TerrainMesh{}).empty());
}

TEST(BakeTerrain, DropsTrianglesWithBadIndicesOrClasses) {
    TerrainMesh terrain = slopeTerrain();
    terrain.triangles.push_back({0u, 1u, 100000u});
    terrain.classes.push_back(GroundClass::Open);
    terrain.triangles.push_back({0u, 1u, 2u});  // no class
    std::size_t total = 0;
    for (const TerrainTileMesh& tile : bakeTerrain(terrain)) total += tile.mesh.indices.size() / 3;
    EXPECT_EQ(total, terrain.triangles.size() - 2);
}

TEST(BakeMeshes, WithTerrainFlatAreasAreLeftOutAndBlocksStandOnTheirLowestBuilding) {
    CityModel city = test::outputTestCity();
    const GeneralizedCity generalized = test::outputTestGeneralization();
    city.buildings[0].baseZ_m = 3.0;  // both aggregated by block 8
    city.buildings[1].baseZ_m = 7.0;
    city.terrain = slopeTerrain();
    const std::vector<FeatureMesh> meshes = bakeMeshes(city, generalized);
    // 2 landmarks + 3 blocks of LOA1 + 1 of LOA2; no road or water areas.
    ASSERT_EQ(meshes.size(), 6u);
    for (const FeatureMesh& mesh : meshes) {
        EXPECT_NE(mesh.kind, FeatureKind::Road) << mesh.id;
        EXPECT_NE(mesh.kind, FeatureKind::Water) << mesh.id;
    }
    // The lowest base, not the mean (5 m): the downhill walls reach the ground.
    const FeatureMesh* block = find(meshes, 8);
    ASSERT_NE(block, nullptr);
    float low = 1e9f, high = -1e9f;
    for (const glm::vec3& p : block->mesh.positions_m) low = std::min(low, p.z), high = std::max(high, p.z);
    EXPECT_FLOAT_EQ(low, 3.0f);
    EXPECT_FLOAT_EQ(high, 3.0f + 13.5f);
    checkPrism(block->mesh, Floor::Omit);
    // LOA2's block aggregates buildings at 0, 2, 3 and 7 m.
    const FeatureMesh* coarse = find(meshes, 14);
    ASSERT_NE(coarse, nullptr);
    low = 1e9f;
    for (const glm::vec3& p : coarse->mesh.positions_m) low = std::min(low, p.z);
    EXPECT_FLOAT_EQ(low, 0.0f);
}

}  // namespace
}  // namespace cw::generalization
