#include "SceneBaking.h"

#include <cw/core/Error.h>
#include <cw/generalization/polygon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include <glm/gtc/type_ptr.hpp>

namespace cw::app {
namespace {

using generalization::FeatureKind;
using generalization::kNoFeature;

scene::SceneKind sceneKind(FeatureKind kind) {
    switch (kind) {
        case FeatureKind::Building: return scene::SceneKind::Building;
        case FeatureKind::Cell: return scene::SceneKind::Cell;
        case FeatureKind::Block: return scene::SceneKind::Block;
        case FeatureKind::Landmark: return scene::SceneKind::Landmark;
        case FeatureKind::Road: return scene::SceneKind::Road;
        case FeatureKind::Water: return scene::SceneKind::Water;
    }
    return scene::SceneKind::Block;
}

// Where one mesh goes in the scene's shared buffers.
struct MeshSlot {
    std::uint32_t firstVertex = 0;
    std::uint32_t firstIndex = 0;
};

// One mesh to write: a feature's or a terrain tile's.
struct MeshSource {
    const generalization::TriangleMesh* mesh = nullptr;
    std::uint32_t featureId = scene::kSceneNoFeature;
    scene::SceneKind kind = scene::SceneKind::Block;
    std::uint32_t loaMask = 0;
    std::uint32_t flags = 0;   // vertex flags
    std::int32_t cadModel = -1;
    scene::SceneGroundClass groundClass = scene::SceneGroundClass::Open;
};

MeshSource sourceOf(const generalization::FeatureMesh& feature) {
    std::uint32_t flags = 0;
    if (feature.isLandmark) flags |= scene::kVertexLandmark;
    if (feature.isDynamicLandmark) flags |= scene::kVertexDynamicLandmark;
    return {&feature.mesh, feature.id, sceneKind(feature.kind), feature.loaMask, flags, feature.cadModel,
            scene::SceneGroundClass::Open};
}

// Writes one mesh's vertices and indices into its slot and returns its draw range.
scene::SceneMesh writeMesh(const MeshSource& source, MeshSlot slot, scene::SceneData& scene) {
    const auto& mesh = *source.mesh;
    glm::vec3 lower(std::numeric_limits<float>::max());
    glm::vec3 upper(std::numeric_limits<float>::lowest());
    scene::SceneVertex* vertex = scene.vertices.data() + slot.firstVertex;
    for (std::size_t i = 0; i < mesh.positions_m.size(); ++i) {
        const glm::vec3& position = mesh.positions_m[i];
        const glm::vec3& normal = mesh.normals[i];
        *vertex++ = {{position.x, position.y, position.z},
                     scene::packNormalAndFlags(normal.x, normal.y, normal.z, source.flags),
                     source.featureId,
                     {0.0f, 0.0f},
                     0.0f,
                     0u};
        lower = glm::min(lower, position);
        upper = glm::max(upper, position);
    }
    // Facade surfaces index the building's facade, which is the building's feature id.
    if (mesh.surfaces.size() == mesh.positions_m.size() && mesh.uvs_m.size() == mesh.positions_m.size() &&
        mesh.windowU.size() == mesh.positions_m.size() && source.featureId < scene.facades.size()) {
        scene::SceneVertex* textured = scene.vertices.data() + slot.firstVertex;
        for (std::size_t i = 0; i < mesh.positions_m.size(); ++i, ++textured) {
            textured->uv_m[0] = mesh.uvs_m[i].x;
            textured->uv_m[1] = mesh.uvs_m[i].y;
            textured->windowU = mesh.windowU[i];
            textured->surface = scene::packSurface(static_cast<scene::SurfaceKind>(mesh.surfaces[i]), source.featureId);
        }
    }
    // Textured surfaces (CAD models) name their scene material per vertex; uv is in its repeats.
    if (mesh.materials.size() == mesh.positions_m.size() && mesh.uvs_m.size() == mesh.positions_m.size()) {
        scene::SceneVertex* textured = scene.vertices.data() + slot.firstVertex;
        for (std::size_t i = 0; i < mesh.positions_m.size(); ++i, ++textured) {
            if (mesh.materials[i] >= scene.materials.size()) continue;   // no such material: abstract
            textured->uv_m[0] = mesh.uvs_m[i].x;
            textured->uv_m[1] = mesh.uvs_m[i].y;
            textured->surface = scene::packSurface(scene::SurfaceKind::Textured, mesh.materials[i]);
        }
    }
    std::uint32_t* index = scene.indices.data() + slot.firstIndex;
    for (std::uint32_t local : mesh.indices) *index++ = slot.firstVertex + local;
    scene::SceneMesh range{};
    range.featureId = source.featureId;
    range.kind = source.kind;
    range.loaMask = source.loaMask;
    range.firstIndex = slot.firstIndex;
    range.indexCount = static_cast<std::uint32_t>(mesh.indices.size());
    range.cadModel = source.cadModel;
    std::copy_n(&lower.x, 3, range.boundsMin_m);
    std::copy_n(&upper.x, 3, range.boundsMax_m);
    range.groundClass = source.groundClass;
    return range;
}

// All meshes into one vertex and one index buffer. The buffers of a large city are hundreds of MB
// and filling them is bound by first-touch page faults, so two threads fill one half each.
void writeMeshes(const std::vector<MeshSource>& sources, scene::SceneData& scene) {
    std::vector<const MeshSource*> drawn;
    std::vector<MeshSlot> slots;
    MeshSlot end;
    for (const auto& source : sources) {
        if (source.mesh->indices.empty()) continue;
        drawn.push_back(&source);
        slots.push_back(end);
        end.firstVertex += static_cast<std::uint32_t>(source.mesh->positions_m.size());
        end.firstIndex += static_cast<std::uint32_t>(source.mesh->indices.size());
    }
    scene.vertices.resize(end.firstVertex);
    scene.indices.resize(end.firstIndex);
    scene.meshes.resize(drawn.size());
    const auto fill = [&](std::size_t begin, std::size_t stop) {
        for (std::size_t i = begin; i < stop; ++i) scene.meshes[i] = writeMesh(*drawn[i], slots[i], scene);
    };
    const std::size_t half = drawn.size() / 2;
    std::jthread firstHalf(fill, 0, half);
    fill(half, drawn.size());
}

scene::SceneGroundClass sceneGroundClass(generalization::GroundClass groundClass) {
    switch (groundClass) {
        case generalization::GroundClass::Open: return scene::SceneGroundClass::Open;
        case generalization::GroundClass::Street: return scene::SceneGroundClass::Street;
        case generalization::GroundClass::Building: return scene::SceneGroundClass::Building;
        case generalization::GroundClass::Water: return scene::SceneGroundClass::Water;
    }
    return scene::SceneGroundClass::Open;
}

scene::SceneFeature sceneFeature(generalization::FeatureId id, generalization::FeatureId generalizesTo,
                                  FeatureKind kind, int loa, double height_m, glm::dvec2 centroid,
                                  std::uint32_t hierarchyLevel = 0) {
    return {id,
            generalizesTo,
            sceneKind(kind),
            static_cast<std::uint32_t>(loa),
            static_cast<float>(height_m),
            {static_cast<float>(centroid.x), static_cast<float>(centroid.y)},
            hierarchyLevel};
}

}  // namespace

scene::SceneData toSceneData(const generalization::CityModel& city,
                              const generalization::GeneralizedCity& generalized,
                              const std::vector<generalization::FeatureMesh>& meshes,
                              const generalization::CityAsItIs* cityAsItIs, SceneMaterials materials) {
    // A vertex names its facade in 24 bits (scene::packSurface()).
    if (materials.facades.size() > std::size_t{scene::kMaxSurfaceIndex} + 1) {
        throw Error("scene: " + std::to_string(materials.facades.size()) + " buildings, more than the " +
                    std::to_string(scene::kMaxSurfaceIndex + 1) + " facades a scene file holds");
    }
    scene::SceneData scene;
    // The facades and materials first: writeMesh() checks a textured mesh's against them.
    scene.facades = std::move(materials.facades);
    scene.materials = std::move(materials.materials);
    scene.textures = materials.textures;
    scene.albedoTexels = std::move(materials.albedoTexels);
    scene.normalTexels = std::move(materials.normalTexels);
    scene.ormTexels = std::move(materials.ormTexels);
    scene.crs = city.frame.crs;
    scene.origin[0] = city.frame.origin.x;
    scene.origin[1] = city.frame.origin.y;

    // The terrain after the features, its tiles in every LOA's mask: it is the same ground at every
    // LOA, and tiles let culling drop what a view does not see.
    const std::vector<generalization::TerrainTileMesh> terrain = generalization::bakeTerrain(city.terrain);
    std::uint32_t everyLoa = cityAsItIs ? generalization::loaBit(0) : 0u;
    for (const auto& loa : generalized.loas) everyLoa |= generalization::loaBit(loa.level);
    std::vector<MeshSource> sources;
    sources.reserve(meshes.size() + terrain.size() + (cityAsItIs ? cityAsItIs->meshes.size() : 0));
    if (cityAsItIs) {
        for (const auto& feature : cityAsItIs->meshes) sources.push_back(sourceOf(feature));
    }
    for (const auto& feature : meshes) sources.push_back(sourceOf(feature));
    for (const auto& tile : terrain) {
        sources.push_back({&tile.mesh, scene::kSceneNoFeature, scene::SceneKind::Terrain, everyLoa, 0u, -1,
                           sceneGroundClass(tile.groundClass)});
    }
    writeMeshes(sources, scene);

    // The highest hierarchy level each landmark reaches.
    std::vector<std::uint32_t> topLevel(city.buildings.size(), 0);
    for (std::size_t level = 0; level < generalized.hierarchy.levels.size(); ++level) {
        for (std::uint32_t building : generalized.hierarchy.levels[level]) {
            topLevel[building] = static_cast<std::uint32_t>(level);
            scene.hierarchy.push_back({static_cast<std::uint32_t>(level), building});
        }
    }

    if (cityAsItIs) {
        // LOA 0: every source building as it is, generalizing to what the finest LOA makes of it.
        const auto* finest = generalized.loas.empty() ? nullptr : &generalized.loas.front();
        for (const auto& feature : cityAsItIs->meshes) {
            const auto& source = city.buildings[feature.id];
            const auto generalizesTo = finest && feature.id < finest->buildingGeneralizesTo.size()
                                           ? finest->buildingGeneralizesTo[feature.id]
                                           : kNoFeature;
            scene.features.push_back(sceneFeature(feature.id, generalizesTo, FeatureKind::Building, 0, source.height_m,
                                                  generalization::centroidOf(source.footprint)));
        }
        scene.loas.push_back({0u, 0u, static_cast<std::uint32_t>(city.roads.size()), 0u, 0u, 0u, 0u, 0.0f});
    }
    for (std::size_t l = 0; l < generalized.loas.size(); ++l) {
        const auto& loa = generalized.loas[l];
        const auto* next = l + 1 < generalized.loas.size() ? &generalized.loas[l + 1] : nullptr;
        for (const auto& cell : loa.cells) {
            scene.features.push_back(sceneFeature(cell.id, cell.generalizesTo, FeatureKind::Cell, loa.level,
                                                  cell.stats.meanHeight_m, generalization::centroidOf(cell.polygon)));
        }
        for (const auto& block : loa.blocks) {
            scene.features.push_back(sceneFeature(block.id, block.generalizesTo, FeatureKind::Block, loa.level,
                                                  block.height_m, generalization::centroidOf(block.polygon)));
        }
        for (std::uint32_t building : loa.landmarks) {
            const auto& source = city.buildings[building];
            const auto generalizesTo = next ? next->buildingGeneralizesTo[building] : kNoFeature;
            scene.features.push_back(sceneFeature(building, generalizesTo, FeatureKind::Landmark, loa.level,
                                                  source.height_m, generalization::centroidOf(source.footprint),
                                                  topLevel[building]));
        }
        for (const auto* areas : {&loa.roads, &loa.water}) {
            for (const auto& area : *areas) {
                scene.features.push_back(sceneFeature(area.id, kNoFeature, area.kind, loa.level, 0.0,
                                                      generalization::centroidOf(area.polygon)));
            }
        }
        scene.loas.push_back({static_cast<std::uint32_t>(loa.level), static_cast<std::uint32_t>(loa.minRoadWeight),
                              static_cast<std::uint32_t>(loa.streets), static_cast<std::uint32_t>(loa.cells.size()),
                              static_cast<std::uint32_t>(loa.blocks.size()),
                              static_cast<std::uint32_t>(loa.landmarks.size()), static_cast<std::uint32_t>(loa.slivers),
                              static_cast<float>(loa.coverage)});
    }

    for (const auto& landmark : generalized.dynamicLandmarks) {
        scene::SceneDynamicLandmark entry{};
        entry.featureId = landmark.id;
        entry.centre_m[0] = static_cast<float>(landmark.centre.x);
        entry.centre_m[1] = static_cast<float>(landmark.centre.y);
        entry.centre_m[2] = static_cast<float>(landmark.baseZ_m);
        entry.height_m = static_cast<float>(landmark.height_m);
        entry.radius_m = static_cast<float>(landmark.radius_m);
        entry.dStart_m = static_cast<float>(landmark.dStart_m);
        entry.dEnd_m = static_cast<float>(landmark.dEnd_m);
        entry.topLevel = static_cast<std::uint32_t>(landmark.topLevel);
        scene.dynamicLandmarks.push_back(entry);
    }

    for (const auto& model : city.cadModels) {
        scene::SceneCadModel entry{};
        entry.featureId = model.building >= 0 ? static_cast<std::uint32_t>(model.building) : kNoFeature;
        const glm::mat4 single(generalization::cadModelTransform(model));
        std::copy_n(glm::value_ptr(single), 16, entry.T_city_model);
        scene.cadModels.push_back(entry);
        scene.cadModelPaths.push_back(model.path);
    }
    return scene;
}

}  // namespace cw::app
