#include "GpuScene.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include <cw/core/Error.h>
#include <cw/render/Renderer.h>

namespace cw::render::detail {
namespace {

// The std140 layouts of landmarks.glsl's LandmarkBlock and LandmarkCentreBlock.
constexpr std::size_t kCountsOffset = 0;
constexpr std::size_t kInstancesOffset = 16;
constexpr std::size_t kCirclesOffset = kInstancesOffset + sizeof(LandmarkInstance) * kMaxDynamicLandmarks;
constexpr std::size_t kLandmarkBlockSize = kCirclesOffset + 16 * kMaxDynamicLandmarks;
constexpr std::size_t kCentreBlockSize = 16 * kMaxDynamicLandmarks;

constexpr GLuint kLandmarkBlockBinding = 0;
constexpr GLuint kLandmarkCentreBlockBinding = 1;
constexpr GLuint kVertexBinding = 0;
constexpr GLuint kMaterialBinding = 1;

// The ground plane reaches this far beyond the scene (and at least its own size again), so a
// horizon view sees ground into the fog rather than an edge.
constexpr float kMinGroundMargin_m = 2000.0f;
// With a terrain, the ground plane lies this far below its lowest point.
constexpr float kGroundBelowTerrain_m = 1.0f;

/// The vertex array of scene::SceneVertex data with the material attribute read at baseInstance.
gl::VertexArray sceneVertexArray(GLuint vertexBuffer, GLuint indexBuffer, GLuint materialBuffer) {
    GLuint vao = 0;
    glCreateVertexArrays(1, &vao);
    glVertexArrayVertexBuffer(vao, kVertexBinding, vertexBuffer, 0, sizeof(scene::SceneVertex));
    glVertexArrayVertexBuffer(vao, kMaterialBinding, materialBuffer, 0, sizeof(std::uint32_t));
    glVertexArrayBindingDivisor(vao, kMaterialBinding, 1);
    glVertexArrayElementBuffer(vao, indexBuffer);
    glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, offsetof(scene::SceneVertex, position_m));
    // The packed normal twice: as normalized 2_10_10_10 for the normal, as an integer for its flags.
    glVertexArrayAttribFormat(vao, 1, 4, GL_INT_2_10_10_10_REV, GL_TRUE, offsetof(scene::SceneVertex, normalAndFlags));
    glVertexArrayAttribIFormat(vao, 2, 1, GL_UNSIGNED_INT, offsetof(scene::SceneVertex, normalAndFlags));
    glVertexArrayAttribIFormat(vao, 3, 1, GL_UNSIGNED_INT, offsetof(scene::SceneVertex, featureId));
    glVertexArrayAttribIFormat(vao, 4, 1, GL_UNSIGNED_INT, 0);
    glVertexArrayAttribFormat(vao, 5, 2, GL_FLOAT, GL_FALSE, offsetof(scene::SceneVertex, uv_m));
    glVertexArrayAttribFormat(vao, 6, 1, GL_FLOAT, GL_FALSE, offsetof(scene::SceneVertex, windowU));
    glVertexArrayAttribIFormat(vao, 7, 1, GL_UNSIGNED_INT, offsetof(scene::SceneVertex, surface));
    for (GLuint attribute : {0u, 1u, 2u, 3u, 5u, 6u, 7u}) {
        glVertexArrayAttribBinding(vao, attribute, kVertexBinding);
        glEnableVertexArrayAttrib(vao, attribute);
    }
    glVertexArrayAttribBinding(vao, 4, kMaterialBinding);
    glEnableVertexArrayAttrib(vao, 4);
    return gl::VertexArray(vao);
}

}  // namespace

