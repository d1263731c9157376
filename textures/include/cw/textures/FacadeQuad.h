#pragma once
/// \file
/// A facade's quad proposed from the photo's line segments, so that a plain facade is one click
/// in `citywall texture pick`:
///
///     const std::optional<FacadeQuadProposal> quad = proposeFacadeQuad(photo);            // the whole facade
///     const std::optional<FacadeQuadProposal> near = proposeFacadeQuad(photo, click_px);  // around a click
///
/// How: LSD segments (OpenCV's createLineSegmentDetector) on a copy of at most ~1200 px, split
/// into a near-vertical and a near-horizontal family; each family's vanishing point is found by
/// RANSAC over pairs of long segments (support: the length of the segments pointing at it within
/// 1.5 degrees) and refined by weighted least squares. Every line through a vanishing point is then
/// one number (where it crosses the image's middle row or column), and the segments' lengths form
/// a histogram over it whose peaks are the family's strong lines (at least a third of the
/// strongest). The quad is bounded by the outermost strong lines of each family or, for a click,
/// by the nearest strong lines on either side of it.

#include <array>
#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cw/textures/PhotoPixels.h>

namespace cw::textures {

/// Upper-left, upper-right, lower-right, lower-left corners in pixel coordinates (PhotoPixels.h).
using Quad_px = std::array<glm::dvec2, 4>;

/// Whether `corners_px` is a convex quad in the order UL, UR, LR, LL: clockwise on screen (y down),
/// every turn the same way. What a rectify node's corners_px must be.
bool isClockwiseConvexQuad(const Quad_px& corners_px) noexcept;

struct FacadeQuadProposal {
    Quad_px corners_px;
    /// The families' vanishing points, homogeneous in pixel coordinates (z = 0: at infinity).
    glm::dvec3 verticalVanishing_px{0.0};
    glm::dvec3 horizontalVanishing_px{0.0};
    int segmentCount = 0;  ///< LSD segments long enough to vote
};

/// The facade quad of `photo`, around `click_px` when given. Nothing when the photo shows too few
/// lines of either family (or, for a click, no strong line on some side of it).
std::optional<FacadeQuadProposal> proposeFacadeQuad(const PhotoPixels& photo, std::optional<glm::dvec2> click_px = {});

}  // namespace cw::textures
