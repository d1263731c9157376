#pragma once
// Façade's initialisation: a photo's rotation from the vanishing directions of its edges on
// model edges along their block's axes, then the camera centres and the structure linearly (each
// straight edge's observed line and the camera centre span a plane that must contain the model
// edge), per photo (poseFromEdges) or over all photos at once (linearStart).

#include <array>
#include <optional>
#include <vector>

#include <cw/photomodel/Project.h>

#include "EdgeCost.h"
#include "ParameterTies.h"

namespace cw::photomodel::detail {

/// Angle-axis R_camera_world, then the camera centre in the world.
using Pose = std::array<double, 6>;

/// An upright camera at the guess, looking at its look_at_m.
Pose poseFromGuess(const PoseGuess& guess);

/// The segment's endpoints with the photo's lens distortion removed (ideal pinhole pixels).
std::array<double, 4> undistortSegment(const tracking::CameraIntrinsics& camera, const std::array<double, 4>& segment_px);

/// The pose of photo `photo` from its straight edges and the model at `params` (flat); the sign
/// ambiguities of the vanishing directions are settled by the guess where there is one, else by
/// which candidate puts the model in front of the camera with the smallest line residual.
/// std::nullopt when the edges give fewer than two vanishing directions or no centre.
std::optional<Pose> poseFromEdges(const Project& project, int photo, const std::vector<double>& params,
                                  const std::vector<std::array<double, 4>>& ideal_px, const PinholeK& k,
                                  const std::optional<Pose>& guess);

/// Façade's linear step. With every photo's rotation known (`poses`' angle-axis; their centres
/// are ignored), a straight edge on a polyhedral block must lie in the plane through the camera
/// centre C and the observed line: n_world . (X(u) - C) = 0 for both endpoints, and X is affine in
/// the structure unknowns u (the blocks' yaws are given), so every centre and every unknown the
/// straight edges see come out of one linear least squares over all photos, the fixed parameters
/// giving the scale. Solved twice, the second time weighting each equation by f / depth so that it
/// is in pixels. Unknowns no straight edge sees keep their values in `unknowns`.
/// std::nullopt when the system is rank-deficient, or the solution puts a dimension at or below
/// zero or a photo's edges behind it: the caller keeps its start.
struct LinearStart {
    std::vector<double> unknowns;
    std::vector<Pose> poses;  ///< the given rotations with the solved centres
};
std::optional<LinearStart> linearStart(const Project& project, const ParameterTies& ties, const std::vector<double>& unknowns,
                                       const std::vector<Pose>& poses, const std::vector<std::array<double, 4>>& ideal_px);

}  // namespace cw::photomodel::detail