GpuScene GpuScene::create(const scene::SceneFile& scene) {
    const std::span<const scene::SceneVertex> vertices = scene.vertices();
    if (vertices.size() > std::numeric_limits<std::uint32_t>::max()) {
        throw Error("scene has " + std::to_string(vertices.size()) + " vertices, more than 32-bit indices reach");
    }
    GpuScene gpu;
    gpu.m_layout = buildSceneLayout(scene);
    gpu.m_bounds = gpu.m_layout.bounds();

    // The ground: a quad at z = 0 around the scene, or with a terrain below its lowest point, so it
    // shows only beyond the terrain's edge and never pierces a valley.
    float groundZ_m = 0.0f;
    bool terrain = false;
    for (const scene::SceneMesh& mesh : scene.meshes()) {
        if (mesh.kind != scene::SceneKind::Terrain || mesh.indexCount == 0 || !std::isfinite(mesh.boundsMin_m[2])) continue;
        groundZ_m = terrain ? std::min(groundZ_m, mesh.boundsMin_m[2]) : mesh.boundsMin_m[2];
        terrain = true;
    }
    if (terrain) groundZ_m -= kGroundBelowTerrain_m;
    glm::vec3 centre(0.0f), halfSize(500.0f, 500.0f, 0.0f);
    if (!gpu.m_bounds.empty()) {
        centre = 0.5f * (gpu.m_bounds.min_m + gpu.m_bounds.max_m);
        halfSize = 0.5f * (gpu.m_bounds.max_m - gpu.m_bounds.min_m);
    }
    const float reach =
        std::max(halfSize.x, halfSize.y) + std::max(kMinGroundMargin_m, 2.0f * std::max(halfSize.x, halfSize.y));
    const std::uint32_t up = scene::packNormalAndFlags(0.0f, 0.0f, 1.0f, 0u);
    const scene::SceneVertex ground[4] = {
        {{centre.x - reach, centre.y - reach, groundZ_m}, up, 0u, {0.0f, 0.0f}, 0.0f, 0u},
        {{centre.x + reach, centre.y - reach, groundZ_m}, up, 0u, {0.0f, 0.0f}, 0.0f, 0u},
        {{centre.x + reach, centre.y + reach, groundZ_m}, up, 0u, {0.0f, 0.0f}, 0.0f, 0u},
        {{centre.x - reach, centre.y + reach, groundZ_m}, up, 0u, {0.0f, 0.0f}, 0.0f, 0u},
    };
    const std::uint32_t groundIndices[6] = {0, 1, 2, 0, 2, 3};

    // Straight from the file's buffer and the layout's: one copy each, no per-vertex work. The
    // ground has buffers of its own, so these stay immutable and exactly the scene's.
    const scene::SceneVertex none{};
    const std::uint32_t noIndex = 0;
    const std::span<const std::uint32_t> indices = gpu.m_layout.indices();
    gpu.m_vertices = vertices.empty()
                         ? gl::createBuffer(sizeof none, &none, 0)
                         : gl::createBuffer(static_cast<GLsizeiptr>(vertices.size_bytes()), vertices.data(), 0);
    gpu.m_indices = indices.empty()
                        ? gl::createBuffer(sizeof noIndex, &noIndex, 0)
                        : gl::createBuffer(static_cast<GLsizeiptr>(indices.size_bytes()), indices.data(), 0);
    gpu.m_groundVertices = gl::createBuffer(sizeof ground, ground, 0);
    gpu.m_groundIndices = gl::createBuffer(sizeof groundIndices, groundIndices, 0);

    // Material i at element i: a draw's baseInstance (its Material) picks its own.
    std::uint32_t materials[kMaterialCount];
    for (std::uint32_t i = 0; i < kMaterialCount; ++i) materials[i] = i;
    gpu.m_materials = gl::createBuffer(sizeof materials, materials, 0);
    gpu.m_vertexArray = sceneVertexArray(gpu.m_vertices.id(), gpu.m_indices.id(), gpu.m_materials.id());
    gpu.m_groundVertexArray =
        sceneVertexArray(gpu.m_groundVertices.id(), gpu.m_groundIndices.id(), gpu.m_materials.id());

    // Landmark base centres never change: uploaded once.
    std::vector<glm::vec4> centres(kMaxDynamicLandmarks, glm::vec4(0.0f));
    for (const scene::SceneDynamicLandmark& landmark : scene.dynamicLandmarks()) {
        if (gpu.m_landmarkCount == kMaxDynamicLandmarks) break;
        centres[gpu.m_landmarkCount++] = {landmark.centre_m[0], landmark.centre_m[1], landmark.centre_m[2], 0.0f};
    }
    gpu.m_landmarkCentreBlock = gl::createBuffer(kCentreBlockSize, centres.data(), 0);
    gpu.m_landmarkScratch.assign(kLandmarkBlockSize, std::byte{0});
    gpu.m_landmarkBlock = gl::createBuffer();
    glNamedBufferData(gpu.m_landmarkBlock.id(), kLandmarkBlockSize, gpu.m_landmarkScratch.data(), GL_STREAM_DRAW);

    gpu.m_indirect = gl::createBuffer();
    gpu.m_textures = SceneTextures::create(scene);
    return gpu;
}

