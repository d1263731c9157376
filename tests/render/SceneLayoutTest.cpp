#include <cw/render/FrustumCulling.h>
#include <cw/render/SceneLayout.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

namespace cw::render {
namespace {

constexpr std::uint32_t kLoa1 = scene::loaBit(1);
constexpr std::uint32_t kLoa2 = scene::loaBit(2);
constexpr std::uint32_t kBoth = kLoa1 | kLoa2;
constexpr std::uint32_t kSharedLandmark = 5000;
constexpr std::uint32_t kStaticLandmark = 5001;
constexpr std::uint32_t kDynamicLandmark = 6000;

// A closed box of 12 triangles whose vertices carry featureId, with its baked bounds.
void addBox(scene::SceneData& data, std::uint32_t featureId, scene::SceneKind kind, std::uint32_t loaMask, glm::vec3 lo,
            glm::vec3 hi, std::uint32_t flags = 0) {
    const auto first = static_cast<std::uint32_t>(data.vertices.size());
    for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y, (corner & 4) ? hi.z : lo.z);
        data.vertices.push_back({{p.x, p.y, p.z}, scene::packNormalAndFlags(0.0f, 0.0f, 1.0f, flags), featureId, {0.0f, 0.0f}, 0.0f, 0u});
    }
    static constexpr std::uint32_t kFaces[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                                 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    const auto firstIndex = static_cast<std::uint32_t>(data.indices.size());
    for (const std::uint32_t corner : kFaces) data.indices.push_back(first + corner);
    data.meshes.push_back({featureId, kind, loaMask, firstIndex, 36u, -1, {lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z}, scene::SceneGroundClass::Open});
}

// LOA 1: an 8 x 8 grid of blocks 100 m apart (ids 1000 + 8 j + i, x and y in [100 i + 10, 100 i + 90],
// 20 m high) and 8 roads along y = 100 j (ids 3000 + j). LOA 2: a 4 x 4 grid of blocks 200 m apart
// (ids 2000 + 4 j + i) and a lake (4000). Both: a landmark at (420, 420) (5000), and east of the grid
// a static landmark (5001) and a dynamic one (6000, scale up to 2, radius 10 m).
scene::SceneData gridScene() {
    scene::SceneData data;
    for (int j = 0; j < 8; ++j) {
        for (int i = 0; i < 8; ++i) {
            addBox(data, 1000u + 8u * j + i, scene::SceneKind::Block, kLoa1, {100.0f * i + 10, 100.0f * j + 10, 0},
                   {100.0f * i + 90, 100.0f * j + 90, 20});
        }
        addBox(data, 3000u + j, scene::SceneKind::Road, kLoa1, {0, 100.0f * j - 2, 0}, {800, 100.0f * j + 2, 0.1f});
    }
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            addBox(data, 2000u + 4u * j + i, scene::SceneKind::Block, kLoa2, {200.0f * i + 10, 200.0f * j + 10, 0},
                   {200.0f * i + 190, 200.0f * j + 190, 15});
        }
    }
    addBox(data, 4000u, scene::SceneKind::Water, kLoa2, {600, 600, 0}, {800, 800, 0.1f});
    addBox(data, kSharedLandmark, scene::SceneKind::Landmark, kBoth, {400, 400, 0}, {440, 440, 80}, scene::kVertexLandmark);
    addBox(data, kStaticLandmark, scene::SceneKind::Landmark, kBoth, {1490, 590, 0}, {1510, 610, 50}, scene::kVertexLandmark);
    addBox(data, kDynamicLandmark, scene::SceneKind::Landmark, kBoth, {1490, 290, 0}, {1510, 310, 50},
           scene::kVertexLandmark | scene::kVertexDynamicLandmark);
    data.loas.push_back({1u, 1u, 8u, 0u, 64u, 3u, 0u, 0.5f});
    data.loas.push_back({2u, 2u, 4u, 0u, 16u, 3u, 0u, 0.4f});
    // dStart 100, dEnd 500: largest scale 1 + 400 / 400 = 2.
    data.dynamicLandmarks.push_back({kDynamicLandmark, {1500, 300, 0}, 50.0f, 10.0f, 100.0f, 500.0f, 1u, 0u, {}});
    return data;
}

scene::SceneFile sceneFile(const scene::SceneData& data) {
    return scene::SceneFile::fromBytes(scene::encodeScene(data), "memory");
}

SceneTables tablesOf(const scene::SceneData& data) {
    return {data.vertices, data.indices, data.meshes, data.loas, data.dynamicLandmarks};
}

using Triangle = std::array<std::uint32_t, 3>;

std::multiset<Triangle> trianglesOf(std::span<const std::uint32_t> indices) {
    std::multiset<Triangle> triangles;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) triangles.insert({indices[i], indices[i + 1], indices[i + 2]});
    return triangles;
}

