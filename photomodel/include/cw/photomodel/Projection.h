#pragma once
/// \file
/// The block model as one photo sees it, for drawing it over the photo (`citywall model mark`):
/// each model edge an observation could be linked to, projected through the photo's camera
/// (lens distortion included) from a pose.
///
///     const PhotoPose pose = startingPose(project, photo);            // before any solve
///     for (const ProjectedEdge& e : projectModel(project, params, photo, pose)) draw(e.polyline_px);
///     EdgeObservation link = linkTo(e, photo, segment_px);            // what the user marked
///
/// The edges are those the solver's edge objective knows (Solver.h): every edge [i, j] of a
/// polyhedral block, and of a cylinder or cone its two silhouette lines and its rims, exactly as
/// the cost functions place them.

#include <array>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cw/photomodel/Project.h>
#include <cw/photomodel/Solver.h>

namespace cw::photomodel {

/// Where a photo was taken from: p_world = R_world_camera * p_camera + position_m (camera axes:
/// x right, y down, z forward), as PhotoResult has it.
struct PhotoPose {
    glm::dquat R_world_camera{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 position_m{0.0};
};

/// The pose the solver starts photo `photo` from, at the file's parameters: Façade's from the
/// photo's edges where they give one (two model directions, two edges each), else its guess.
/// \throws cw::Error naming the project file and the photo when it has neither.
PhotoPose startingPose(const Project& project, int photo);

/// The pose a solve found for a photo.
inline PhotoPose solvedPose(const PhotoResult& result) noexcept { return {result.rotation_wxyz, result.position_m}; }

/// One model edge in a photo, and which link it would be.
struct ProjectedEdge {
    int block = 0;
    EdgeKind kind = EdgeKind::Vertices;
    std::array<int, 2> vertices{};         ///< EdgeKind::Vertices: i < j
    /// The photo's (distorted) pixels, pixel centres at integers: a straight edge sampled so that
    /// it bends as the lens bends it, a rim its visible arc (the whole rim seen from above). The
    /// part behind the camera is cut off; empty when nothing is in front of it.
    std::vector<glm::dvec2> polyline_px;
    /// One of its faces faces the camera (back-face rule; other blocks hiding it are not
    /// considered). Silhouettes and rims always face it.
    bool facing = true;

    /// Whether `edge` (of any photo) is a link to this model edge.
    bool links(const EdgeObservation& edge) const noexcept;
};

/// Every model edge of `params` (flat, as parameterOffsets() lays them out) seen from `pose`
/// through photo `photo`'s camera, block after block (a block's edges in primitiveEdges() order,
/// a round block's as silhouette-left, silhouette-right, rim-top, rim-bottom; a cone has no rim-top).
std::vector<ProjectedEdge> projectModel(const Project& project, const std::vector<double>& params, int photo,
                                        const PhotoPose& pose);

/// The observation linking `segment_px` (x0, y0, x1, y1 in photo `photo`'s pixels) to `edge`.
EdgeObservation linkTo(const ProjectedEdge& edge, int photo, const std::array<double, 4>& segment_px) noexcept;

/// Distance in pixels from `p_px` to the polyline (its nearest segment); infinity when empty.
double distanceTo(const std::vector<glm::dvec2>& polyline_px, glm::dvec2 p_px) noexcept;

}  // namespace cw::photomodel
