#pragma once
/// \file
/// The scene on the GPU: one vertex buffer (scene::SceneVertex unchanged), one index buffer (SceneLayout's
/// reordered indices), one vertex array, the material buffer read at baseInstance, the ground plane
/// (four vertices of its own), the dynamic landmark uniform blocks, and the per-frame indirect
/// command buffer every geometry pass draws from.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec4.hpp>

#include <cw/render/DynamicLandmarks.h>
#include <cw/scene/SceneFile.h>
#include <cw/render/SceneLayout.h>

#include "SceneTextures.h"
#include "gl/GlObjects.h"

namespace cw::render::detail {

/// The renderer's own material between SceneLayout's seven and its terrain ones: the ground plane.
inline constexpr std::uint32_t kMaterialGround = 7;
inline constexpr std::uint32_t kMaterialCount = static_cast<std::uint32_t>(Material::TerrainWater) + 1;

/// Bit (1 << material) sets of materials.
using MaterialMask = std::uint32_t;
inline constexpr MaterialMask kAllMaterials = (1u << kMaterialCount) - 1u;
/// What the landmark clip zones cut (landmarks.glsl clippedMaterial()): drawn double-sided while
/// a zone is active, so their cut-open insides show.
inline constexpr MaterialMask kClippedMaterials = (1u << static_cast<std::uint32_t>(Material::Block)) |
                                                  (1u << static_cast<std::uint32_t>(Material::Cell)) |
                                                  (1u << static_cast<std::uint32_t>(Material::Building));
/// Flat materials that cast no shadow worth drawing. The terrain is an open surface seen from
/// above: the shadow pass culls front faces, so it would draw nothing of it anyway.
inline constexpr MaterialMask kFlatMaterials = (1u << static_cast<std::uint32_t>(Material::Road)) |
                                               (1u << static_cast<std::uint32_t>(Material::Water)) |
                                               (1u << static_cast<std::uint32_t>(Material::TerrainOpen)) |
                                               (1u << static_cast<std::uint32_t>(Material::TerrainStreet)) |
                                               (1u << static_cast<std::uint32_t>(Material::TerrainBuilding)) |
                                               (1u << static_cast<std::uint32_t>(Material::TerrainWater));

/// A range of this frame's commands: one glMultiDrawElementsIndirect.
struct DrawRange {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
    std::uint64_t triangles = 0;
    bool empty() const noexcept { return count == 0; }
};

class GpuScene {
public:
    /// Builds the layout and uploads everything; throws cw::Error when the scene does not fit (more
    /// vertices than 32-bit indices reach).
    static GpuScene create(const scene::SceneFile& scene);

    const SceneLayout& layout() const noexcept { return m_layout; }
    /// The scene's baked bounds (city frame); empty for a scene with nothing to draw.
    const Aabb& bounds() const noexcept { return m_bounds; }
    /// The bounds of what may cast shadows in `level`: cull bounds, which include the room a dynamic
    /// landmark may grow into.
    Aabb casterBounds(std::uint32_t level) const noexcept;

    /// Uploads this frame's landmark instances (at most kMaxDynamicLandmarks; empty: none scaled)
    /// and the clip circles of the enlarged ones.
    void setLandmarks(std::span<const LandmarkInstance> instances) noexcept;
    /// Whether a landmark is enlarged this frame, so the clip zones cut something.
    bool clipping() const noexcept { return m_clipCircles > 0; }

    /// Starts a frame's command list.
    void beginCommands() noexcept { m_commands.clear(); }
    /// Appends culled commands (cullLoa()) to the frame's list, cluster by cluster, keeping those
    /// of `materials`. While a clip zone is active, the clusters of clipped materials that reach
    /// into one go to `clipped` (to be drawn with a discarding program: only they pay for it), all
    /// others to `plain`. With `sortFrom_city_m`, each range is ordered front to back from that
    /// point, so the depth test rejects hidden fragments before they are shaded; without, index
    /// order is kept. With `far` as well, the plain clusters whose nearest point lies `farFrom_m` or
    /// more from that point go to `far` instead (after `plain` in the order: still front to back),
    /// for the G-buffer's far-field program. With `abstract`, the plain clusters with no textured
    /// surface (Cluster::textured) go there instead, whatever their distance: the untextured
    /// program draws them, which a software rasterizer runs at a fraction of the textured one's
    /// cost (it pays for every branch of a shader). Neighbouring clusters that stay neighbours are
    /// merged into one command.
    void addCommands(std::span<const DrawCommand> commands, MaterialMask materials, const glm::vec3* sortFrom_city_m,
                     DrawRange& plain, DrawRange& clipped, DrawRange* far = nullptr,
                     float farFrom_m = std::numeric_limits<float>::infinity(), DrawRange* abstract = nullptr);
    /// Uploads the frame's command list (one orphaning upload per frame).
    void uploadCommands() noexcept;

    /// The materials, facades and texture arrays.
    const SceneTextures& textures() const noexcept { return *m_textures; }

    /// Binds the vertex array, the landmark block, the indirect buffer and the textures for the
    /// geometry passes.
    void bind() const noexcept;
    /// One glMultiDrawElementsIndirect of an uploaded range (nothing for an empty one).
    void draw(const DrawRange& range) const noexcept;
    /// The ground plane (two triangles) with one instanced draw, through its own vertex array
    /// (the scene's is bound again afterwards).
    void drawGround() const noexcept;

private:
    GpuScene() = default;

    SceneLayout m_layout;
    Aabb m_bounds;
    gl::Buffer m_vertices;
    gl::Buffer m_indices;
    gl::Buffer m_materials;
    gl::Buffer m_landmarkBlock;        // per frame: instances and clip circles
    gl::Buffer m_landmarkCentreBlock;  // once: base centres
    gl::Buffer m_indirect;
    gl::VertexArray m_vertexArray;
    gl::Buffer m_groundVertices;
    gl::Buffer m_groundIndices;
    gl::VertexArray m_groundVertexArray;
    std::size_t m_landmarkCount = 0;           // dynamic landmarks the shaders know (at most kMaxDynamicLandmarks)
    std::vector<std::byte> m_landmarkScratch;  // the per-frame uniform block as uploaded
    std::uint32_t m_clipCircles = 0;
    std::vector<glm::vec3> m_circles_m;  // this frame's clip zones: centre xy, radius
    std::vector<DrawCommand> m_commands;
    /// A command with its sort key and its place in the list: sorting by both is a stable sort
    /// by key that allocates nothing (std::stable_sort takes a buffer per call).
    struct SortEntry {
        float key;
        std::uint32_t sequence;
        DrawCommand command;
    };
    std::vector<SortEntry> m_sortScratch[3];  // plain, clipped, abstract
    std::size_t m_indirectCapacity = 0;
    std::optional<SceneTextures> m_textures;
};

}  // namespace cw::render::detail
