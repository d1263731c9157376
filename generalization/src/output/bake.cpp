#include <cw/generalization/bake.h>

#include "output/PolygonTriangulation.h"
#include "parallel.h"

#include <algorithm>
#include <cmath>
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

// A block or landmark without a usable height still stands for built-up area; a low prism keeps it
// visible and closed instead of dropping it.
constexpr double kMinimumPrismHeight_m = 0.5;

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
};

TriangleMesh runJob(const BakeJob& job) {
    if (job.kind == FeatureKind::Road || job.kind == FeatureKind::Water) {
        return triangulatePolygon(*job.polygon, job.topZ_m);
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

std::vector<FeatureMesh> bakeMeshes(const CityModel& city, const GeneralizedCity& generalized) {
    std::vector<FeatureMesh> meshes;
    std::vector<BakeJob> jobs;

    // Landmarks first, one mesh per building shared by every LOA that shows it.
    std::vector<std::uint32_t> landmarkMask(city.buildings.size(), 0);
    for (const Loa& loa : generalized.loas) {
        if (loa.level < 1 || loa.level > 32) continue;
        for (const std::uint32_t building : loa.landmarks) {
            if (building < landmarkMask.size()) landmarkMask[building] |= 1u << (loa.level - 1);
        }
    }
    std::vector<bool> dynamic(city.buildings.size(), false);
    for (const DynamicLandmark& landmark : generalized.dynamicLandmarks) {
        if (landmark.building < dynamic.size()) dynamic[landmark.building] = true;
    }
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
                        building.baseZ_m + std::max(building.height_m, kMinimumPrismHeight_m)});
    }

    for (const Loa& loa : generalized.loas) {
        const std::uint32_t mask = loa.level >= 1 && loa.level <= 32 ? 1u << (loa.level - 1) : 0u;

        // A block stands on the mean base of the buildings it aggregates (0 without terrain).
        std::unordered_map<FeatureId, std::size_t> blockIndex;
        blockIndex.reserve(loa.blocks.size());
        for (std::size_t i = 0; i < loa.blocks.size(); ++i) blockIndex.emplace(loa.blocks[i].id, i);
        std::vector<std::pair<double, std::uint32_t>> baseSum(loa.blocks.size(), {0.0, 0});
        const std::size_t mapped = std::min(loa.buildingGeneralizesTo.size(), city.buildings.size());
        for (std::size_t building = 0; building < mapped; ++building) {
            const auto found = blockIndex.find(loa.buildingGeneralizesTo[building]);
            if (found == blockIndex.end()) continue;
            baseSum[found->second].first += city.buildings[building].baseZ_m;
            ++baseSum[found->second].second;
        }

        for (std::size_t i = 0; i < loa.blocks.size(); ++i) {
            const Block& block = loa.blocks[i];
            const double baseZ_m = baseSum[i].second > 0 ? baseSum[i].first / baseSum[i].second : 0.0;
            FeatureMesh& feature = meshes.emplace_back();
            feature.id = block.id;
            feature.kind = FeatureKind::Block;
            feature.loaMask = mask;
            jobs.push_back({FeatureKind::Block, &block.polygon, baseZ_m,
                            baseZ_m + std::max(block.height_m, kMinimumPrismHeight_m)});
        }
        const std::tuple<const std::vector<Area>*, FeatureKind, float> flatAreas[] = {
            {&loa.roads, FeatureKind::Road, kRoadZ_m}, {&loa.water, FeatureKind::Water, kWaterZ_m}};
        for (const auto& [areas, kind, z_m] : flatAreas) {
            for (const Area& area : *areas) {
                FeatureMesh& feature = meshes.emplace_back();
                feature.id = area.id;
                feature.kind = kind;
                feature.loaMask = mask;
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

}  // namespace cw::generalization
