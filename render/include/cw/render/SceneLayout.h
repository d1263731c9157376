#pragma once
/// \file
/// The draw layout of a baked scene, built once on the CPU after loading: the scene's meshes
/// grouped into spatially coherent clusters of about SceneLayoutOptions::targetClusterTriangles,
/// a reordered index buffer in which every cluster is one contiguous range, and a BVH over the
/// clusters of each LOA. The renderer uploads scene.vertices() unchanged and layout.indices()
/// instead of scene.indices(); each frame cullLoa() (FrustumCulling.h) turns the BVH into a few
/// glMultiDrawElementsIndirect commands.
///
///     const SceneLayout layout = buildSceneLayout(*scene);
///     upload(scene->vertices(), layout.indices());
///     std::vector<DrawCommand> commands;                       // reused every frame
///     cullLoa(layout, level, clip_city_per_eye, commands, ClipDepth::ZeroToOne);
///     uploadAndDraw(commands);                                 // baseInstance = Material
///
/// CPU only, no GL context. A built layout is immutable, so any number of threads may read and
/// cull it at once.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include <cw/scene/SceneFile.h>

namespace cw::render {

/// What the shaders colour a draw by; the values are stable (they reach the shaders as
/// DrawCommand::baseInstance). 7 is the renderer's own ground plane.
enum class Material : std::uint32_t {
    Block = 0,
    Landmark = 1,
    DynamicLandmark = 2,  ///< a landmark whose vertices carry scene::kVertexDynamicLandmark: scaled per frame
    Road = 3,
    Water = 4,
    Cell = 5,
    Building = 6,
    TerrainOpen = 8,      ///< terrain by scene::SceneGroundClass: green-grey open ground
    TerrainStreet = 9,    ///< asphalt grey
    TerrainBuilding = 10, ///< under a building (seen where a block or LOA leaves it uncovered)
    TerrainWater = 11,    ///< water blue
};

/// The material of a mesh of `kind`; a landmark is DynamicLandmark when `vertexFlags` (scene::vertexFlags()
/// of its first vertex) has scene::kVertexDynamicLandmark, a terrain mesh's follows its `groundClass`.
constexpr Material materialOf(scene::SceneKind kind, std::uint32_t vertexFlags,
                              scene::SceneGroundClass groundClass = scene::SceneGroundClass::Open) noexcept {
    switch (kind) {
        case scene::SceneKind::Building: return Material::Building;
        case scene::SceneKind::Cell: return Material::Cell;
        case scene::SceneKind::Block: return Material::Block;
        case scene::SceneKind::Landmark:
            return (vertexFlags & scene::kVertexDynamicLandmark) != 0 ? Material::DynamicLandmark : Material::Landmark;
        case scene::SceneKind::Road: return Material::Road;
        case scene::SceneKind::Water: return Material::Water;
        case scene::SceneKind::Terrain:
            switch (groundClass) {
                case scene::SceneGroundClass::Open: return Material::TerrainOpen;
                case scene::SceneGroundClass::Street: return Material::TerrainStreet;
                case scene::SceneGroundClass::Building: return Material::TerrainBuilding;
                case scene::SceneGroundClass::Water: return Material::TerrainWater;
            }
            return Material::TerrainOpen;
    }
    return Material::Block;  // unreachable for the kinds above; buildSceneLayout() skips others
}

/// Exactly GL's DrawElementsIndirectCommand (GL 4.3 §10.4), so an array of them is the indirect
/// buffer of glMultiDrawElementsIndirect. Commands from cullLoa() have instanceCount = 1,
/// baseVertex = 0 (layout indices are scene vertex indices) and baseInstance = the Material, which
/// the renderer reads through an instanced attribute with divisor 1.
struct DrawCommand {
    std::uint32_t count;          ///< indices
    std::uint32_t instanceCount;
    std::uint32_t firstIndex;     ///< into SceneLayout::indices()
    std::int32_t baseVertex;
    std::uint32_t baseInstance;
};
static_assert(sizeof(DrawCommand) == 20);

/// An axis-aligned box in the city frame, metres. Default-constructed it is empty (min > max), and
/// extending an empty box by another gives the other.
struct Aabb {
    glm::vec3 min_m{std::numeric_limits<float>::infinity()};
    glm::vec3 max_m{-std::numeric_limits<float>::infinity()};

