// The block model projected into one photo: straight edges sampled through the lens, round
// blocks' silhouettes placed as EdgeCost places them, rims as their visible arcs.

#include <cw/photomodel/Projection.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <ceres/rotation.h>

#include <cw/core/Error.h>
#include <cw/photomodel/Geometry.h>

#include "Initialisation.h"

namespace cw::photomodel {
namespace {

/// Nearer than this to the camera's plane a point is not projected (the lens model means nothing there).
constexpr double kNear_m = 0.05;
/// Points along a straight edge when the lens bends lines, and along a rim's arc.
constexpr int kLineSamples = 24;
constexpr int kRimSamples = 48;

glm::dvec3 vec(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }

struct View {
    const tracking::CameraIntrinsics& camera;
    glm::dmat3 R_camera_world;
    glm::dvec3 centre_m;

    glm::dvec3 toCamera(const glm::dvec3& p_world) const { return R_camera_world * (p_world - centre_m); }
    bool straightLines() const {
        return std::all_of(camera.distortion.begin(), camera.distortion.end(), [](double k) { return k == 0.0; });
    }

    /// a-b (world) in pixels: the part in front of the camera, sampled where the lens bends it.
    std::vector<glm::dvec2> segment(const glm::dvec3& a_world, const glm::dvec3& b_world) const {
        const glm::dvec3 a = toCamera(a_world), b = toCamera(b_world);
        double t0 = 0.0, t1 = 1.0;
        if (a.z < kNear_m && b.z < kNear_m) return {};
        if (a.z < kNear_m) t0 = (kNear_m - a.z) / (b.z - a.z);
        if (b.z < kNear_m) t1 = (kNear_m - a.z) / (b.z - a.z);
        const int samples = straightLines() ? 2 : kLineSamples;
        std::vector<glm::dvec2> polyline;
        for (int i = 0; i < samples; ++i) {
            const double t = t0 + (t1 - t0) * i / (samples - 1);
            if (const std::optional<glm::dvec2> p = tracking::projectToPixel(camera, a + t * (b - a))) polyline.push_back(*p);
        }
        return polyline;
    }
};

PhotoPose poseOf(const detail::Pose& pose) {
    double q[4];
    ceres::AngleAxisToQuaternion(pose.data(), q);  // R_camera_world
    return {glm::conjugate(glm::normalize(glm::dquat(q[0], q[1], q[2], q[3]))), {pose[3], pose[4], pose[5]}};
}

void addPolyhedron(const Project& project, const std::vector<int>& offsets, const std::vector<BlockFrame<double>>& frames,
                   const std::vector<double>& params, int b, const View& view, std::vector<ProjectedEdge>& out) {
    const PrimitiveType type = project.blocks[static_cast<std::size_t>(b)].type;
    const auto vertex = [&](int v) { return vec(worldVertex(project, offsets, frames, params.data(), b, v)); };
    const std::span<const Face> faces = primitiveFaces(type);
    std::vector<bool> facing;
    for (const Face& face : faces) {
        const glm::dvec3 normal = glm::cross(vertex(face[1]) - vertex(face[0]), vertex(face[2]) - vertex(face[0]));
        facing.push_back(glm::dot(normal, view.centre_m - vertex(face[0])) > 0.0);
    }
    for (const std::array<int, 2>& e : primitiveEdges(type)) {
        ProjectedEdge edge{b, EdgeKind::Vertices, e, view.segment(vertex(e[0]), vertex(e[1])), false};
        for (std::size_t f = 0; f < faces.size(); ++f)
            for (std::size_t i = 0; i < faces[f].size(); ++i) {
                const int p = faces[f][i], q = faces[f][(i + 1) % faces[f].size()];
                if (facing[f] && std::min(p, q) == e[0] && std::max(p, q) == e[1]) edge.facing = true;
            }
        out.push_back(std::move(edge));
    }
}

/// The silhouette generators of a vertical cylinder or cone, as EdgeCost::silhouette() has them:
/// where the tangent planes through the camera centre touch it; false when the camera is inside.
bool silhouettes(const RoundBlock<double>& round, bool cone, const View& view, std::array<std::array<glm::dvec3, 2>, 2>& lines) {
    const glm::dvec3 bottom = vec(round.bottom_m), top = vec(round.top_m), centre = view.centre_m;
    glm::dvec2 from(centre);
    if (cone) {
        const double dz = centre.z - top.z;
        if (std::abs(dz) < 1e-9) return false;
        from = glm::dvec2(top) + (glm::dvec2(centre) - glm::dvec2(top)) * ((bottom.z - top.z) / dz);
    }
    const glm::dvec2 u = from - glm::dvec2(bottom);
    const double dist = glm::length(u);
    if (dist <= round.radiusBottom_m * (1.0 + 1e-9)) return false;
    const double cosA = round.radiusBottom_m / dist, sinA = std::sqrt(1.0 - cosA * cosA);
    const glm::dvec2 w(-u.y / dist, u.x / dist);
    const glm::dvec3 right_world = glm::transpose(view.R_camera_world)[0];  // the camera's x axis
    const double side = glm::dot(w, glm::dvec2(right_world)) > 0.0 ? 1.0 : -1.0;
    for (int i = 0; i < 2; ++i) {
        const double sign = i == 1 ? side : -side;  // 0: left, 1: right
        const auto tangent = [&](double radius, double z) {
            return glm::dvec3(glm::dvec2(bottom) + radius * (cosA * u / dist + sign * sinA * w), z);
        };
        lines[static_cast<std::size_t>(i)] = {tangent(round.radiusBottom_m, bottom.z), cone ? top : tangent(round.radiusTop_m, top.z)};
    }
    return true;
}

/// A rim's visible arc: between the tangent points seen from the camera, or all of it from above.
std::vector<glm::dvec2> rim(const glm::dvec3& axis, double radius, bool top, const View& view) {
    const glm::dvec2 toCamera = glm::dvec2(view.centre_m) - glm::dvec2(axis);
    const double distance = glm::length(toCamera);
    const bool whole = (top && view.centre_m.z > axis.z) || distance <= radius;
    const double theta = std::atan2(toCamera.y, toCamera.x);
    const double half = whole ? std::numbers::pi : std::acos(radius / distance);
    std::vector<glm::dvec2> polyline;
    for (int i = 0; i <= kRimSamples; ++i) {
        const double angle = theta - half + 2.0 * half * i / kRimSamples;
        const glm::dvec3 p_camera = view.toCamera(axis + radius * glm::dvec3(std::cos(angle), std::sin(angle), 0.0));
        if (p_camera.z < kNear_m) continue;
        if (const std::optional<glm::dvec2> p = tracking::projectToPixel(view.camera, p_camera)) polyline.push_back(*p);
    }
    return polyline;
}

void addRound(const Project& project, const std::vector<int>& offsets, const std::vector<BlockFrame<double>>& frames,
              const std::vector<double>& params, int b, const View& view, std::vector<ProjectedEdge>& out) {
    const RoundBlock<double> round = roundBlock(project, offsets, frames, params.data(), b);
    const bool cone = project.blocks[static_cast<std::size_t>(b)].type == PrimitiveType::Cone;
    std::array<std::array<glm::dvec3, 2>, 2> lines;
    if (silhouettes(round, cone, view, lines)) {
        out.push_back({b, EdgeKind::SilhouetteLeft, {}, view.segment(lines[0][0], lines[0][1]), true});
        out.push_back({b, EdgeKind::SilhouetteRight, {}, view.segment(lines[1][0], lines[1][1]), true});
    }
    if (!cone) out.push_back({b, EdgeKind::RimTop, {}, rim(vec(round.top_m), round.radiusTop_m, true, view), true});
    out.push_back({b, EdgeKind::RimBottom, {}, rim(vec(round.bottom_m), round.radiusBottom_m, false, view), true});
}

}  // namespace

bool ProjectedEdge::links(const EdgeObservation& edge) const noexcept {
    if (edge.block != block || edge.kind != kind) return false;
    if (kind != EdgeKind::Vertices) return true;
    return std::min(edge.vertices[0], edge.vertices[1]) == vertices[0] && std::max(edge.vertices[0], edge.vertices[1]) == vertices[1];
}

PhotoPose startingPose(const Project& project, int photo) {
    const Photo& target = project.photos[static_cast<std::size_t>(photo)];
    std::optional<detail::Pose> guess;
    if (target.guess) guess = detail::poseFromGuess(*target.guess);
    std::vector<std::array<double, 4>> ideal_px;
    for (const EdgeObservation& edge : project.edges)
        ideal_px.push_back(detail::undistortSegment(project.photos[static_cast<std::size_t>(edge.photo)].intrinsics, edge.segment_px));
    const detail::PinholeK k{target.intrinsics.fx, target.intrinsics.fy, target.intrinsics.cx, target.intrinsics.cy};
    std::optional<detail::Pose> pose = detail::poseFromEdges(project, photo, initialParameters(project), ideal_px, k, guess);
    if (!pose) pose = guess;
    if (!pose)
        throw Error(project.source.string(), "photo '" + target.id + "' has no guess and its edges give no pose "
                                             "(give it a \"guess\": {\"position_m\": [x, y, z], \"look_at_m\": [x, y, z]})");
    return poseOf(*pose);
}

std::vector<ProjectedEdge> projectModel(const Project& project, const std::vector<double>& params, int photo,
                                        const PhotoPose& pose) {
    const View view{project.photos[static_cast<std::size_t>(photo)].intrinsics,
                    glm::mat3_cast(glm::conjugate(pose.R_world_camera)), pose.position_m};
    const std::vector<int> offsets = parameterOffsets(project);
    const std::vector<BlockFrame<double>> frames = blockFrames(project, offsets, params.data());
    std::vector<ProjectedEdge> edges;
    for (std::size_t b = 0; b < project.blocks.size(); ++b) {
        if (vertexCount(project.blocks[b].type) > 0) addPolyhedron(project, offsets, frames, params, static_cast<int>(b), view, edges);
        else addRound(project, offsets, frames, params, static_cast<int>(b), view, edges);
    }
    return edges;
}

EdgeObservation linkTo(const ProjectedEdge& edge, int photo, const std::array<double, 4>& segment_px) noexcept {
    EdgeObservation link;
    link.photo = photo;
    link.block = edge.block;
    link.kind = edge.kind;
    link.vertices = edge.vertices;
    link.segment_px = segment_px;
    return link;
}

double distanceTo(const std::vector<glm::dvec2>& polyline_px, glm::dvec2 p_px) noexcept {
    double nearest = std::numeric_limits<double>::infinity();
    if (polyline_px.size() == 1) return glm::length(p_px - polyline_px[0]);
    for (std::size_t i = 1; i < polyline_px.size(); ++i) {
        const glm::dvec2 a = polyline_px[i - 1], ab = polyline_px[i] - a;
        const double t = std::clamp(glm::dot(p_px - a, ab) / std::max(glm::dot(ab, ab), 1e-300), 0.0, 1.0);
        nearest = std::min(nearest, glm::length(p_px - a - t * ab));
    }
    return nearest;
}

}  // namespace cw::photomodel