// Looking straight down (-z) at the city rectangle [x0, x1] x [y0, y1].
glm::dmat4 topDownOrtho(double x0, double x1, double y0, double y1) {
    const glm::dmat4 view = glm::lookAt(glm::dvec3(0, 0, 1000), glm::dvec3(0, 0, 0), glm::dvec3(0, 1, 0));
    return glm::ortho(x0, x1, y0, y1, 1.0, 2000.0) * view;
}

// A view from 500 m above (50, 50) straight down, seeing 55 m either side at the ground: block 1000
// (x, y in [10, 90]) and the roads at y = 0 and y = 100, but not block 1001 (x from 110).
const glm::dmat4 kDownView = glm::lookAt(glm::dvec3(50, 50, 500), glm::dvec3(50, 50, 0), glm::dvec3(0, 1, 0));
const double kDownFov_rad = 2.0 * std::atan(55.0 / 500.0);
const std::set<std::uint32_t> kDownViewLoa1{1000u, 3000u, 3001u};

// Reversed-Z infinite-far perspective for glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE): z_clip = near,
// w_clip = -z_eye, so depth = near / distance, 1 at the near plane and 0 at infinity.
glm::dmat4 reversedInfinitePerspective(double fovy_rad, double aspect, double near_m) {
    const double f = 1.0 / std::tan(0.5 * fovy_rad);
    glm::dmat4 projection(0.0);
    projection[0][0] = f / aspect;
    projection[1][1] = f;
    projection[2][3] = -1.0;
    projection[3][2] = near_m;
    return projection;
}

// The feature ids whose triangles the commands draw (every triangle of a feature or none: clusters
// hold whole meshes), checking that each command's material is its features' material.
std::set<std::uint32_t> drawnFeatures(const SceneLayout& layout, const scene::SceneData& data,
                                      const std::vector<DrawCommand>& commands) {
    std::map<std::uint32_t, Material> materials;
    for (const scene::SceneMesh& mesh : data.meshes) {
        materials[mesh.featureId] = materialOf(mesh.kind, scene::vertexFlags(data.vertices[data.indices[mesh.firstIndex]].normalAndFlags));
    }
    std::set<std::uint32_t> features;
    for (const DrawCommand& command : commands) {
        EXPECT_EQ(command.instanceCount, 1u);
        EXPECT_EQ(command.baseVertex, 0);
        EXPECT_LE(std::uint64_t{command.firstIndex} + command.count, layout.indices().size());
        for (std::uint32_t i = command.firstIndex; i < command.firstIndex + command.count; ++i) {
            const std::uint32_t feature = data.vertices[layout.indices()[i]].featureId;
            features.insert(feature);
            EXPECT_EQ(static_cast<std::uint32_t>(materials.at(feature)), command.baseInstance) << "feature " << feature;
        }
    }
    return features;
}

// The level's clusters that intersect any of the volumes, one by one without the BVH.
std::set<std::uint32_t> bruteForceVisible(const SceneLayout& layout, std::uint32_t level,
                                          std::span<const glm::dmat4> clip_city, ClipDepth depth) {
    std::set<std::uint32_t> visible;
    for (const std::uint32_t c : layout.bvhClusters(level)) {
        for (const glm::dmat4& clip : clip_city) {
            if (classify(frustumPlanes(clip, depth), layout.clusters()[c].cullBounds_m) != Containment::Outside) {
                visible.insert(c);
            }
        }
    }
    return visible;
}

std::set<std::uint32_t> clustersOf(const SceneLayout& layout, const std::vector<DrawCommand>& commands) {
    std::set<std::uint32_t> clusters;
    for (std::uint32_t c = 0; c < layout.clusters().size(); ++c) {
        const Cluster& cluster = layout.clusters()[c];
        for (const DrawCommand& command : commands) {
            if (cluster.firstIndex >= command.firstIndex && cluster.firstIndex < command.firstIndex + command.count) {
                EXPECT_LE(cluster.firstIndex + cluster.indexCount, command.firstIndex + command.count);
                clusters.insert(c);
            }
        }
    }
    return clusters;
}

