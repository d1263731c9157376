// Splitting a building's facade into tiles (FacadeTiles.h). Each wall triangle is clipped against
// the rectangles of its floor bands in (window columns, metres above the base): both are affine
// across a wall, so clipping there and interpolating position and metres keeps every vertex on the
// wall and every texture coordinate where the renderer puts it.

#include "output/FacadeTiles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>

namespace cw::generalization {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
// The renderer's tolerance for a full upper floor under the wall top (facades.glsl).
constexpr float kFullFloorSlack_m = 0.01f;
// Pieces thinner than this (a clip along a wall's edge) are dropped.
constexpr float kMinPieceArea_m2 = 1e-6f;

struct Corner {
    glm::vec3 position_m;
    glm::vec2 uv_m;
    float windowU;
};

Corner lerp(const Corner& a, const Corner& b, float t) {
    return {a.position_m + (b.position_m - a.position_m) * t, a.uv_m + (b.uv_m - a.uv_m) * t,
            a.windowU + (b.windowU - a.windowU) * t};
}

// A rectangle in (windowU, V metres) and how its tile's texture runs over it.
struct Region {
    float u0, u1, v0, v1;
    FacadeTile tile;
    float bandBottom_m = 0.0f, bandHeight_m = 1.0f;   // openings: V of the tile's bottom, its height
};

// Keeps the part of `polygon` where sign * (coordinate - limit) >= 0 (one Sutherland-Hodgman step).
void clip(std::vector<Corner>& polygon, std::vector<Corner>& scratch, bool alongU, float limit, float sign) {
    if (!std::isfinite(limit) || polygon.empty()) return;
    scratch.clear();
    const auto inside = [&](const Corner& c) { return sign * ((alongU ? c.windowU : c.uv_m.y) - limit); };
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Corner& a = polygon[i];
        const Corner& b = polygon[(i + 1) % polygon.size()];
        const float da = inside(a), db = inside(b);
        if (da >= 0.0f) scratch.push_back(a);
        if ((da >= 0.0f) != (db >= 0.0f)) scratch.push_back(lerp(a, b, da / (da - db)));
    }
    polygon.swap(scratch);
}

void emit(TriangleMesh& piece, const std::vector<Corner>& polygon, const glm::vec3& normal, const Region* region) {
    if (polygon.size() < 3) return;
    glm::vec3 twiceArea(0.0f);
    for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
        twiceArea += glm::cross(polygon[i].position_m - polygon[0].position_m,
                                polygon[i + 1].position_m - polygon[0].position_m);
    }
    if (0.5f * glm::length(twiceArea) < kMinPieceArea_m2) return;
    const auto first = static_cast<std::uint32_t>(piece.positions_m.size());
    for (const Corner& corner : polygon) {
        piece.positions_m.push_back(corner.position_m);
        piece.normals.push_back(normal);
        if (region == nullptr || region->tile == FacadeTile::Wall || region->tile == FacadeTile::Roof) {
            piece.uvs_m.push_back(corner.uv_m);
        } else {
            piece.uvs_m.push_back({corner.windowU, (corner.uv_m.y - region->bandBottom_m) / region->bandHeight_m});
        }
    }
    for (std::uint32_t i = 1; i + 1 < polygon.size(); ++i) {   // the clipped polygon is convex: a fan
        piece.indices.insert(piece.indices.end(), {first, first + i, first + i + 1});
    }
}

// The bands of a facade with openings, bottom to top (facades.glsl's facadeWall()).
std::vector<Region> regionsOf(const FacadeLayout& layout, const FacadeOpenings& openings) {
    const float ground_m = layout.groundFloor_m, floor_m = layout.floorHeight_m;
    const FacadeTile groundTile = openings.groundWindow ? FacadeTile::GroundWindow : FacadeTile::Wall;
    std::vector<Region> regions;
    if (layout.doorColumn != kNoDoor && openings.door) {
        const auto door = static_cast<float>(layout.doorColumn);
        regions.push_back({-kInfinity, door, -kInfinity, ground_m, groundTile, 0.0f, ground_m});
        const bool lower = openings.doorHeight_m > 0.0f && openings.doorHeight_m < ground_m;
        const float doorTop_m = lower ? openings.doorHeight_m : ground_m;
        regions.push_back({door, door + 1.0f, -kInfinity, doorTop_m, FacadeTile::Door, 0.0f,
                           openings.doorHeight_m > 0.0f ? openings.doorHeight_m : ground_m});
        if (lower) regions.push_back({door, door + 1.0f, doorTop_m, ground_m, FacadeTile::Wall});
        regions.push_back({door + 1.0f, kInfinity, -kInfinity, ground_m, groundTile, 0.0f, ground_m});
    } else {
        regions.push_back({-kInfinity, kInfinity, -kInfinity, ground_m, groundTile, 0.0f, ground_m});
    }
    float top_m = ground_m;
    if (floor_m > 0.0f) {
        const float floors = std::floor((layout.wallTop_m + kFullFloorSlack_m - ground_m) / floor_m);
        if (floors >= 1.0f) {
            top_m = ground_m + floors * floor_m;
            regions.push_back({-kInfinity, kInfinity, ground_m, top_m,
                               openings.upperWindow ? FacadeTile::UpperWindow : FacadeTile::Wall, ground_m, floor_m});
        }
    }
    regions.push_back({-kInfinity, kInfinity, top_m, kInfinity, FacadeTile::Wall});
    return regions;
}

