// buildWatertightMesh(): terrain + building prisms + skirt + bottom as one closed 2-manifold.
//
// The terrain triangulation already has the footprints as edges (buildTerrain's constraints), so a
// building area is a set of whole terrain triangles. The mesh is then built by construction:
// - building triangles are lifted to the roof, every edge between a building and a ground triangle
//   gets a vertical wall from the terrain's two heights up to the roof, so walls meet the terrain
//   exactly (no gap, no floating) and the roof exactly;
// - building areas that share an edge form one group with one roof height (the area-weighted mean of
//   their buildings' tops, at least 1 m above the group's highest ground): touching OSM buildings
//   (shared walls) would otherwise need walls between roofs of different heights;
// - a vertex where two building areas meet at a point only would be a non-manifold vertex; the ground
//   triangles around it join the building (repeated until no such vertex is left);
// - the domain is the rectangle of buildTerrain; its border gets skirt walls down to a flat bottom
//   10 m below the lowest terrain point, fanned from the bottom's centre.
// Orientation: terrain and roofs counter-clockwise from above, every other face is made to run each
// shared edge opposite to its neighbour, so the whole is consistently oriented outwards.

#include <cw/generalization/terrain.h>

#include "geometry/predicates.h"
#include "terrain/PolygonIndex.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace cw::generalization {
namespace {

constexpr double kBottomDepth_m = 10.0;
constexpr double kMinWallHeight_m = 1.0;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

/// Removes the vertices no triangle uses and renumbers the triangles: a terrain vertex inside a
/// building group is replaced by its roof copy, and the files should carry the surface only.
void dropUnusedVertices(ClosedMesh& mesh) {
    std::vector<std::uint32_t> renumbered(mesh.vertices.size(), kNone);
    for (const auto& triangle : mesh.triangles)
        for (const std::uint32_t v : triangle) renumbered[v] = 0;
    std::vector<glm::dvec3> used;
    used.reserve(mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        if (renumbered[v] == kNone) continue;
        renumbered[v] = static_cast<std::uint32_t>(used.size());
        used.push_back(mesh.vertices[v]);
    }
    for (auto& triangle : mesh.triangles)
        for (std::uint32_t& v : triangle) v = renumbered[v];
    mesh.vertices = std::move(used);
}

std::uint32_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

}  // namespace

