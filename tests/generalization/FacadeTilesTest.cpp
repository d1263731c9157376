// splitFacade() (src/output/FacadeTiles.h): the pieces cover the mesh exactly, and each opening
// tile lies in its floor band and window column.

#include "output/FacadeTiles.h"

#include <cw/generalization/facades.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "FacadeFixtures.h"

namespace cw::generalization {
namespace {

using test::box;
using test::flatRoofs;

double area_m2(const TriangleMesh& mesh) {
    double area = 0.0;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::dvec3 a(mesh.positions_m[mesh.indices[t]]), b(mesh.positions_m[mesh.indices[t + 1]]),
            c(mesh.positions_m[mesh.indices[t + 2]]);
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    return area;
}

struct Bounds {
    glm::vec2 low{std::numeric_limits<float>::max()}, high{std::numeric_limits<float>::lowest()};
};
Bounds uvBounds(const TriangleMesh& mesh) {
    Bounds bounds;
    for (const glm::vec2& uv : mesh.uvs_m) bounds.low = glm::min(bounds.low, uv), bounds.high = glm::max(bounds.high, uv);
    return bounds;
}

const TriangleMesh& piece(const FacadeTiles& tiles, FacadeTile tile) { return tiles.pieces[static_cast<std::size_t>(tile)]; }

TEST(FacadeTiles, PiecesCoverTheMeshAndOpeningsStayInTheirBandsAndColumns) {
    CityModel city;
    city.buildings.push_back(box(0.0, 0.0, 10.0, 6.0, 13.5, "osm:w1"));   // ground 4 m, 3 full floors, 0.5 m attic
    const CityAsItIs loa0 = bakeCityAsItIs(city, flatRoofs(), std::vector<double>{2.5});
    ASSERT_EQ(loa0.meshes.size(), 1u);
    const TriangleMesh& mesh = loa0.meshes[0].mesh;
    const FacadeLayout& layout = loa0.facades[0];
    ASSERT_NE(layout.doorColumn, kNoDoor);

    const FacadeTiles tiles = splitFacade(mesh, layout, {true, true, true});
    double total_m2 = 0.0;
    for (const TriangleMesh& p : tiles.pieces) {
        EXPECT_EQ(p.uvs_m.size(), p.positions_m.size());
        EXPECT_EQ(p.normals.size(), p.positions_m.size());
        total_m2 += area_m2(p);
    }
    EXPECT_NEAR(total_m2, area_m2(mesh), 1e-3);
    EXPECT_NEAR(area_m2(piece(tiles, FacadeTile::Roof)), 60.0, 1e-3);
    // The door: one column wide, the ground floor high, in tiles.
    const Bounds door = uvBounds(piece(tiles, FacadeTile::Door));
    EXPECT_NEAR(door.low.x, static_cast<float>(layout.doorColumn), 1e-4f);
    EXPECT_NEAR(door.high.x, static_cast<float>(layout.doorColumn + 1), 1e-4f);
    EXPECT_NEAR(door.low.y, 0.0f, 1e-4f);
    EXPECT_NEAR(door.high.y, 1.0f, 1e-4f);
    // Upper windows: three whole floors, every column (12 in all), starting at the ground floor's top.
    const Bounds upper = uvBounds(piece(tiles, FacadeTile::UpperWindow));
    EXPECT_NEAR(upper.low.y, 0.0f, 1e-4f);
    EXPECT_NEAR(upper.high.y, 3.0f, 1e-4f);
    EXPECT_NEAR(upper.high.x - upper.low.x, 12.0f, 1e-4f);
    EXPECT_NEAR(area_m2(piece(tiles, FacadeTile::UpperWindow)), 32.0 * 9.0, 1e-3);
    // Ground windows: the rest of the ground floor, one column of it taken by the door.
    const double column_m = 10.0 / 4.0;   // the door's wall is a 10 m one: 4 columns
    EXPECT_NEAR(area_m2(piece(tiles, FacadeTile::GroundWindow)), 32.0 * 4.0 - column_m * 4.0, 1e-3);
    // Plain wall: the 0.5 m above the last full floor, in metres.
    EXPECT_NEAR(area_m2(piece(tiles, FacadeTile::Wall)), 32.0 * 0.5, 1e-3);
    EXPECT_NEAR(uvBounds(piece(tiles, FacadeTile::Wall)).low.y, 13.0f, 1e-4f);

    // A door lower than the ground floor: its tile is as high as the door, wall above it.
    const FacadeTiles lowDoor = splitFacade(mesh, layout, {true, true, true, 2.2f});
    EXPECT_NEAR(area_m2(piece(lowDoor, FacadeTile::Door)), column_m * 2.2, 1e-3);
    EXPECT_NEAR(uvBounds(piece(lowDoor, FacadeTile::Door)).high.y, 1.0f, 1e-4f);
    EXPECT_NEAR(area_m2(piece(lowDoor, FacadeTile::Wall)), 32.0 * 0.5 + column_m * (4.0 - 2.2), 1e-3);
}

TEST(FacadeTiles, WithoutOpeningsOrOnPartyWallsTheWallStaysWhole) {
    CityModel city;
    city.buildings.push_back(box(0.0, 0.0, 10.0, 6.0, 12.0, "osm:w1"));
    city.buildings.push_back(box(10.0, 0.0, 20.0, 6.0, 12.0, "osm:w2"));   // shares the east wall
    const CityAsItIs loa0 = bakeCityAsItIs(city, flatRoofs(), std::vector<double>{2.5, 2.5});
    ASSERT_EQ(loa0.meshes.size(), 2u);
    const TriangleMesh& mesh = loa0.meshes[0].mesh;
    ASSERT_EQ(loa0.facades[0].partyWalls, 1u);

    const FacadeTiles plain = splitFacade(mesh, loa0.facades[0], {});
    EXPECT_EQ(piece(plain, FacadeTile::Wall).indices.size() + piece(plain, FacadeTile::Roof).indices.size(),
              mesh.indices.size());
    for (const FacadeTile tile : {FacadeTile::GroundWindow, FacadeTile::UpperWindow, FacadeTile::Door}) {
        EXPECT_TRUE(piece(plain, tile).indices.empty());
    }

    // With openings, the party wall (6 m x 12 m) is plain wall from the ground to the top.
    const FacadeTiles dressed = splitFacade(mesh, loa0.facades[0], {true, true, true});
    const double wallTop_m = 12.0, ground_m = 4.0;
    const double attic_m = wallTop_m - ground_m - std::floor((wallTop_m - ground_m) / 3.0) * 3.0;   // 2 m
    EXPECT_NEAR(area_m2(piece(dressed, FacadeTile::Wall)), 6.0 * 12.0 + (32.0 - 6.0) * attic_m, 1e-3);
    // A building without a wall mesh gives nothing.
    EXPECT_TRUE(splitFacade(TriangleMesh{}, loa0.facades[0], {true, true, true}).pieces[0].indices.empty());
}

}  // namespace
}  // namespace cw::generalization
