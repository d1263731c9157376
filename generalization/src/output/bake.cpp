#include <cw/generalization/bake.h>

#include "output/PolygonTriangulation.h"
#include "output/buildingPrism.h"
#include "parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>
#include <tuple>
#include <utility>

#include <glm/geometric.hpp>

namespace cw::generalization {
namespace {

// Flat areas float a little above the ground so they neither z-fight with it nor with each other:
// roads are drawn over water where a bridge crosses a river.
constexpr float kRoadZ_m = 0.05f;
constexpr float kWaterZ_m = 0.02f;


// Baking is about 4 us per feature; two threads halve it (27k features of a 62k-building city:
// 0.13 s -> 0.065 s measured) and leave the other cores to whatever runs beside it.
constexpr unsigned kBakeThreads = 2;
// Features per work item: large enough that the shared counter is not contended.
constexpr std::size_t kBakeChunk = 64;

void appendFlat(TriangleMesh& mesh, const Triangulation& triangulation, float z_m, bool up) {
    const auto first = static_cast<std::uint32_t>(mesh.positions_m.size());
    const glm::vec3 normal(0.0f, 0.0f, up ? 1.0f : -1.0f);
    for (const Point2& point : triangulation.points) {
        mesh.positions_m.emplace_back(static_cast<float>(point.x), static_cast<float>(point.y), z_m);
        mesh.normals.push_back(normal);
    }
    for (const auto& triangle : triangulation.triangles) {
        // Triangles are counter-clockwise seen from +z; the floor is seen from below.
        mesh.indices.push_back(first + triangle[0]);
        mesh.indices.push_back(first + (up ? triangle[1] : triangle[2]));
        mesh.indices.push_back(first + (up ? triangle[2] : triangle[1]));
    }
}

struct BakeJob {
    FeatureKind kind = FeatureKind::Block;
    const Polygon* polygon = nullptr;
    double baseZ_m = 0.0;
    double topZ_m = 0.0;  ///< flat features: their z
    const Roof* roof = nullptr;  ///< landmark buildings: a pitched roof replaces the flat prism
};

TriangleMesh runJob(const BakeJob& job) {
    if (job.kind == FeatureKind::Road || job.kind == FeatureKind::Water) {
        return triangulatePolygon(*job.polygon, job.topZ_m);
    }
    if (job.roof != nullptr && job.roof->kind != RoofKind::Flat) {
        TriangleMesh roofed = roofedPrism(*job.roof, job.baseZ_m, Floor::Omit);
        if (!roofed.indices.empty()) return roofed;
    }
    return extrudePolygon(*job.polygon, job.baseZ_m, job.topZ_m, Floor::Omit);
}

}  // namespace

TriangleMesh triangulatePolygon(const Polygon& polygon, double z_m) {
    TriangleMesh mesh;
    const Triangulation triangulation = triangulateDomain(polygon, false);
    appendFlat(mesh, triangulation, static_cast<float>(z_m), true);
    return mesh;
}

TriangleMesh extrudePolygon(const Polygon& polygon, double baseZ_m, double topZ_m, Floor floor) {
    TriangleMesh mesh;
    if (!(topZ_m > baseZ_m) || !std::isfinite(baseZ_m) || !std::isfinite(topZ_m)) return mesh;
    const Triangulation triangulation = triangulateDomain(polygon, true);
    if (triangulation.triangles.empty()) return mesh;
    const auto base = static_cast<float>(baseZ_m);
    const auto top = static_cast<float>(topZ_m);
    if (!(top > base)) return mesh;  // collapsed in float

    const std::size_t wallVertices = 4 * triangulation.boundary.size();
    mesh.positions_m.reserve(2 * triangulation.points.size() + wallVertices);
    mesh.normals.reserve(mesh.positions_m.capacity());
    mesh.indices.reserve(6 * triangulation.triangles.size() + 6 * triangulation.boundary.size());
    appendFlat(mesh, triangulation, top, true);
    if (floor == Floor::Include) appendFlat(mesh, triangulation, base, false);

    // Walls come from the triangulation's own boundary rather than the input rings, so each wall's
    // bottom and top edge is exactly an edge of the floor and roof: merged duplicates, split
    // crossings and touching rings all stay closed.
    for (const auto& [from, to] : triangulation.boundary) {
        const Point2 a = triangulation.points[from];
        const Point2 b = triangulation.points[to];
        // The domain lies left of a -> b, so the outward normal points right.
        const glm::dvec2 outward = glm::normalize(glm::dvec2(b.y - a.y, a.x - b.x));
        const glm::vec3 normal(static_cast<float>(outward.x), static_cast<float>(outward.y), 0.0f);
        const auto first = static_cast<std::uint32_t>(mesh.positions_m.size());
        const auto ax = static_cast<float>(a.x), ay = static_cast<float>(a.y);
        const auto bx = static_cast<float>(b.x), by = static_cast<float>(b.y);
        mesh.positions_m.emplace_back(ax, ay, base);
        mesh.positions_m.emplace_back(bx, by, base);
        mesh.positions_m.emplace_back(bx, by, top);
        mesh.positions_m.emplace_back(ax, ay, top);
        for (int i = 0; i < 4; ++i) mesh.normals.push_back(normal);
        for (const std::uint32_t corner : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(first + corner);
    }
    return mesh;
}

std::vector<FeatureMesh> bakeMeshes(const CityModel& city, const GeneralizedCity& generalized,
                                    const RoofRules& roofRules) {
    std::vector<FeatureMesh> meshes;
    std::vector<BakeJob> jobs;

    // Landmarks first, one mesh per building shared by every LOA that shows it.
    std::vector<std::uint32_t> landmarkMask(city.buildings.size(), 0);
    for (const Loa& loa : generalized.loas) {
        if (loa.level < 1 || loa.level > 31) continue;
        for (const std::uint32_t building : loa.landmarks) {
            if (building < landmarkMask.size()) landmarkMask[building] |= loaBit(loa.level);
        }
    }
    std::vector<bool> dynamic(city.buildings.size(), false);
    for (const DynamicLandmark& landmark : generalized.dynamicLandmarks) {
        if (landmark.building < dynamic.size()) dynamic[landmark.building] = true;
    }
    std::vector<bool> isLandmark(city.buildings.size());
    for (std::size_t index = 0; index < city.buildings.size(); ++index) isLandmark[index] = landmarkMask[index] != 0;
    const std::vector<Roof> roofs = chooseRoofs(city, roofRules, isLandmark);
    for (std::uint32_t index = 0; index < city.buildings.size(); ++index) {
        if (landmarkMask[index] == 0) continue;
        const Building& building = city.buildings[index];
        FeatureMesh& feature = meshes.emplace_back();
        feature.id = index;
        feature.kind = FeatureKind::Landmark;
        feature.loaMask = landmarkMask[index];
        feature.isLandmark = true;
        feature.isDynamicLandmark = dynamic[index];
        feature.cadModel = building.cadModel;
        jobs.push_back({FeatureKind::Landmark, &building.footprint, building.baseZ_m,
                        building.baseZ_m + std::max(building.height_m, kMinimumPrismHeight_m), &roofs[index]});
    }

    int finestLevel = std::numeric_limits<int>::max();
    for (const Loa& loa : generalized.loas) {
        if (loa.level >= 1) finestLevel = std::min(finestLevel, loa.level);
    }
    for (const Loa& loa : generalized.loas) {
        const std::uint32_t mask = loa.level >= 1 ? loaBit(loa.level) : 0u;
        // LOA 0 shows its buildings as they are on the streets and water of the finest LOA.
        const std::uint32_t areaMask = loa.level == finestLevel ? mask | loaBit(0) : mask;

        // A block stands on the lowest base of the buildings it aggregates (0 without terrain): on a
        // slope the mean would leave its downhill walls floating.
        std::unordered_map<FeatureId, std::size_t> blockIndex;
        blockIndex.reserve(loa.blocks.size());
        for (std::size_t i = 0; i < loa.blocks.size(); ++i) blockIndex.emplace(loa.blocks[i].id, i);
        std::vector<double> lowestBase(loa.blocks.size(), std::numeric_limits<double>::infinity());
        const std::size_t mapped = std::min(loa.buildingGeneralizesTo.size(), city.buildings.size());
        for (std::size_t building = 0; building < mapped; ++building) {
            const auto found = blockIndex.find(loa.buildingGeneralizesTo[building]);
            if (found == blockIndex.end() || !std::isfinite(city.buildings[building].baseZ_m)) continue;
            lowestBase[found->second] = std::min(lowestBase[found->second], city.buildings[building].baseZ_m);
        }

        for (std::size_t i = 0; i < loa.blocks.size(); ++i) {
            const Block& block = loa.blocks[i];
            const double baseZ_m = std::isfinite(lowestBase[i]) ? lowestBase[i] : 0.0;
            FeatureMesh& feature = meshes.emplace_back();
            feature.id = block.id;
            feature.kind = FeatureKind::Block;
            feature.loaMask = mask;
            jobs.push_back({FeatureKind::Block, &block.polygon, baseZ_m,
                            baseZ_m + std::max(block.height_m, kMinimumPrismHeight_m)});
        }
        if (!city.terrain.empty()) continue;  // the terrain's Street and Water triangles show them
        const std::tuple<const std::vector<Area>*, FeatureKind, float> flatAreas[] = {
            {&loa.roads, FeatureKind::Road, kRoadZ_m}, {&loa.water, FeatureKind::Water, kWaterZ_m}};
        for (const auto& [areas, kind, z_m] : flatAreas) {
            for (const Area& area : *areas) {
                FeatureMesh& feature = meshes.emplace_back();
                feature.id = area.id;
                feature.kind = kind;
                feature.loaMask = areaMask;
                jobs.push_back({kind, &area.polygon, 0.0, z_m});
            }
        }
    }

    // Every job writes only its own slot, so the result does not depend on the schedule.
    const unsigned threads = jobs.size() > 4 * kBakeChunk ? kBakeThreads : 1u;
    parallelFor((jobs.size() + kBakeChunk - 1) / kBakeChunk, threads, [&](std::size_t chunk, unsigned) {
        const std::size_t end = std::min((chunk + 1) * kBakeChunk, jobs.size());
        for (std::size_t i = chunk * kBakeChunk; i < end; ++i) meshes[i].mesh = runJob(jobs[i]);
    });
    return meshes;
}

std::vector<TerrainTileMesh> bakeTerrain(const TerrainMesh& terrain, double tileSize_m) {
    std::vector<TerrainTileMesh> tiles;
    if (terrain.empty() || !(tileSize_m > 0.0)) return tiles;
    const std::size_t vertexCount = terrain.vertices.size();
    const std::size_t triangleCount = std::min(terrain.triangles.size(), terrain.classes.size());
    const auto valid = [&](std::size_t t) {
        const auto& triangle = terrain.triangles[t];
        return triangle[0] < vertexCount && triangle[1] < vertexCount && triangle[2] < vertexCount &&
               static_cast<unsigned>(terrain.classes[t]) <= static_cast<unsigned>(GroundClass::Water);
    };

    // Smooth normals: the sum of the (area-weighted) face normals around each vertex.
    std::vector<glm::dvec3> normals(vertexCount, glm::dvec3(0.0));
    for (std::size_t t = 0; t < triangleCount; ++t) {
        if (!valid(t)) continue;
        const auto& [i0, i1, i2] = terrain.triangles[t];
        const glm::dvec3& a = terrain.vertices[i0];
        const glm::dvec3 face = glm::cross(terrain.vertices[i1] - a, terrain.vertices[i2] - a);
        for (const std::uint32_t i : {i0, i1, i2}) normals[i] += face;
    }

    // Triangles grouped by (tile, class), in a stable order: the bake does not depend on hashing.
    using Key = std::tuple<std::int32_t, std::int32_t, GroundClass>;  // tileY, tileX, class
    std::map<Key, std::vector<std::uint32_t>> groups;
    for (std::size_t t = 0; t < triangleCount; ++t) {
        if (!valid(t)) continue;
        const auto& [i0, i1, i2] = terrain.triangles[t];
        const glm::dvec3 centroid = (terrain.vertices[i0] + terrain.vertices[i1] + terrain.vertices[i2]) / 3.0;
        if (!std::isfinite(centroid.x + centroid.y + centroid.z)) continue;
        const auto tileX = static_cast<std::int32_t>(std::floor(centroid.x / tileSize_m));
        const auto tileY = static_cast<std::int32_t>(std::floor(centroid.y / tileSize_m));
        groups[{tileY, tileX, terrain.classes[t]}].push_back(static_cast<std::uint32_t>(t));
    }

    std::vector<std::uint32_t> local(vertexCount, 0xffffffffu);  // terrain vertex -> tile vertex
    for (const auto& [key, triangles] : groups) {
        TerrainTileMesh& tile = tiles.emplace_back();
        tile.tileY = std::get<0>(key);
        tile.tileX = std::get<1>(key);
        tile.groundClass = std::get<2>(key);
        TriangleMesh& mesh = tile.mesh;
        std::vector<std::uint32_t> used;
        for (const std::uint32_t t : triangles) {
            for (const std::uint32_t vertex : terrain.triangles[t]) {
                if (local[vertex] == 0xffffffffu) {
                    local[vertex] = static_cast<std::uint32_t>(mesh.positions_m.size());
                    used.push_back(vertex);
                    mesh.positions_m.emplace_back(terrain.vertices[vertex]);
                    const double length = glm::length(normals[vertex]);
                    mesh.normals.emplace_back(length > 0.0 ? glm::vec3(normals[vertex] / length) : glm::vec3(0, 0, 1));
                }
                mesh.indices.push_back(local[vertex]);
            }
        }
        for (const std::uint32_t vertex : used) local[vertex] = 0xffffffffu;
    }
    return tiles;
}

}  // namespace cw::generalization