Aabb GpuScene::casterBounds(std::uint32_t level) const noexcept {
    const std::span<const BvhNode> nodes = m_layout.bvhNodes(level);
    return nodes.empty() ? Aabb{} : nodes.front().bounds_m;
}

void GpuScene::setLandmarks(std::span<const LandmarkInstance> instances) noexcept {
    const std::size_t count = std::min(instances.size(), m_landmarkCount);
    std::uint32_t circles = 0;
    m_circles_m.clear();
    std::byte* block = m_landmarkScratch.data();
    for (std::size_t i = 0; i < count; ++i) {
        const LandmarkInstance& instance = instances[i];
        if (!(instance.scale > 1.0f) || !(instance.radius_m > 0.0f)) continue;
        const float circle[4] = {instance.clipCentre_m[0], instance.clipCentre_m[1],
                                 instance.radius_m * instance.radius_m, 0.0f};
        std::memcpy(block + kCirclesOffset + 16 * circles, circle, sizeof circle);
        m_circles_m.emplace_back(instance.clipCentre_m[0], instance.clipCentre_m[1], instance.radius_m);
        ++circles;
    }
    if (count > 0) std::memcpy(block + kInstancesOffset, instances.data(), count * sizeof(LandmarkInstance));
    const std::uint32_t counts[4] = {static_cast<std::uint32_t>(count), circles, 0u, 0u};
    std::memcpy(block + kCountsOffset, counts, sizeof counts);
    m_clipCircles = circles;
    // A fresh buffer store each frame: the previous frame's draws may still read the old one.
    glNamedBufferData(m_landmarkBlock.id(), kLandmarkBlockSize, block, GL_STREAM_DRAW);
}