TEST(SceneLayout, MaterialFollowsKindAndDynamicFlag) {
    EXPECT_EQ(materialOf(scene::SceneKind::Landmark, scene::kVertexLandmark), Material::Landmark);
    EXPECT_EQ(materialOf(scene::SceneKind::Landmark, scene::kVertexLandmark | scene::kVertexDynamicLandmark), Material::DynamicLandmark);
    EXPECT_EQ(materialOf(scene::SceneKind::Block, scene::kVertexDynamicLandmark), Material::Block);
    EXPECT_EQ(materialOf(scene::SceneKind::Road, 0), Material::Road);
    EXPECT_EQ(materialOf(scene::SceneKind::Water, 0), Material::Water);
    EXPECT_EQ(materialOf(scene::SceneKind::Cell, 0), Material::Cell);
    EXPECT_EQ(materialOf(scene::SceneKind::Building, 0), Material::Building);
    EXPECT_EQ(static_cast<std::uint32_t>(Material::Building), 6u);
    EXPECT_EQ(materialOf(scene::SceneKind::Terrain, 0, scene::SceneGroundClass::Open), Material::TerrainOpen);
    EXPECT_EQ(materialOf(scene::SceneKind::Terrain, 0, scene::SceneGroundClass::Street), Material::TerrainStreet);
    EXPECT_EQ(materialOf(scene::SceneKind::Terrain, 0, scene::SceneGroundClass::Building), Material::TerrainBuilding);
    EXPECT_EQ(materialOf(scene::SceneKind::Terrain, 0, scene::SceneGroundClass::Water), Material::TerrainWater);
    EXPECT_EQ(static_cast<std::uint32_t>(Material::TerrainWater), 11u);  // gbuffer.frag.glsl kMaterialColour
}

TEST(SceneLayout, EmptyLayoutsHaveNothing) {
    const SceneLayout layouts[] = {SceneLayout(), buildSceneLayout(SceneTables{})};
    for (const SceneLayout& layout : layouts) {
        EXPECT_TRUE(layout.indices().empty());
        EXPECT_TRUE(layout.clusters().empty());
        EXPECT_TRUE(layout.loaLevels().empty());
        EXPECT_TRUE(layout.bounds().empty());
        for (const std::uint32_t level : {0u, 1u, 32u, 33u}) {
            EXPECT_TRUE(layout.bvhNodes(level).empty());
            EXPECT_EQ(layout.triangles(level), 0u);
            EXPECT_EQ(layout.clusterCount(level), 0u);
        }
        std::vector<DrawCommand> commands(3);
        const glm::dmat4 clip(1.0);
        EXPECT_EQ(cullLoa(layout, 1, std::span(&clip, 1), commands).clustersVisible, 0u);
        EXPECT_TRUE(commands.empty());
    }
}

TEST(SceneLayout, KeepsEveryTriangleOnceInClustersOfOnePartition) {
    const scene::SceneData data = gridScene();
    const scene::SceneFile file = sceneFile(data);
    for (const std::uint32_t target : {12u, 30u, 100u, 8192u}) {
        SCOPED_TRACE("target " + std::to_string(target));
        const SceneLayout layout = buildSceneLayout(file, {.targetClusterTriangles = target});
        EXPECT_EQ(layout.skippedMeshes(), 0u);
        ASSERT_EQ(layout.indices().size(), data.indices.size());
        EXPECT_EQ(trianglesOf(layout.indices()), trianglesOf(data.indices));
        EXPECT_EQ(layout.triangles(), data.indices.size() / 3);

        // Clusters tile the buffer in order and each holds exactly its meshes' ranges, all of one
        // material and one LOA mask; every mesh is in one cluster.
        std::uint32_t nextIndex = 0;
        std::uint32_t nextMesh = 0;
        std::vector<int> seen(data.meshes.size(), 0);
        for (const Cluster& cluster : layout.clusters()) {
            EXPECT_EQ(cluster.firstIndex, nextIndex);
            EXPECT_EQ(cluster.firstMesh, nextMesh);
            EXPECT_EQ(cluster.indexCount, 3 * cluster.triangleCount);
            EXPECT_TRUE(cluster.triangleCount <= target || cluster.meshCount == 1);
            std::uint32_t at = cluster.firstIndex;
            for (std::uint32_t k = cluster.firstMesh; k < cluster.firstMesh + cluster.meshCount; ++k) {
                const std::uint32_t m = layout.meshOrder()[k];
                const scene::SceneMesh& mesh = data.meshes[m];
                ++seen[m];
                EXPECT_EQ(mesh.loaMask, cluster.loaMask);
                EXPECT_EQ(materialOf(mesh.kind, scene::vertexFlags(data.vertices[data.indices[mesh.firstIndex]].normalAndFlags)),
                          cluster.material);
                for (std::uint32_t i = 0; i < mesh.indexCount; ++i) {
                    ASSERT_EQ(layout.indices()[at + i], data.indices[mesh.firstIndex + i]);
                }
                at += mesh.indexCount;
                for (int axis = 0; axis < 3; ++axis) {
                    EXPECT_LE(cluster.bounds_m.min_m[axis], mesh.boundsMin_m[axis]);
                    EXPECT_GE(cluster.bounds_m.max_m[axis], mesh.boundsMax_m[axis]);
                }
            }
            EXPECT_EQ(at, cluster.firstIndex + cluster.indexCount);
            nextIndex += cluster.indexCount;
            nextMesh += cluster.meshCount;
        }
        EXPECT_EQ(nextIndex, layout.indices().size());
        EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int count) { return count == 1; }));
    }
}

