#pragma once
// Façade's initialisation of a photo's pose: the rotation from the vanishing directions of its
// edges on axis-parallel model edges, then the camera centre linearly (each straight edge's
// observed line and the camera centre span a plane that must contain the model edge).

#include <array>
#include <optional>
#include <vector>

#include <cw/photomodel/Project.h>

#include "EdgeCost.h"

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

}  // namespace cw::photomodel::detail