void GpuScene::addCommands(std::span<const DrawCommand> commands, MaterialMask materials,
                           const glm::vec3* sortFrom_city_m, DrawRange& plain, DrawRange& clipped, DrawRange* far,
                           float farFrom_m, DrawRange* abstract) {
    const std::span<const Cluster> clusters = m_layout.clusters();
    for (auto& list : m_sortScratch) list.clear();
    const auto touchesClipZone = [&](const Aabb& box) {
        for (const glm::vec3& circle : m_circles_m) {
            const float dx = std::max({box.min_m.x - circle.x, 0.0f, circle.x - box.max_m.x});
            const float dy = std::max({box.min_m.y - circle.y, 0.0f, circle.y - box.max_m.y});
            if (dx * dx + dy * dy < circle.z * circle.z) return true;
        }
        return false;
    };
    for (const DrawCommand& command : commands) {
        if (command.baseInstance >= kMaterialCount || ((materials >> command.baseInstance) & 1u) == 0) continue;
        // A command covers whole consecutive clusters (cullLoa merges neighbours): find the first.
        auto cluster = std::lower_bound(clusters.begin(), clusters.end(), command.firstIndex,
                                        [](const Cluster& c, std::uint32_t first) { return c.firstIndex < first; });
        const std::uint32_t end = command.firstIndex + command.count;
        if (cluster == clusters.end() || cluster->firstIndex != command.firstIndex) {
            // Not cluster-aligned: keep it whole.
            m_sortScratch[0].push_back({0.0f, static_cast<std::uint32_t>(m_sortScratch[0].size()), command});
            continue;
        }
        for (; cluster != clusters.end() && cluster->firstIndex < end; ++cluster) {
            const auto material = static_cast<std::uint32_t>(cluster->material);
            const bool inZone = m_clipCircles > 0 && ((kClippedMaterials >> material) & 1u) != 0 &&
                                touchesClipZone(cluster->bounds_m);
            float key = 0.0f;
            if (sortFrom_city_m) {
                const glm::vec3 nearest =
                    glm::clamp(*sortFrom_city_m, cluster->bounds_m.min_m, cluster->bounds_m.max_m);
                key = glm::dot(nearest - *sortFrom_city_m, nearest - *sortFrom_city_m);
                // A non-finite head would give NaN, which std::sort must never compare.
                if (!(key >= 0.0f)) key = std::numeric_limits<float>::infinity();
            }
            const int list = inZone ? 1 : (abstract != nullptr && !cluster->textured ? 2 : 0);
            m_sortScratch[list].push_back({key, static_cast<std::uint32_t>(m_sortScratch[list].size()),
                                           DrawCommand{cluster->indexCount, command.instanceCount, cluster->firstIndex,
                                                       command.baseVertex, command.baseInstance}});
        }
    }
    const bool splitFar = far != nullptr && sortFrom_city_m != nullptr;
    const float farKey = farFrom_m * farFrom_m;
    if (far) *far = DrawRange{};
    DrawRange* ranges[3] = {&plain, &clipped, abstract};
    for (int list = 0; list < 3; ++list) {
        if (ranges[list] == nullptr) continue;
        auto& entries = m_sortScratch[list];
        if (sortFrom_city_m)
            std::sort(entries.begin(), entries.end(), [](const SortEntry& a, const SortEntry& b) {
                return a.key != b.key ? a.key < b.key : a.sequence < b.sequence;
            });
        DrawRange* range = ranges[list];
        *range = DrawRange{};
        range->first = static_cast<std::uint32_t>(m_commands.size());
        for (const auto& [key, sequence, command] : entries) {
            if (list == 0 && splitFar && range != far && key >= farKey) {
                range = far;
                range->first = static_cast<std::uint32_t>(m_commands.size());
            }
            if (range->count > 0) {
                DrawCommand& last = m_commands.back();
                if (last.firstIndex + last.count == command.firstIndex && last.baseInstance == command.baseInstance &&
                    last.instanceCount == command.instanceCount) {
                    last.count += command.count;
                    range->triangles += command.count / 3 * command.instanceCount;
                    continue;
                }
            }
            m_commands.push_back(command);
            ++range->count;
            range->triangles += command.count / 3 * command.instanceCount;
        }
    }
}

void GpuScene::uploadCommands() noexcept {
    if (m_commands.empty()) return;
    const std::size_t bytes = m_commands.size() * sizeof(DrawCommand);
    m_indirectCapacity = std::max(bytes, m_indirectCapacity);
    // Orphan: the store of the previous frame may still be in use.
    glNamedBufferData(m_indirect.id(), static_cast<GLsizeiptr>(m_indirectCapacity), nullptr, GL_STREAM_DRAW);
    glNamedBufferSubData(m_indirect.id(), 0, static_cast<GLsizeiptr>(bytes), m_commands.data());
}

void GpuScene::bind() const noexcept {
    glBindVertexArray(m_vertexArray.id());
    glBindBufferBase(GL_UNIFORM_BUFFER, kLandmarkBlockBinding, m_landmarkBlock.id());
    glBindBufferBase(GL_UNIFORM_BUFFER, kLandmarkCentreBlockBinding, m_landmarkCentreBlock.id());
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, m_indirect.id());
    m_textures->bind();
}

void GpuScene::draw(const DrawRange& range) const noexcept {
    if (range.empty()) return;
    const auto offset = static_cast<std::uintptr_t>(range.first) * sizeof(DrawCommand);
    glMultiDrawElementsIndirect(GL_TRIANGLES, GL_UNSIGNED_INT, reinterpret_cast<const void*>(offset),
                                static_cast<GLsizei>(range.count), sizeof(DrawCommand));
}

void GpuScene::drawGround() const noexcept {
    glBindVertexArray(m_groundVertexArray.id());
    glDrawElementsInstancedBaseInstance(GL_TRIANGLES, 6, GL_UNSIGNED_INT, nullptr, 1, kMaterialGround);
    glBindVertexArray(m_vertexArray.id());
}

}  // namespace cw::render::detail
