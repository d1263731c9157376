#pragma once
/// \file
/// View frustum culling of a SceneLayout's clusters into indirect draw commands. The same call
/// serves both eyes of a stereo pair (pass both clip matrices: a cluster is drawn when any eye sees
/// it, so one command list draws both) and shadow maps (pass the light's orthographic clip matrix).
///
///     std::vector<DrawCommand> commands;   // keep it: after the first frame nothing is allocated
///     const glm::dmat4 clip_city[] = {P_left * T_leftEye_city, P_right * T_rightEye_city};
///     const CullStats stats = cullLoa(layout, level, clip_city, commands, ClipDepth::ZeroToOne);
///     glNamedBufferSubData(indirect, 0, commands.size() * sizeof(DrawCommand), commands.data());
///     glMultiDrawElementsIndirect(GL_TRIANGLES, GL_UNSIGNED_INT, nullptr, GLsizei(commands.size()), 0);
///
/// CPU only, no GL context; every function is safe to call from any thread on a shared layout.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include <cw/render/SceneLayout.h>

namespace cw::render {

/// The clip-space depth range a projection maps the view volume onto.
enum class ClipDepth {
    /// OpenGL's default: -w <= z <= w (glm::perspective, glm::frustum, glm::ortho).
    NegativeOneToOne,
    /// glClipControl(..., GL_ZERO_TO_ONE): 0 <= z <= w, reversed Z included (near at z = w, far
    /// at z = 0), and infinite far. Every such volume lies inside the NegativeOneToOne one, so
    /// culling a zero-to-one matrix as NegativeOneToOne is correct, only less tight near the eye.
    ZeroToOne,
};

/// The planes of a view volume, Gribb and Hartmann's extraction from the rows of the clip matrix.
/// A point p (city frame) is inside a plane when dot(plane.xyz, p) + plane.w >= 0; xyz is a unit
/// normal pointing inwards, so plane.w is minus the signed distance of the origin, metres.
struct FrustumPlanes {
    std::array<glm::dvec4, 6> planes{};
    /// Planes in use, from planes[0] on. Planes whose normal vanishes (below 1e-6 of the longest
    /// one: the far plane of an infinite projection) or is not finite are dropped; with none left
    /// everything is inside.
    std::uint32_t count = 0;
};

/// The planes of clip_city (projection * view: city frame to clip space).
FrustumPlanes frustumPlanes(const glm::dmat4& clip_city, ClipDepth depth) noexcept;

/// Where a box lies relative to a view volume.
enum class Containment { Outside, Intersects, Inside };

/// Classifies a box by its p- and n-vertices per plane. Conservative: a box reported Outside is
/// entirely outside one plane, but a box outside the volume near its corners may be reported
/// Intersects. An empty box is Outside.
Containment classify(const FrustumPlanes& frustum, const Aabb& box) noexcept;

/// What one cullLoa() did.
struct CullStats {
    std::uint32_t nodesVisited = 0;     ///< BVH nodes tested (subtrees inside a volume are not)
    std::uint32_t clustersVisible = 0;  ///< clusters drawn
    std::uint32_t clustersCulled = 0;   ///< clusters of the level not drawn
    std::uint64_t triangles = 0;        ///< triangles drawn
    std::uint32_t commands = 0;         ///< commands written (visible clusters after merging)
};

/// How many view volumes one BVH traversal tests together; more are culled in further passes.
inline constexpr std::size_t kMaxFrustaPerPass = 8;

/// Replaces `out` with the draw commands of the clusters of LOA `level` that intersect any of the
/// view volumes `clip_city` (city frame to clip space, one per eye or light; perspective,
/// off-axis, reversed-Z, infinite-far and orthographic all work). Walks the level's BVH, skipping
/// the plane tests below a node that lies inside one volume. Commands follow the index buffer
/// order, and neighbouring visible clusters of one material are merged into one command: with
/// everything visible, one command per material run. No clip matrices, or a level the layout does
/// not have, give no commands. `out` is cleared and reused: once its capacity has reached the
/// level's cluster count (twice that with more than kMaxFrustaPerPass matrices) nothing is
/// allocated. Cull bounds are tested (Cluster::cullBounds_m), so dynamic landmarks scaled and
/// displaced by the shaders are kept.
CullStats cullLoa(const SceneLayout& layout, std::uint32_t level, std::span<const glm::dmat4> clip_city,
                  std::vector<DrawCommand>& out, ClipDepth depth = ClipDepth::NegativeOneToOne) noexcept;

}  // namespace cw::render