TEST(SceneLayout, TexturedAndAbstractMeshesNeverShareACluster) {
    // The grid's LOA 1 blocks, every other one with a textured surface: on all its vertices, or
    // (block 1001) on one vertex only, which makes the whole mesh textured.
    scene::SceneData data = gridScene();
    const auto texture = [&](std::uint32_t featureId, bool oneVertex) {
        for (scene::SceneVertex& vertex : data.vertices) {
            if (vertex.featureId != featureId) continue;
            vertex.surface = scene::packSurface(scene::SurfaceKind::Wall, 0);
            if (oneVertex) return;
        }
    };
    std::vector<bool> textured(data.meshes.size(), false);
    for (std::size_t m = 0; m < data.meshes.size(); ++m) {
        const std::uint32_t id = data.meshes[m].featureId;
        if (id < 1000 || id >= 1064 || id % 2 == 0) continue;
        texture(id, id == 1001);
        textured[m] = true;
    }
    const SceneLayout layout = buildSceneLayout(tablesOf(data), {.targetClusterTriangles = 100});
    std::size_t texturedClusters = 0;
    for (const Cluster& cluster : layout.clusters()) {
        texturedClusters += cluster.textured;
        for (std::uint32_t k = cluster.firstMesh; k < cluster.firstMesh + cluster.meshCount; ++k)
            EXPECT_EQ(textured[layout.meshOrder()[k]], cluster.textured) << "mesh " << layout.meshOrder()[k];
    }
    EXPECT_GE(texturedClusters, 1u);
    EXPECT_LT(texturedClusters, layout.clusters().size());
}

TEST(SceneLayout, ClustersAreSpatiallyCompact) {
    // 48 triangles is 4 blocks: the 64 blocks of LOA 1 become about 16 clusters of neighbours, none
    // spanning more than 2 x 2 grid cells plus a neighbour's worth.
    const SceneLayout layout = buildSceneLayout(sceneFile(gridScene()), {.targetClusterTriangles = 48});
    int blockClusters = 0;
    for (const Cluster& cluster : layout.clusters()) {
        if (cluster.material != Material::Block || cluster.loaMask != kLoa1) continue;
        ++blockClusters;
        EXPECT_LE(cluster.triangleCount, 48u);
        const glm::vec3 extent = cluster.bounds_m.max_m - cluster.bounds_m.min_m;
        EXPECT_LE(extent.x + extent.y, 380.0f) << cluster.bounds_m.min_m.x << ", " << cluster.bounds_m.min_m.y;
    }
    EXPECT_GE(blockClusters, 16);
    EXPECT_LE(blockClusters, 24);
}

TEST(SceneLayout, CountsTrianglesAndBoundsPerLoa) {
    const scene::SceneData data = gridScene();
    const SceneLayout layout = buildSceneLayout(sceneFile(data));
    ASSERT_EQ(std::vector<std::uint32_t>(layout.loaLevels().begin(), layout.loaLevels().end()),
              (std::vector<std::uint32_t>{1u, 2u}));
    // LOA 1: 64 blocks, 8 roads, 3 landmarks; LOA 2: 16 blocks, a lake, the same 3 landmarks.
    EXPECT_EQ(layout.triangles(1), 12u * (64 + 8 + 3));
    EXPECT_EQ(layout.triangles(2), 12u * (16 + 1 + 3));
    EXPECT_EQ(layout.triangles(3), 0u);
    EXPECT_TRUE(layout.bvhNodes(3).empty());
    EXPECT_TRUE(layout.bounds(3).empty());
    const Aabb loa1 = layout.bounds(1);
    EXPECT_EQ(loa1.min_m, glm::vec3(0, -2, 0));
    EXPECT_EQ(loa1.max_m, glm::vec3(1510, 790, 80));
    const Aabb loa2 = layout.bounds(2);
    EXPECT_EQ(loa2.min_m, glm::vec3(10, 10, 0));
    EXPECT_EQ(loa2.max_m, glm::vec3(1510, 800, 80));
    EXPECT_EQ(layout.bounds().min_m, glm::vec3(0, -2, 0));
    EXPECT_EQ(layout.bounds().max_m, glm::vec3(1510, 800, 80));
    // Each level's BVH holds exactly its clusters, one per leaf, under bounds that contain them.
    for (const std::uint32_t level : layout.loaLevels()) {
        const auto nodes = layout.bvhNodes(level);
        ASSERT_FALSE(nodes.empty());
        EXPECT_EQ(nodes.size(), 2 * layout.clusterCount(level) - 1);
        std::multiset<std::uint32_t> leaves;
        for (const BvhNode& node : nodes) {
            if (node.clusterCount == 0) continue;
            for (std::uint32_t k = node.first; k < node.first + node.clusterCount; ++k) {
                const std::uint32_t c = layout.bvhClusters(level)[k];
                leaves.insert(c);
                EXPECT_NE(layout.clusters()[c].loaMask & scene::loaBit(level), 0u);
                const Aabb& box = layout.clusters()[c].cullBounds_m;
                EXPECT_TRUE(glm::all(glm::lessThanEqual(nodes[0].bounds_m.min_m, box.min_m)));
                EXPECT_TRUE(glm::all(glm::greaterThanEqual(nodes[0].bounds_m.max_m, box.max_m)));
            }
        }
        EXPECT_EQ(leaves.size(), layout.clusterCount(level));
        EXPECT_EQ(std::set<std::uint32_t>(leaves.begin(), leaves.end()).size(), leaves.size());
    }
}