ClosedMesh buildWatertightMesh(const CityModel& city) {
    const TerrainMesh& terrain = city.terrain;
    if (terrain.empty()) throw std::invalid_argument("generalization::buildWatertightMesh(): the city has no terrain");
    const std::size_t vertexCount = terrain.vertices.size(), triangleCount = terrain.triangles.size();

    // Edge -> the (one or two) triangles on it; vertex -> its triangles.
    std::unordered_map<std::uint64_t, std::array<std::uint32_t, 2>> edges;
    edges.reserve(triangleCount * 2);
    std::vector<std::vector<std::uint32_t>> fans(vertexCount);
    for (std::uint32_t t = 0; t < triangleCount; ++t) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = terrain.triangles[t][k], b = terrain.triangles[t][(k + 1) % 3];
            auto [entry, fresh] = edges.try_emplace(edgeKey(a, b), std::array<std::uint32_t, 2>{t, kNone});
            if (!fresh) entry->second[1] = t;
            fans[a].push_back(t);
        }
    }
    const auto neighbour = [&](std::uint32_t t, std::uint32_t a, std::uint32_t b) {
        const auto& pair = edges.at(edgeKey(a, b));
        return pair[0] == t ? pair[1] : pair[0];
    };

    std::vector<bool> built(triangleCount);
    for (std::size_t t = 0; t < triangleCount; ++t) built[t] = terrain.classes[t] == GroundClass::Building;
    // Pinch vertices (more than two building/ground boundary edges) and building triangles on the
    // domain border, until none is left.
    std::vector<bool> onBorder(vertexCount, false);
    for (const auto& [key, pair] : edges) {
        if (pair[1] == kNone) onBorder[key >> 32] = onBorder[key & 0xffffffffu] = true;
    }
    for (bool changed = true; changed;) {
        changed = false;
        for (std::uint32_t v = 0; v < vertexCount; ++v) {
            const auto& fan = fans[v];
            if (std::none_of(fan.begin(), fan.end(), [&](std::uint32_t t) { return built[t]; })) continue;
            if (onBorder[v]) {
                for (std::uint32_t t : fan) changed = changed || built[t], built[t] = false;
                continue;
            }
            int boundaryEdges = 0;
            for (std::uint32_t t : fan) {
                const auto& tri = terrain.triangles[t];
                const int k = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
                // The fan edge leaving v in t; each fan edge is counted once, from the triangle it leads.
                const std::uint32_t other = neighbour(t, v, tri[(k + 1) % 3]);
                if (other != kNone && built[t] != built[other]) ++boundaryEdges;
            }
            if (boundaryEdges > 2) {
                for (std::uint32_t t : fan) built[t] = true;
                changed = true;
            }
        }
    }

    // Groups and their roof heights.
    std::vector<std::uint32_t> parent(triangleCount);
    std::iota(parent.begin(), parent.end(), 0u);
    for (const auto& [key, pair] : edges) {
        if (pair[1] != kNone && built[pair[0]] && built[pair[1]]) parent[findRoot(parent, pair[0])] = findRoot(parent, pair[1]);
    }
    std::vector<const Polygon*> footprints;
    for (const Building& building : city.buildings) footprints.push_back(&building.footprint);
    const detail::PolygonIndex index(footprints);
    std::unordered_map<std::uint32_t, std::array<double, 3>> groups;  // root -> sum(area * top), sum(area), max ground
    std::vector<std::uint32_t> containing;
    for (std::uint32_t t = 0; t < triangleCount; ++t) {
        if (!built[t]) continue;
        const auto& tri = terrain.triangles[t];
        const glm::dvec3 a = terrain.vertices[tri[0]], b = terrain.vertices[tri[1]], c = terrain.vertices[tri[2]];
        auto& group = groups.try_emplace(findRoot(parent, t), std::array<double, 3>{0.0, 0.0, -1e300}).first->second;
        group[2] = std::max({group[2], a.z, b.z, c.z});
        const double area = 0.5 * std::abs(geometry::orientation(Point2(a), Point2(b), Point2(c)));
        index.containing(Point2((a + b + c) / 3.0), containing);
        double top = -std::numeric_limits<double>::infinity();
        for (std::uint32_t i : containing) top = std::max(top, city.buildings[i].baseZ_m + city.buildings[i].height_m);
        if (std::isfinite(top)) group[0] += area * top, group[1] += area;
    }

    ClosedMesh mesh;
    mesh.buildingGroups = groups.size();
    mesh.vertices = terrain.vertices;
    std::vector<std::uint32_t> roofVertex(vertexCount, kNone);
    const auto roofOf = [&](std::uint32_t v, double z) {
        if (roofVertex[v] == kNone) {
            roofVertex[v] = static_cast<std::uint32_t>(mesh.vertices.size());
            mesh.vertices.emplace_back(terrain.vertices[v].x, terrain.vertices[v].y, z);
        }
        return roofVertex[v];
    };
    const auto roofZ = [&](std::uint32_t t) {
        const auto& group = groups.at(findRoot(parent, t));
        const double mean = group[1] > 0.0 ? group[0] / group[1] : group[2];
        return std::max(mean, group[2] + kMinWallHeight_m);
    };

    double minZ = std::numeric_limits<double>::infinity();
    glm::dvec2 low(std::numeric_limits<double>::infinity()), high(-std::numeric_limits<double>::infinity());
    for (const glm::dvec3& v : terrain.vertices) {
        minZ = std::min(minZ, v.z);
        low = glm::min(low, glm::dvec2(v));
        high = glm::max(high, glm::dvec2(v));
    }
    const double bottomZ = minZ - kBottomDepth_m;
    std::vector<std::uint32_t> bottomVertex(vertexCount, kNone);
    const auto bottomOf = [&](std::uint32_t v) {
        if (bottomVertex[v] == kNone) {
            bottomVertex[v] = static_cast<std::uint32_t>(mesh.vertices.size());
            mesh.vertices.emplace_back(terrain.vertices[v].x, terrain.vertices[v].y, bottomZ);
        }
        return bottomVertex[v];
    };
    const auto centre = static_cast<std::uint32_t>(mesh.vertices.size());
    mesh.vertices.emplace_back(0.5 * (low.x + high.x), 0.5 * (low.y + high.y), bottomZ);

    for (std::uint32_t t = 0; t < triangleCount; ++t) {
        const auto& tri = terrain.triangles[t];
        if (built[t]) {
            const double z = roofZ(t);
            mesh.triangles.push_back({roofOf(tri[0], z), roofOf(tri[1], z), roofOf(tri[2], z)});
            continue;
        }
        mesh.triangles.push_back(tri);
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
            const std::uint32_t other = neighbour(t, a, b);
            if (other == kNone) {  // domain border: skirt down to the bottom, bottom fan from the centre
                const std::uint32_t ab = bottomOf(a), bb = bottomOf(b);
                mesh.triangles.push_back({b, a, ab});
                mesh.triangles.push_back({b, ab, bb});
                mesh.triangles.push_back({centre, bb, ab});
            } else if (built[other]) {  // a wall from this ground edge up to the other side's roof
                const double z = roofZ(other);
                const std::uint32_t at = roofOf(a, z), bt = roofOf(b, z);
                mesh.triangles.push_back({b, a, at});
                mesh.triangles.push_back({b, at, bt});
            }
        }
    }
    dropUnusedVertices(mesh);
    return mesh;
}

}  // namespace cw::generalization
