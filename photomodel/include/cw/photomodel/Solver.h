#pragma once
/// \file
/// solveModel(): every block parameter and every photo's pose (and, on request, the focal length
/// and the radial distortion) from the edges linked in the photos, by Façade's edge objective
/// (Debevec, Taylor, Malik 1996): the distance in pixels of points of each observed segment
/// (undistorted) from the projected model edge's infinite line, under a robust (Huber) loss.
/// Initialised as Façade does: each photo's rotation from the vanishing directions of its edges on
/// model edges along their block's axes, then every camera centre and the structure at once by
/// linear least squares, then each pose alone, then everything jointly.

#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cw/photomodel/Project.h>

namespace cw::photomodel {

struct SolveOptions {
    bool refineFocal = false;       ///< one focal-length factor per camera file, shared by its photos
    /// Radial distortion k1, k2 per camera file, shared by its photos, from the file's values (its
    /// p1, p2, k3 stay as they are): for lenses whose camera file has none, or a poor one.
    bool refineDistortion = false;
    double robustScale_px = 1.5;    ///< Huber's scale; an edge beyond 3x this is reported as distrusted
    int maxIterations = 200;
};

struct ParameterResult {
    std::string name;        ///< "body.width_m"
    double value_m = 0.0;
    double stddev_m = 0.0;   ///< 0 for fixed parameters
    bool fixed = false;
};

struct PhotoResult {
    std::string id;
    glm::dvec3 position_m{0.0};   ///< camera centre, world frame
    glm::dquat rotation_wxyz{1.0, 0.0, 0.0, 0.0};  ///< R_world_camera (camera axes: x right, y down, z forward)
    double fx_px = 0.0, fy_px = 0.0;  ///< after refinement (as the camera file has them without --refine-focal)
    double k1 = 0.0, k2 = 0.0;        ///< radial distortion (OpenCV's model) after refinement (the file's without it)
    double rms_px = 0.0;          ///< over its edges' points
    int edges = 0;
};

struct EdgeResult {
    std::string label;       ///< edgeLabel()
    std::string photo;
    double rms_px = 0.0;     ///< distance of the segment's points from the model edge's image
    bool distrusted = false; ///< rms_px > 3 x the robust scale: probably a wrong link
};

struct ModelSolution {
    std::vector<double> params;            ///< flat, every block (parameterOffsets())
    std::vector<ParameterResult> parameters;
    std::vector<PhotoResult> photos;
    std::vector<EdgeResult> edges;
    double edgeRms_px = 0.0;
    int iterations = 0;
    bool converged = false;                 ///< Ceres reported convergence
};

/// \throws cw::Error, one line naming what is missing, for unsolvable input: nothing fixes the
/// scale, a photo with fewer than 3 edges, a parameter no edge constrains, a degenerate
/// configuration (no pose or a rank-deficient covariance).
ModelSolution solveModel(const Project& project, const SolveOptions& options = {});

}  // namespace cw::photomodel
