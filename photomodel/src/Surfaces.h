#pragma once
// The solved model's surfaces before triangulation, shared by the plain mesher (Mesh.cpp) and the
// texturer (Texturing.cpp), which lays a chart over each: every planar face as a convex polygon,
// and the side of each cylinder or cone as one round surface (a chart of its own, unrolled).

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include <cw/photomodel/Geometry.h>
#include <cw/photomodel/Mesh.h>
#include <cw/photomodel/Project.h>

namespace cw::photomodel::detail {

/// A convex planar polygon, counter-clockwise seen from outside.
struct PlanarSurface {
    std::vector<glm::dvec3> corners_m;
    glm::dvec3 normal{0.0, 0.0, 1.0};  ///< unit, outwards
    /// A child's base, standing on its parent's top: inside the model, never seen (texturing
    /// leaves it to the fill; only a depth map finer than a texel could tell it from the walls).
    bool onParent = false;
};

/// The side of a vertical cylinder or cone, drawn with `segments` flat facets.
struct RoundSide {
    RoundBlock<double> round;
    int segments = 32;

    double height_m() const { return round.top_m[2] - round.bottom_m[2]; }
    /// The point at `angle_rad` about the axis (from +x, counter-clockwise from above) and
    /// `t` of the way up (0: bottom rim, 1: top rim or apex).
    glm::dvec3 point(double angle_rad, double t) const;
    /// The outward normal there (tilted up by a cone's slope).
    glm::dvec3 normal(double angle_rad) const;
};

struct BlockSurfaces {
    std::vector<PlanarSurface> planar;  ///< faces of polyhedra; a round block's base and top cap
    std::optional<RoundSide> side;
};

/// Every block's surfaces at the flat parameters `params`.
std::vector<BlockSurfaces> modelSurfaces(const Project& project, const std::vector<double>& params, int roundSegments);

/// Appends `surface` as a triangle fan with its flat normal; `uv`, when given, maps each corner to
/// its texture coordinates (ModelMesh::uvs).
void appendPlanar(ModelMesh& mesh, const PlanarSurface& surface, const std::function<glm::vec2(const glm::dvec3&)>& uv = {});

/// Appends `side` as `side.segments` facets with smooth normals; `uv`, when given, maps (angle, t)
/// to texture coordinates, for angles running 0 .. 2 pi (the seam's vertices are duplicated).
void appendRoundSide(ModelMesh& mesh, const RoundSide& side, const std::function<glm::vec2(double, double)>& uv = {});

}  // namespace cw::photomodel::detail