    bool empty() const noexcept { return !(min_m.x <= max_m.x && min_m.y <= max_m.y && min_m.z <= max_m.z); }
    void extend(const Aabb& other) noexcept {
        min_m = glm::min(min_m, other.min_m);
        max_m = glm::max(max_m, other.max_m);
    }
};

/// A contiguous range of SceneLayout::indices() holding whole meshes of one material, one LOA
/// mask and either all abstract or all with some textured surface, spatially close to each other.
struct Cluster {
    Aabb bounds_m;                 ///< union of its meshes' baked bounds (scene::SceneMesh::boundsMin_m/Max_m)
    Aabb cullBounds_m;             ///< what culling tests: bounds_m, grown for Material::DynamicLandmark
    std::uint32_t firstIndex = 0;  ///< into SceneLayout::indices()
    std::uint32_t indexCount = 0;  ///< 3 * triangleCount
    std::uint32_t triangleCount = 0;
    std::uint32_t loaMask = 0;     ///< scene::SceneMesh::loaMask of every mesh in it: scene::loaBit(level)
    Material material = Material::Block;
    /// Whether its meshes have a vertex whose surface is not SurfaceKind::Abstract (the textured
    /// G-buffer program draws them; all-abstract clusters take the cheaper untextured one).
    bool textured = false;
    std::uint32_t firstMesh = 0;   ///< into SceneLayout::meshOrder()
    std::uint32_t meshCount = 0;
};

/// A node of a binary BVH stored as a flat array, root first. An inner node has clusterCount 0 and
/// children first and first + 1; a leaf refers to clusterCount entries of
/// SceneLayout::bvhClusters(level) from first on. Bounds are cull bounds (Cluster::cullBounds_m).
struct BvhNode {
    Aabb bounds_m;
    std::uint32_t first = 0;
    std::uint32_t clusterCount = 0;
};
static_assert(sizeof(BvhNode) == 32);

/// How buildSceneLayout() cuts and bounds clusters.
struct SceneLayoutOptions {
    /// Clusters are cut to at most this many triangles, except that a mesh is never split, so one
    /// larger mesh is a cluster of its own. Smaller culls tighter; larger gives fewer BVH nodes and
    /// commands. Measured on a synthetic city (99k meshes of 120 triangles over 30 x 30 km),
    /// stereo street-level and aerial views with an 8 km far plane draw 0.47M triangles at 2048
    /// (56 commands, 31 us to cull both eyes), 0.53M at 4096, 0.59M at 8192 and 0.72M at 16384
    /// (22 commands, 10 us); 512 draws 0.40M with 101 commands in 82 us.
    std::uint32_t targetClusterTriangles = 2048;
    /// The displacement margin of dynamic landmark clusters, in enlarged radii (see buildSceneLayout()).
    double dynamicLandmarkMarginRadii = 4.0;
};

/// The tables of a scene that a layout reads, as spans that are not owned and need not be
/// validated (buildSceneLayout() checks every range and index it uses).
struct SceneTables {
    std::span<const scene::SceneVertex> vertices;
    std::span<const std::uint32_t> indices;
    std::span<const scene::SceneMesh> meshes;
    std::span<const scene::SceneLoa> loas;
    std::span<const scene::SceneDynamicLandmark> dynamicLandmarks;
};

namespace detail {
class SceneLayoutBuilder;
/// Frees SceneLayout's index buffer (allocated for transparent huge pages).
struct IndexBufferDeleter {
    void operator()(std::uint32_t* indices) const noexcept;
};
}  // namespace detail

/// The clusters, reordered index buffer and per-LOA BVHs of one scene; see buildSceneLayout().
/// Levels are scene::SceneLoa::level (0 to scene::kMaxLoa); asking for a level the layout does not have gives empty
/// spans, empty bounds and zero counts. Move-only: the index buffer is 100 MB for a large city.
class SceneLayout {
public:
    /// An empty layout (no clusters, no levels).
    SceneLayout() = default;

    /// The reordered index buffer: the indices of every drawn mesh once, cluster after cluster.
    /// Values are scene vertex indices, unchanged.
    std::span<const std::uint32_t> indices() const noexcept { return {m_indices.get(), m_indexCount}; }
    /// All clusters, in index buffer order, grouped by (material, textured, loaMask).
    std::span<const Cluster> clusters() const noexcept { return m_clusters; }
    /// Scene mesh indices (into SceneTables::meshes) in index buffer order; Cluster::firstMesh
    /// and meshCount point here.
    std::span<const std::uint32_t> meshOrder() const noexcept { return m_meshOrder; }
    /// The distinct levels of the scene's LOA table within 0 to scene::kMaxLoa, ascending.
    std::span<const std::uint32_t> loaLevels() const noexcept { return m_levelList; }