TEST(SceneLayout, SkipsAndCountsInvalidMeshes) {
    scene::SceneData data = gridScene();
    const std::size_t validIndices = data.indices.size();
    const auto vertexCount = static_cast<std::uint32_t>(data.vertices.size());
    const auto badFirst = static_cast<std::uint32_t>(data.indices.size());
    for (const std::uint32_t index : {0u, 1u, vertexCount}) data.indices.push_back(index);
    const auto total = static_cast<std::uint32_t>(data.indices.size());
    const scene::SceneMesh good = data.meshes[0];
    auto withRange = [&](std::uint32_t first, std::uint32_t count) {
        scene::SceneMesh mesh = good;
        mesh.featureId = 9000u + static_cast<std::uint32_t>(data.meshes.size());
        mesh.firstIndex = first;
        mesh.indexCount = count;
        return mesh;
    };
    data.meshes.push_back(withRange(total - 3, 36));         // runs past the end
    data.meshes.push_back(withRange(0xfffffff0u, 36));       // first + count overflows 32 bits
    data.meshes.push_back(withRange(0, 4));                  // not whole triangles
    data.meshes.push_back(withRange(badFirst, 3));           // an index past the vertex buffer
    scene::SceneMesh unknownKind = withRange(0, 36);
    unknownKind.kind = static_cast<scene::SceneKind>(9);
    data.meshes.push_back(unknownKind);
    data.meshes.push_back(withRange(0, 0));                  // empty: dropped without counting
    // A mesh with broken baked bounds gets its vertices' bounds.
    scene::SceneMesh nanBounds = withRange(data.meshes[5].firstIndex, 36);
    nanBounds.loaMask = 0b1000u;
    nanBounds.boundsMin_m[0] = std::nanf("");
    data.meshes.push_back(nanBounds);

    const SceneLayout layout = buildSceneLayout(tablesOf(data));
    EXPECT_EQ(layout.skippedMeshes(), 5u);
    EXPECT_EQ(layout.indices().size(), validIndices + 36);
    const auto own = std::find_if(layout.clusters().begin(), layout.clusters().end(),
                                  [](const Cluster& c) { return c.loaMask == 0b1000u; });  // its own partition
    ASSERT_NE(own, layout.clusters().end());
    EXPECT_EQ(own->bounds_m.min_m, glm::vec3(510, 10, 0));
    EXPECT_EQ(own->bounds_m.max_m, glm::vec3(590, 90, 20));

    std::multiset<Triangle> expected = trianglesOf(std::span(data.indices).first(validIndices));
    for (std::uint32_t i = 0; i < 36; i += 3) {
        const std::uint32_t* t = data.indices.data() + nanBounds.firstIndex + i;
        expected.insert({t[0], t[1], t[2]});
    }
    EXPECT_EQ(trianglesOf(layout.indices()), expected);
}

TEST(SceneLayout, FileAndTablesGiveTheSameDeterministicLayout) {
    const scene::SceneData data = gridScene();
    const SceneLayout fromFile = buildSceneLayout(sceneFile(data), {.targetClusterTriangles = 30});
    const SceneLayout fromTables = buildSceneLayout(tablesOf(data), {.targetClusterTriangles = 30});
    EXPECT_TRUE(std::equal(fromFile.indices().begin(), fromFile.indices().end(), fromTables.indices().begin(),
                           fromTables.indices().end()));
    EXPECT_TRUE(std::equal(fromFile.meshOrder().begin(), fromFile.meshOrder().end(), fromTables.meshOrder().begin(),
                           fromTables.meshOrder().end()));
}