// The convex outline of a run of wall triangles in (metres along, metres up), if the triangles
// tile it exactly (a wall quad, a gable pentagon): clipping one outline instead of its triangles
// halves the pieces a wall is cut into. Empty otherwise.
std::vector<Corner> outline(const std::vector<Corner>& corners, double trianglesArea_m2) {
    std::vector<Corner> points = corners;
    std::sort(points.begin(), points.end(), [](const Corner& a, const Corner& b) {
        return a.uv_m.x < b.uv_m.x || (a.uv_m.x == b.uv_m.x && a.uv_m.y < b.uv_m.y);
    });
    const auto turn = [](const Corner& o, const Corner& a, const Corner& b) {
        return (a.uv_m.x - o.uv_m.x) * (b.uv_m.y - o.uv_m.y) - (a.uv_m.y - o.uv_m.y) * (b.uv_m.x - o.uv_m.x);
    };
    std::vector<Corner> hull;   // Andrew's monotone chain, counter-clockwise in (U, V) as the wall is seen
    for (int pass = 0; pass < 2; ++pass) {
        const std::size_t start = hull.size();
        for (const Corner& point : points) {
            while (hull.size() >= start + 2 && turn(hull[hull.size() - 2], hull.back(), point) <= 0.0f) hull.pop_back();
            hull.push_back(point);
        }
        hull.pop_back();
        std::reverse(points.begin(), points.end());
    }
    double area_m2 = 0.0;
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const glm::vec2 a = hull[i].uv_m, b = hull[(i + 1) % hull.size()].uv_m;
        area_m2 += 0.5 * (static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y);
    }
    if (hull.size() < 3 || std::abs(area_m2 - trianglesArea_m2) > 1e-4 * std::max(1.0, trianglesArea_m2)) return {};
    return hull;
}

void clipInto(FacadeTiles& tiles, const std::vector<Corner>& shape, const glm::vec3& normal,
              const std::vector<Region>& regions, std::vector<Corner>& polygon, std::vector<Corner>& scratch) {
    for (const Region& region : regions) {
        polygon = shape;
        clip(polygon, scratch, true, region.u0, 1.0f);
        clip(polygon, scratch, true, region.u1, -1.0f);
        clip(polygon, scratch, false, region.v0, 1.0f);
        clip(polygon, scratch, false, region.v1, -1.0f);
        emit(tiles.pieces[static_cast<std::size_t>(region.tile)], polygon, normal, &region);
    }
}

}  // namespace

FacadeTiles splitFacade(const TriangleMesh& mesh, const FacadeLayout& layout, const FacadeOpenings& openings) {
    FacadeTiles tiles;
    const std::size_t n = mesh.positions_m.size();
    const bool textured = mesh.uvs_m.size() == n && mesh.windowU.size() == n && mesh.surfaces.size() == n &&
                          mesh.normals.size() == n;
    if (!textured) return tiles;
    const bool anyOpening = openings.groundWindow || openings.upperWindow || openings.door;
    const std::vector<Region> regions = regionsOf(layout, openings);
    // A wall is a run of consecutive vertices with one normal (facades.cpp): its triangles, in order.
    std::vector<std::size_t> runOf(n, 0);
    for (std::size_t v = 1; v < n; ++v) runOf[v] = mesh.normals[v] == mesh.normals[v - 1] ? runOf[v - 1] : v;
    const auto corner = [&](std::uint32_t v) { return Corner{mesh.positions_m[v], mesh.uvs_m[v], mesh.windowU[v]}; };

    std::vector<Corner> polygon, scratch, wall;
    double wallArea_m2 = 0.0;
    std::size_t wallRun = n;
    const auto flushWall = [&] {
        if (wall.empty()) return;
        std::vector<Corner> unique;
        for (const Corner& c : wall) {
            if (std::none_of(unique.begin(), unique.end(), [&](const Corner& u) { return u.uv_m == c.uv_m; })) unique.push_back(c);
        }
        const glm::vec3 normal = mesh.normals[wallRun];
        if (const std::vector<Corner> shape = outline(unique, wallArea_m2); !shape.empty()) {
            clipInto(tiles, shape, normal, regions, polygon, scratch);
        } else {
            for (std::size_t t = 0; t + 2 < wall.size(); t += 3) {
                clipInto(tiles, {wall[t], wall[t + 1], wall[t + 2]}, normal, regions, polygon, scratch);
            }
        }
        wall.clear();
        wallArea_m2 = 0.0;
    };
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t* index = &mesh.indices[t];
        if (index[0] >= n || index[1] >= n || index[2] >= n) continue;
        const std::vector<Corner> triangle{corner(index[0]), corner(index[1]), corner(index[2])};
        const glm::vec3 normal = mesh.normals[index[0]];
        const FacadeSurface surface = mesh.surfaces[index[0]];
        if (surface != FacadeSurface::Wall || !anyOpening) {   // roofs, party walls, plain facades: as they are
            const FacadeTile tile = surface == FacadeSurface::Roof ? FacadeTile::Roof : FacadeTile::Wall;
            emit(tiles.pieces[static_cast<std::size_t>(tile)], triangle, normal, nullptr);
            continue;
        }
        if (runOf[index[0]] != wallRun) flushWall();
        wallRun = runOf[index[0]];
        wall.insert(wall.end(), triangle.begin(), triangle.end());
        const glm::vec2 a = triangle[0].uv_m, b = triangle[1].uv_m, c = triangle[2].uv_m;
        wallArea_m2 += 0.5 * std::abs(static_cast<double>((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)));
    }
    flushWall();
    return tiles;
}

}  // namespace cw::generalization