    /// The baked bounds of all drawn geometry, and of the geometry one level shows. The union of
    /// cull bounds (which covers dynamic landmarks at any scale) is bvhNodes(level)[0].bounds_m.
    Aabb bounds() const noexcept { return m_bounds_m; }
    Aabb bounds(std::uint32_t level) const noexcept;
    /// Triangles of all clusters, and of the clusters one level shows (shared meshes count in
    /// every level that shows them).
    std::uint64_t triangles() const noexcept { return m_indexCount / 3; }
    std::uint64_t triangles(std::uint32_t level) const noexcept;
    /// How many clusters one level shows.
    std::uint32_t clusterCount(std::uint32_t level) const noexcept;

    /// The BVH of one level (root first; empty when the level shows nothing), and the cluster
    /// indices its leaves refer to.
    std::span<const BvhNode> bvhNodes(std::uint32_t level) const noexcept;
    std::span<const std::uint32_t> bvhClusters(std::uint32_t level) const noexcept;

    /// Meshes left out because their range runs past the index buffer, their index count is not
    /// a multiple of 3, an index points past the vertex buffer, their kind is unknown, or (only
    /// for overlapping ranges) the layout would pass 2^32 indices. Meshes with no indices are left
    /// out without counting. Meshes whose loaMask names no level of loaLevels() are laid out but
    /// in no BVH, so cullLoa() never draws them.
    std::uint32_t skippedMeshes() const noexcept { return m_skippedMeshes; }

private:
    friend class detail::SceneLayoutBuilder;

    struct Level {
        Aabb bounds_m;
        std::uint64_t triangles = 0;
        std::vector<BvhNode> nodes;
        std::vector<std::uint32_t> clusters;
    };
    const Level* level(std::uint32_t level) const noexcept;

    std::unique_ptr<std::uint32_t[], detail::IndexBufferDeleter> m_indices;
    std::size_t m_indexCount = 0;
    std::vector<Cluster> m_clusters;
    std::vector<std::uint32_t> m_meshOrder;
    std::vector<std::uint32_t> m_levelList;
    std::vector<Level> m_levels;              // parallel to m_levelList
    std::array<std::uint8_t, scene::kMaxLoa + 1> m_levelSlot{};  // level -> 1 + index into m_levels, or 0
    Aabb m_bounds_m;
    std::uint32_t m_skippedMeshes = 0;
};

/// Builds the layout of a scene:
///  1. Drops invalid meshes (see SceneLayout::skippedMeshes()) and gives each the Material of its
///     kind, first vertex and ground class (materialOf()). A mesh with non-finite or inverted baked bounds gets
///     the bounds of its vertices.
///  2. Partitions the meshes by (material, textured, loaMask), in that order of keys (textured: a
///     vertex of the mesh has a surface other than Abstract), and sorts each
///     partition by the Morton code of its bounds' xy centre (16 bits per axis over the
///     square that holds the scene's xy bounds, so that quadtree cells are square). A mesh shared by several LOAs (a landmark) has one loaMask, so it is laid out once.
///  3. Cuts each partition along its Morton order into clusters of at most targetClusterTriangles:
///     first at quadtree cell boundaries until a cell fits, then consecutive cells are joined while
///     they fit and the joined box is no larger (in xy half-perimeter) than the two apart. A
///     cluster never mixes partitions.
///  4. Copies each mesh's index range into the new buffer in cluster order.
///  5. Builds a binary BVH (median split on the longest axis of the cluster centres, one cluster a
///     leaf) over the clusters of each level in loaLevels().
/// Dynamic landmarks are culled by grown bounds, not by their baked ones: each dynamic landmark
/// mesh's box is joined with itself scaled about its landmark's base centre (scene::SceneDynamicLandmark,
/// matched by feature id; unmatched ones take the largest scale of the table about their own base
/// centre) by the landmark's largest scale 1 + (dEnd - dStart) / (4 dStart) (landmarkScale()), and
/// then grown in x and y by dynamicLandmarkMarginRadii times the largest enlarged radius
/// (radius * largest scale) of the table, for the collision displacement of LandmarkLayout. That
/// displacement has no hard bound: the margin is generous for city landmarks (a few enlarged
/// footprints), and a larger option value culls them later.
/// Deterministic: the same scene and options give the same layout. Takes about 35 ms for 99k
/// meshes and 36M indices (most of it the 140 MB copy, whose buffer is allocated for transparent
/// huge pages); from SceneTables, which checks every index value, about 55 ms.
SceneLayout buildSceneLayout(const SceneTables& scene, const SceneLayoutOptions& options = {});
/// The same for a validated scene file (its indices are known to be in range, so they are not
/// checked again).
SceneLayout buildSceneLayout(const scene::SceneFile& scene, const SceneLayoutOptions& options = {});

}  // namespace cw::render