TEST(FrustumCulling, PlanesOfReversedInfinitePerspectiveDropTheFarPlane) {
    const glm::dmat4 clip = reversedInfinitePerspective(1.0, 1.5, 0.1);
    const FrustumPlanes planes = frustumPlanes(clip, ClipDepth::ZeroToOne);
    EXPECT_EQ(planes.count, 5u);
    for (std::uint32_t p = 0; p < planes.count; ++p) EXPECT_NEAR(glm::length(glm::dvec3(planes.planes[p])), 1.0, 1e-12);
    const auto point = [&](double x, double y, double z) {
        return classify(planes, {glm::vec3(x, y, z), glm::vec3(x, y, z)});
    };
    EXPECT_EQ(point(0, 0, -0.05), Containment::Outside);  // before the near plane
    EXPECT_EQ(point(0, 0, -0.2), Containment::Inside);
    EXPECT_EQ(point(0, 0, -1e7), Containment::Inside);   // no far plane
    EXPECT_EQ(point(0, 0, 1), Containment::Outside);     // behind the eye

    const FrustumPlanes glInfinite = frustumPlanes(glm::infinitePerspective(1.0, 1.5, 0.1), ClipDepth::NegativeOneToOne);
    EXPECT_EQ(glInfinite.count, 5u);
    const FrustumPlanes finite = frustumPlanes(glm::perspective(1.0, 1.5, 0.1, 100.0), ClipDepth::NegativeOneToOne);
    EXPECT_EQ(finite.count, 6u);
    EXPECT_EQ(classify(finite, {glm::vec3(0, 0, -101), glm::vec3(0, 0, -101)}), Containment::Outside);
    EXPECT_EQ(classify(finite, {glm::vec3(-1, -1, -99), glm::vec3(1, 1, -2)}), Containment::Inside);
    EXPECT_EQ(classify(finite, {glm::vec3(-1, -1, -99), glm::vec3(1, 1, -200)}), Containment::Outside);  // empty box
    EXPECT_EQ(classify(finite, {glm::vec3(-1, -1, -200), glm::vec3(1, 1, -99)}), Containment::Intersects);

    // The zero-to-one near plane is z_clip >= 0, not z_clip >= -w_clip.
    const glm::dmat4 zo = glm::perspectiveRH_ZO(1.0, 1.5, 10.0, 100.0);
    EXPECT_EQ(classify(frustumPlanes(zo, ClipDepth::ZeroToOne), {glm::vec3(0, 0, -9), glm::vec3(0, 0, -9)}),
              Containment::Outside);
    EXPECT_EQ(classify(frustumPlanes(zo, ClipDepth::ZeroToOne), {glm::vec3(0, 0, -11), glm::vec3(0, 0, -11)}),
              Containment::Inside);
}

TEST(FrustumCulling, OrthographicCornerDrawsExactlyTheCornerMeshes) {
    const scene::SceneData data = gridScene();
    const SceneLayout layout = buildSceneLayout(sceneFile(data), {.targetClusterTriangles = 12});
    std::vector<DrawCommand> commands;
    const glm::dmat4 corner = topDownOrtho(0, 200, 0, 200);

    const CullStats stats = cullLoa(layout, 1, std::span(&corner, 1), commands);
    EXPECT_EQ(drawnFeatures(layout, data, commands),
              (std::set<std::uint32_t>{1000u, 1001u, 1008u, 1009u, 3000u, 3001u, 3002u}));
    EXPECT_EQ(stats.clustersVisible, 7u);
    EXPECT_EQ(stats.clustersCulled, layout.clusterCount(1) - 7u);
    EXPECT_EQ(stats.triangles, 7u * 12u);
    EXPECT_EQ(stats.commands, commands.size());
    EXPECT_LT(stats.nodesVisited, layout.bvhNodes(1).size() / 2);  // far subtrees culled at their root

    cullLoa(layout, 2, std::span(&corner, 1), commands);
    EXPECT_EQ(drawnFeatures(layout, data, commands), (std::set<std::uint32_t>{2000u}));

    const glm::dmat4 lakeCorner = topDownOrtho(700, 1000, 700, 1000);
    cullLoa(layout, 2, std::span(&lakeCorner, 1), commands);
    EXPECT_EQ(drawnFeatures(layout, data, commands), (std::set<std::uint32_t>{2015u, 4000u}));
}

