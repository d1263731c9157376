// LOA 0 facades (facades.h): texture coordinates by seed 001 §3's rules, window columns that fit each
// wall, party walls of row houses, the door toward the street, determinism.

#include <cw/generalization/facades.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "FacadeFixtures.h"

namespace cw::generalization {
namespace {

Road street(std::vector<Point2> line) {
    Road road;
    road.line = std::move(line);
    road.name = "Hauptstraße";
    road.weight = 2;
    return road;
}

using test::box;
using test::flatRoofs;

// The vertices of one wall: those with the given outward normal.
std::vector<std::size_t> wallVertices(const TriangleMesh& mesh, glm::vec3 normal) {
    std::vector<std::size_t> found;
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
        if (glm::length(mesh.normals[i] - normal) < 1e-4f) found.push_back(i);
    }
    return found;
}

struct Range {
    float low = std::numeric_limits<float>::max(), high = std::numeric_limits<float>::lowest();
    void add(float value) { low = std::min(low, value), high = std::max(high, value); }
    float size() const { return high - low; }
};

TEST(Facades, WallCoordinatesRunUpAndToTheRightInMetresWithWholeWindowColumns) {
    CityModel city;
    city.buildings.push_back(box(0.0, 0.0, 10.0, 6.0, 12.0));
    const CityAsItIs loa0 = bakeCityAsItIs(city, flatRoofs(), std::vector<double>{2.5});
    ASSERT_EQ(loa0.meshes.size(), 1u);
    const FeatureMesh& feature = loa0.meshes[0];
    EXPECT_EQ(feature.kind, FeatureKind::Building);
    EXPECT_EQ(feature.loaMask, loaBit(0));
    const TriangleMesh& mesh = feature.mesh;
    ASSERT_EQ(mesh.uvs_m.size(), mesh.positions_m.size());
    ASSERT_EQ(mesh.windowU.size(), mesh.positions_m.size());
    ASSERT_EQ(mesh.surfaces.size(), mesh.positions_m.size());

    // The south wall, seen from the south: U grows to the east (the viewer's right), V is the height.
    const std::vector<std::size_t> south = wallVertices(mesh, {0.0f, -1.0f, 0.0f});
    ASSERT_EQ(south.size(), 4u);
    Range u, windows;
    for (const std::size_t i : south) {
        EXPECT_FLOAT_EQ(mesh.uvs_m[i].y, mesh.positions_m[i].z);
        EXPECT_EQ(mesh.surfaces[i], FacadeSurface::Wall);
        u.add(mesh.uvs_m[i].x);
        windows.add(mesh.windowU[i]);
        for (const std::size_t j : south) {
            if (mesh.positions_m[j].x > mesh.positions_m[i].x) {
                EXPECT_GT(mesh.uvs_m[j].x, mesh.uvs_m[i].x);
            }
        }
    }
    EXPECT_NEAR(u.size(), 10.0f, 1e-4f);       // metres
    EXPECT_NEAR(windows.size(), 4.0f, 1e-4f);  // a 10 m wall with 2.5 m window tiles has 4
    // The 6 m walls: round(6 / 2.5) = 2 columns each; 4 + 2 + 4 + 2 in all.
    const std::vector<std::size_t> east = wallVertices(mesh, {1.0f, 0.0f, 0.0f});
    Range eastWindows;
    for (const std::size_t i : east) eastWindows.add(mesh.windowU[i]);
    EXPECT_NEAR(eastWindows.size(), 2.0f, 1e-4f);
    EXPECT_EQ(loa0.facades[0].windowColumns, 12u);
    EXPECT_EQ(loa0.facades[0].walls, 4u);
    EXPECT_EQ(loa0.facades[0].partyWalls, 0u);
    EXPECT_FLOAT_EQ(loa0.facades[0].wallTop_m, 12.0f);

    // The flat roof: surface Roof, V north, U = V x N east.
    for (const std::size_t i : wallVertices(mesh, {0.0f, 0.0f, 1.0f})) {
        EXPECT_EQ(mesh.surfaces[i], FacadeSurface::Roof);
        EXPECT_FLOAT_EQ(mesh.uvs_m[i].y, mesh.positions_m[i].y);
        EXPECT_FLOAT_EQ(mesh.uvs_m[i].x, mesh.positions_m[i].x);
    }
}

TEST(Facades, PitchedRoofCoordinatesRunUpTheSlope) {
    CityModel city;
    Building house = box(0.0, 0.0, 12.0, 8.0, 6.0);
    house.heightSource = HeightSource::Rule;
    city.buildings.push_back(house);
    const CityAsItIs loa0 = bakeCityAsItIs(city, RoofRules{}, std::vector<double>{2.5});
    ASSERT_EQ(loa0.meshes.size(), 1u);
    const TriangleMesh& mesh = loa0.meshes[0].mesh;
    int roofFaces = 0;
    for (std::size_t i = 0; i < mesh.positions_m.size(); ++i) {
        if (mesh.surfaces[i] != FacadeSurface::Roof) continue;
        ++roofFaces;
        for (std::size_t j = 0; j < mesh.positions_m.size(); ++j) {
            if (j == i || mesh.surfaces[j] != FacadeSurface::Roof || mesh.normals[j] != mesh.normals[i]) continue;
            // Up the slope: higher vertices of the same face have larger V, by the distance along the slope.
            const float rise = mesh.positions_m[j].z - mesh.positions_m[i].z;
            if (rise > 0.01f) {
                const float slope = std::sqrt(1.0f - mesh.normals[i].z * mesh.normals[i].z);
                EXPECT_NEAR(mesh.uvs_m[j].y - mesh.uvs_m[i].y, rise / slope, 1e-3f);
            }
        }
    }
    EXPECT_GT(roofFaces, 0);
    EXPECT_LT(loa0.facades[0].wallTop_m, 6.5f);  // the eaves, not the ridge
}

TEST(Facades, RowHousesHaveNoWindowsOnTheirPartyWallsAndTheDoorFacesTheStreet) {
    CityModel city;
    city.buildings.push_back(box(0.0, 10.0, 8.0, 20.0, 12.0, "osm:w1"));
    city.buildings.push_back(box(8.0, 10.0, 16.0, 20.0, 12.0, "osm:w2"));
    city.roads.push_back(street({{-50.0, 0.0}, {50.0, 0.0}}));  // south of both
    const CityAsItIs loa0 = bakeCityAsItIs(city, flatRoofs(), std::vector<double>{2.5, 2.5});
    ASSERT_EQ(loa0.meshes.size(), 2u);
    for (int b = 0; b < 2; ++b) {
        const TriangleMesh& mesh = loa0.meshes[static_cast<std::size_t>(b)].mesh;
        const FacadeLayout& layout = loa0.facades[static_cast<std::size_t>(b)];
        EXPECT_EQ(layout.partyWalls, 1u) << b;
        const glm::vec3 partyNormal = b == 0 ? glm::vec3(1, 0, 0) : glm::vec3(-1, 0, 0);
        Range party;
        for (const std::size_t i : wallVertices(mesh, partyNormal)) {
            EXPECT_EQ(mesh.surfaces[i], FacadeSurface::PartyWall);
            party.add(mesh.windowU[i]);
        }
        EXPECT_FLOAT_EQ(party.size(), 0.0f);  // no window column
        // The door: one column of the south wall, which faces the street.
        ASSERT_NE(layout.doorColumn, kNoDoor);
        Range south;
        for (const std::size_t i : wallVertices(mesh, {0, -1, 0})) south.add(mesh.windowU[i]);
        EXPECT_GE(static_cast<float>(layout.doorColumn), south.low);
        EXPECT_LT(static_cast<float>(layout.doorColumn), south.high);
        EXPECT_EQ(layout.windowColumns, 3u + 4u + 3u);  // south, far side, north; none on the party wall
    }
}

TEST(Facades, DoorTurnsWithTheStreetAndBakingIsDeterministic) {
    CityModel city;
    for (int i = 0; i < 300; ++i) {
        const double x = 30.0 * (i % 20), y = 30.0 * (i / 20);
        city.buildings.push_back(box(x, y, x + 9.0 + (i % 5), y + 7.0 + (i % 3), 6.0 + (i % 7) * 3.0,
                                     "osm:w" + std::to_string(i)));
    }
    city.roads.push_back(street({{-10.0, -40.0}, {-10.0, 600.0}}));  // west of the first column
    const std::vector<double> widths(city.buildings.size(), 2.5);
    const CityAsItIs a = bakeCityAsItIs(city, RoofRules{}, widths);
    const CityAsItIs b = bakeCityAsItIs(city, RoofRules{}, widths);
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (std::size_t m = 0; m < a.meshes.size(); ++m) {
        const TriangleMesh& x = a.meshes[m].mesh;
        const TriangleMesh& y = b.meshes[m].mesh;
        ASSERT_EQ(x.uvs_m.size(), y.uvs_m.size());
        EXPECT_EQ(std::memcmp(x.uvs_m.data(), y.uvs_m.data(), x.uvs_m.size() * sizeof(glm::vec2)), 0);
        EXPECT_EQ(std::memcmp(x.windowU.data(), y.windowU.data(), x.windowU.size() * sizeof(float)), 0);
        EXPECT_EQ(a.facades[m].doorColumn, b.facades[m].doorColumn);
    }
    // Building 0 stands east of the street: its door is on its west wall.
    const TriangleMesh& first = a.meshes[0].mesh;
    Range west;
    for (std::size_t i = 0; i < first.normals.size(); ++i) {
        if (first.normals[i].x < -0.99f) west.add(first.windowU[i]);
    }
    ASSERT_NE(a.facades[0].doorColumn, kNoDoor);
    EXPECT_GE(static_cast<float>(a.facades[0].doorColumn), west.low);
    EXPECT_LT(static_cast<float>(a.facades[0].doorColumn), west.high);
}

TEST(Facades, Lod2SurfacesAreDrawnAsMeasuredWithFacadesOnTheirWalls) {
    // A 10 x 6 m house with a gable roof from its own surfaces: walls to 6 m, ridge at 9 m along x.
    Building house = box(0.0, 0.0, 10.0, 6.0, 9.0, "citygml:house");
    const auto surface = [](BuildingSurface::Kind kind, std::vector<glm::dvec3> corners) {
        BuildingSurface s;
        s.kind = kind;
        for (const glm::dvec3& c : corners) s.xy.emplace_back(c.x, c.y), s.height_m.push_back(c.z);
        return s;
    };
    using K = BuildingSurface::Kind;
    house.surfaces = {surface(K::Wall, {{0, 0, 0}, {10, 0, 0}, {10, 0, 6}, {0, 0, 6}}),
                      surface(K::Wall, {{10, 0, 0}, {10, 6, 0}, {10, 6, 6}, {10, 3, 9}, {10, 0, 6}}),
                      surface(K::Wall, {{10, 6, 0}, {0, 6, 0}, {0, 6, 6}, {10, 6, 6}}),
                      surface(K::Wall, {{0, 6, 0}, {0, 0, 0}, {0, 0, 6}, {0, 3, 9}, {0, 6, 6}}),
                      surface(K::Roof, {{0, 0, 6}, {10, 0, 6}, {10, 3, 9}, {0, 3, 9}}),
                      surface(K::Roof, {{10, 6, 6}, {0, 6, 6}, {0, 3, 9}, {10, 3, 9}})};
    house.baseZ_m = 2.0;  // on a terrain: the surfaces stand on the base
    CityModel city;
    city.buildings.push_back(house);
    const CityAsItIs loa0 = bakeCityAsItIs(city, flatRoofs(), std::vector<double>{2.5});
    ASSERT_EQ(loa0.meshes.size(), 1u);
    const TriangleMesh& mesh = loa0.meshes[0].mesh;
    float top = -1.0f, bottom = 1e9f;
    for (const glm::vec3& p : mesh.positions_m) top = std::max(top, p.z), bottom = std::min(bottom, p.z);
    EXPECT_FLOAT_EQ(top, 11.0f);   // the ridge, not a flat prism at 11 m everywhere
    EXPECT_FLOAT_EQ(bottom, 2.0f);
    EXPECT_FLOAT_EQ(loa0.facades[0].wallTop_m, 6.0f);  // the eaves
    // Every triangle faces outward: its winding agrees with its normal.
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
        const glm::vec3 a = mesh.positions_m[mesh.indices[t]], b = mesh.positions_m[mesh.indices[t + 1]],
                        c = mesh.positions_m[mesh.indices[t + 2]];
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), mesh.normals[mesh.indices[t]]), 0.0f);
    }
    std::size_t roofVertices = 0;
    for (const FacadeSurface s : mesh.surfaces) roofVertices += s == FacadeSurface::Roof;
    EXPECT_EQ(roofVertices, 8u);
    EXPECT_EQ(loa0.facades[0].windowColumns, 4u + 2u + 4u + 2u);
}

TEST(Facades, LandmarksWearTheirLoa0Facade) {
    CityModel city;
    city.buildings.push_back(box(0.0, 0.0, 10.0, 10.0, 60.0));
    const CityAsItIs loa0 = bakeCityAsItIs(city, flatRoofs(), std::vector<double>{2.5});
    std::vector<FeatureMesh> meshes(1);
    meshes[0].id = 0;
    meshes[0].kind = FeatureKind::Landmark;
    meshes[0].loaMask = loaBit(1) | loaBit(2);
    dressLandmarks(meshes, loa0);
    EXPECT_EQ(meshes[0].mesh.uvs_m.size(), loa0.meshes[0].mesh.uvs_m.size());
    EXPECT_EQ(meshes[0].loaMask, loaBit(1) | loaBit(2));  // its LOAs stay
    EXPECT_FALSE(meshes[0].mesh.surfaces.empty());
}

}  // namespace
}  // namespace cw::generalization
