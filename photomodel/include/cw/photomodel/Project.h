#pragma once
/// \file
/// A Façade-style modelling project (`PROJECT.json`, issue 15): photos with their camera models,
/// a tree of parametric blocks, ties and fixed values among the block parameters, and the edges
/// the user linked between model and photos.
///
/// World frame: x east, y north, z up, metres, origin at the base centre of the first block.
/// Block frame: origin at the base centre, x along the width, y along the depth, z up. A child
/// stands on its parent's top (z = the parent's height_m) at offset_m in the parent's frame,
/// turned by yaw_deg about z; the first block may have position_m and yaw_deg in the world.
///
/// Vertex numbers (normative, issue 15):
///   box      v0..v3 base (-w/2,-d/2,0) (w/2,-d/2,0) (w/2,d/2,0) (-w/2,d/2,0); v4..v7 the same at z = h
///   wedge    v0..v3 base; v4 = (-w/2, 0, h), v5 = (w/2, 0, h)          (gable roof, ridge along x)
///   hip      v0..v3 base; v4 = (-w/2 + d/2, 0, h), v5 = (w/2 - d/2, 0, h)
///   pyramid  v0..v3 base; v4 = (0, 0, h)
///   cylinder, cone: no vertices; edges "silhouette-left", "silhouette-right", "rim-top", "rim-bottom"
///   (a cone's top rim is its apex, so a cone has no "rim-top").

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include <cw/tracking/CameraModel.h>

namespace cw::photomodel {

enum class PrimitiveType { Box, Wedge, Hip, Pyramid, Cylinder, Cone };

/// "box", "wedge", ... as the file spells them.
std::string_view primitiveName(PrimitiveType type) noexcept;
/// The parameter names of `type` in their fixed order (the order of Block::params).
std::span<const std::string_view> parameterNames(PrimitiveType type) noexcept;
/// How many numbered vertices `type` has (0 for cylinder and cone).
int vertexCount(PrimitiveType type) noexcept;

struct Block {
    std::string id;
    PrimitiveType type = PrimitiveType::Box;
    std::vector<double> params;      ///< in parameterNames(type) order: the initial values
    int parent = -1;                 ///< index into Project::blocks, always < this block's index; -1: the first block
    glm::dvec2 offset_m{0.0};        ///< in the parent's frame (children only)
    glm::dvec3 position_m{0.0};      ///< in the world (the first block only)
    double yaw_deg = 0.0;            ///< about z, from the parent's frame (or the world's)
};

struct PoseGuess {
    glm::dvec3 position_m{0.0};  ///< camera centre, world frame
    glm::dvec3 look_at_m{0.0};   ///< a world point on the optical axis; the camera is upright (no roll)
};

struct Photo {
    std::string id;
    std::filesystem::path image;         ///< as given, relative to the project file's folder
    std::filesystem::path camera;        ///< camera.json, as given
    tracking::CameraIntrinsics intrinsics;
    std::optional<PoseGuess> guess;
};

enum class EdgeKind { Vertices, SilhouetteLeft, SilhouetteRight, RimTop, RimBottom };

/// One block parameter: Project::blocks[block].params[param].
struct ParameterRef {
    int block = 0;
    int param = 0;
    auto operator<=>(const ParameterRef&) const = default;
};

struct EdgeObservation {
    int photo = 0;                  ///< index into Project::photos
    int block = 0;                  ///< index into Project::blocks
    EdgeKind kind = EdgeKind::Vertices;
    std::array<int, 2> vertices{};  ///< for EdgeKind::Vertices
    /// x0, y0, x1, y1 in the photo's (distorted) pixels. For rims both endpoints lie on the rim.
    std::array<double, 4> segment_px{};
};

struct Project {
    std::filesystem::path source;   ///< the file it came from (messages name it)
    std::vector<Photo> photos;
    std::vector<Block> blocks;
    std::vector<std::array<ParameterRef, 2>> equal;
    std::vector<std::pair<ParameterRef, double>> fixed;
    std::vector<EdgeObservation> edges;
};

/// "body.width_m".
std::string parameterLabel(const Project& project, ParameterRef ref);
/// "body" (box) edge [0, 1] / "spire" (cylinder) silhouette-left: for messages and reports.
std::string edgeLabel(const Project& project, const EdgeObservation& edge);

/// Reads camera.json files for parseProject: given the path as the project file spells it,
/// resolved against the project's folder.
using CameraLoader = std::function<tracking::CameraIntrinsics(const std::filesystem::path&)>;

/// Reads `path` and the camera files it names (relative to its folder). Throws cw::Error, one line
/// naming the file and the entry, for every malformed input: an unknown key, an unknown block type,
/// a parent that does not exist or comes later, an edge naming a vertex the primitive lacks, a
/// parameter in equal/fixed that does not exist, an unknown photo id, a non-finite number.
Project readProjectFile(const std::filesystem::path& path);

/// The same checks for `text`; `source` starts every message, `loadCamera` reads the cameras.
Project parseProject(std::string_view text, const std::filesystem::path& source, const CameraLoader& loadCamera);

}  // namespace cw::photomodel