TEST(FrustumCulling, EveryPerspectiveConventionSeesTheSameMeshes) {
    const scene::SceneData data = gridScene();
    const SceneLayout layout = buildSceneLayout(sceneFile(data), {.targetClusterTriangles = 12});
    struct Case {
        const char* name;
        glm::dmat4 projection;
        ClipDepth depth;
    };
    const Case cases[] = {
        {"gl finite", glm::perspective(kDownFov_rad, 1.0, 1.0, 1000.0), ClipDepth::NegativeOneToOne},
        {"gl infinite", glm::infinitePerspective(kDownFov_rad, 1.0, 1.0), ClipDepth::NegativeOneToOne},
        {"zero-to-one", glm::perspectiveRH_ZO(kDownFov_rad, 1.0, 1.0, 1000.0), ClipDepth::ZeroToOne},
        {"reversed finite", glm::perspectiveRH_ZO(kDownFov_rad, 1.0, 1000.0, 1.0), ClipDepth::ZeroToOne},
        {"reversed infinite", reversedInfinitePerspective(kDownFov_rad, 1.0, 1.0), ClipDepth::ZeroToOne},
        {"reversed infinite read as gl", reversedInfinitePerspective(kDownFov_rad, 1.0, 1.0), ClipDepth::NegativeOneToOne},
    };
    std::vector<DrawCommand> commands;
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const glm::dmat4 clip = c.projection * kDownView;
        cullLoa(layout, 1, std::span(&clip, 1), commands, c.depth);
        EXPECT_EQ(drawnFeatures(layout, data, commands), kDownViewLoa1);
    }
    // A far plane short of the ground (at 450 m, the roofs are 480 m away) culls everything, in
    // the reversed-Z convention as well.
    for (const Case& c : {Case{"gl", glm::perspective(kDownFov_rad, 1.0, 1.0, 450.0), ClipDepth::NegativeOneToOne},
                          Case{"reversed", glm::perspectiveRH_ZO(kDownFov_rad, 1.0, 450.0, 1.0), ClipDepth::ZeroToOne}}) {
        SCOPED_TRACE(c.name);
        const glm::dmat4 clip = c.projection * kDownView;
        const CullStats stats = cullLoa(layout, 1, std::span(&clip, 1), commands, c.depth);
        EXPECT_TRUE(commands.empty());
        EXPECT_EQ(stats.clustersVisible, 0u);
    }
}

TEST(FrustumCulling, BvhAgreesWithTestingEveryClusterAndStereoDrawsTheUnion) {
    const scene::SceneData data = gridScene();
    std::mt19937 random(7);
    std::uniform_real_distribution<double> along(-200.0, 1700.0);
    std::uniform_real_distribution<double> height(5.0, 400.0);
    std::uniform_real_distribution<double> fov(0.2, 1.5);
    for (const std::uint32_t target : {12u, 36u}) {
        const SceneLayout layout = buildSceneLayout(sceneFile(data), {.targetClusterTriangles = target});
        std::vector<DrawCommand> commands;
        for (int trial = 0; trial < 200; ++trial) {
            SCOPED_TRACE("trial " + std::to_string(trial));
            const glm::dvec3 eye(along(random), along(random), height(random));
            const glm::dvec3 target_m(along(random), along(random), 0.0);
            const glm::dmat4 view = glm::lookAt(eye, target_m, glm::dvec3(0, 0, 1));
            const glm::dvec3 right = glm::dvec3(glm::inverse(view)[0]);
            const glm::dmat4 rightView = glm::lookAt(eye + 30.0 * right, target_m + 30.0 * right, glm::dvec3(0, 0, 1));
            const glm::dmat4 projection = trial % 3 == 0   ? reversedInfinitePerspective(fov(random), 1.6, 1.0)
                                          : trial % 3 == 1 ? glm::perspective(fov(random), 1.6, 1.0, 900.0)
                                                           : glm::ortho(-150.0, 150.0, -100.0, 100.0, -500.0, 800.0);
            const ClipDepth depth = trial % 3 == 0 ? ClipDepth::ZeroToOne : ClipDepth::NegativeOneToOne;
            const std::array<glm::dmat4, 2> eyes{projection * view, projection * rightView};
            for (const std::uint32_t level : {1u, 2u}) {
                std::set<std::uint32_t> both;
                for (const glm::dmat4& clip : eyes) {
                    cullLoa(layout, level, std::span(&clip, 1), commands, depth);
                    const std::set<std::uint32_t> one = clustersOf(layout, commands);
                    ASSERT_EQ(one, bruteForceVisible(layout, level, std::span(&clip, 1), depth));
                    both.insert(one.begin(), one.end());
                }
                const CullStats stats = cullLoa(layout, level, eyes, commands, depth);
                ASSERT_EQ(clustersOf(layout, commands), both);
                EXPECT_EQ(stats.clustersVisible, both.size());
                EXPECT_EQ(stats.clustersVisible + stats.clustersCulled, layout.clusterCount(level));
                for (std::size_t i = 1; i < commands.size(); ++i) {
                    EXPECT_LT(commands[i - 1].firstIndex + commands[i - 1].count, commands[i].firstIndex + 1);
                }
            }
        }
    }
}

TEST(FrustumCulling, EverythingVisibleMergesIntoOneCommandPerMaterial) {
    const scene::SceneData data = gridScene();
    const glm::dmat4 all = topDownOrtho(-100, 1700, -100, 1700);
    for (const std::uint32_t target : {12u, 8192u}) {
        SCOPED_TRACE("target " + std::to_string(target));
        const SceneLayout layout = buildSceneLayout(sceneFile(data), {.targetClusterTriangles = target});
        std::vector<DrawCommand> commands;
        // LOA 1: blocks, landmarks, the dynamic landmark and roads; LOA 2 has water for roads.
        for (const std::uint32_t level : {1u, 2u}) {
            const CullStats stats = cullLoa(layout, level, std::span(&all, 1), commands);
            EXPECT_EQ(commands.size(), 4u);
            EXPECT_EQ(stats.commands, 4u);
            EXPECT_EQ(stats.nodesVisited, 1u);  // the root is inside: nothing below is tested
            EXPECT_EQ(stats.clustersCulled, 0u);
            EXPECT_EQ(stats.triangles, layout.triangles(level));
        }
        // The same list serves eight views at once (one pass) and nine (two passes).
        const std::vector<glm::dmat4> many(9, all);
        EXPECT_EQ(cullLoa(layout, 1, std::span(many).first(8), commands).commands, 4u);
        const CullStats twoPasses = cullLoa(layout, 1, many, commands);
        EXPECT_EQ(twoPasses.commands, 4u);
        EXPECT_EQ(twoPasses.triangles, layout.triangles(1));
        // Nothing for no views or an unknown level.
        EXPECT_EQ(cullLoa(layout, 1, {}, commands).commands, 0u);
        EXPECT_TRUE(commands.empty());
        EXPECT_EQ(cullLoa(layout, 7, std::span(&all, 1), commands).commands, 0u);
    }
}

TEST(FrustumCulling, ReusesTheCommandBuffer) {
    const SceneLayout layout = buildSceneLayout(sceneFile(gridScene()), {.targetClusterTriangles = 12});
    std::vector<DrawCommand> commands;
    const glm::dmat4 corner = topDownOrtho(0, 200, 0, 200);
    cullLoa(layout, 1, std::span(&corner, 1), commands);
    const DrawCommand* storage = commands.data();
    const std::size_t capacity = commands.capacity();
    EXPECT_GE(capacity, layout.clusterCount(1));
    const glm::dmat4 all = topDownOrtho(-100, 1700, -100, 1700);
    for (int frame = 0; frame < 3; ++frame) {
        cullLoa(layout, 1, std::span(&all, 1), commands);
        cullLoa(layout, 2, std::span(&corner, 1), commands);
    }
    EXPECT_EQ(commands.data(), storage);
    EXPECT_EQ(commands.capacity(), capacity);
}

TEST(FrustumCulling, DynamicLandmarksAreCulledByTheirEnlargedBounds) {
    const scene::SceneData data = gridScene();
    const SceneLayout layout = buildSceneLayout(sceneFile(data));
    // Scale 2 about (1500, 300, 0) and then 4 enlarged radii (4 * 2 * 10 m) in x and y.
    const auto dynamic = std::find_if(layout.clusters().begin(), layout.clusters().end(),
                                      [](const Cluster& c) { return c.material == Material::DynamicLandmark; });
    ASSERT_NE(dynamic, layout.clusters().end());
    EXPECT_EQ(dynamic->bounds_m.min_m, glm::vec3(1490, 290, 0));
    EXPECT_EQ(dynamic->cullBounds_m.min_m, glm::vec3(1400, 200, 0));
    EXPECT_EQ(dynamic->cullBounds_m.max_m, glm::vec3(1600, 400, 100));

    std::vector<DrawCommand> commands;
    // Just east of both landmarks' baked bounds (they end at x = 1510): the dynamic one, drawn up
    // to twice its size, may reach there; the static one may not.
    const glm::dmat4 eastOfDynamic = topDownOrtho(1515, 1530, 295, 305);
    const glm::dmat4 eastOfStatic = topDownOrtho(1515, 1530, 595, 605);
    for (const std::uint32_t level : {1u, 2u}) {
        cullLoa(layout, level, std::span(&eastOfDynamic, 1), commands);
        EXPECT_EQ(drawnFeatures(layout, data, commands), (std::set<std::uint32_t>{kDynamicLandmark}));
        cullLoa(layout, level, std::span(&eastOfStatic, 1), commands);
        EXPECT_TRUE(commands.empty());
    }
    // Beyond the enlarged bounds it is culled.
    const glm::dmat4 farEast = topDownOrtho(1610, 1700, 295, 305);
    cullLoa(layout, 1, std::span(&farEast, 1), commands);
    EXPECT_TRUE(commands.empty());
    // A larger margin reaches further.
    const SceneLayout wide = buildSceneLayout(sceneFile(data), {.dynamicLandmarkMarginRadii = 8.0});
    cullLoa(wide, 1, std::span(&farEast, 1), commands);
    EXPECT_EQ(drawnFeatures(wide, data, commands), (std::set<std::uint32_t>{kDynamicLandmark}));
}

}  // namespace
}  // namespace cw::render
