#pragma once
// Façade's edge objective for one observed segment, templated for Ceres' automatic derivatives.
// Parameter blocks: the structure unknowns (ParameterTies), the photo's pose (angle-axis
// R_camera_world, then the camera centre in the world), and optionally a focal-length factor.
//
// Straight edges and silhouettes: the model edge and the camera centre span a plane whose normal n
// (camera frame) is the image line K^-T n; the residuals are the signed pixel distances of the
// segment's endpoints and midpoint from that infinite line (valid even where the edge passes
// behind the camera). Rims: each endpoint's ray meets the rim's plane; the nearest rim point (on
// the half the camera can see) is projected back, and the residual is its pixel offset from the
// observed point.

#include <array>
#include <cmath>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cw/photomodel/Geometry.h>

#include "ParameterTies.h"

namespace cw::photomodel::detail {

/// The photo's ideal pinhole (distortion removed), with the file's focal lengths.
struct PinholeK {
    double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
};

inline double scalarOf(double x) { return x; }
template <typename T, int N>
double scalarOf(const ceres::Jet<T, N>& x) { return x.a; }

template <typename T>
std::array<T, 3> cross3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

class EdgeCost {
public:
    /// `ideal_px`: the segment's endpoints with the distortion removed.
    EdgeCost(const Project& project, const ParameterTies& ties, const EdgeObservation& edge, PinholeK k,
             std::array<double, 4> ideal_px, bool withFocal)
        : m_project(project), m_ties(ties), m_offsets(parameterOffsets(project)), m_edge(edge), m_k(k),
          m_ideal_px(ideal_px), m_withFocal(withFocal) {}

    int residualCount() const { return m_edge.kind == EdgeKind::RimTop || m_edge.kind == EdgeKind::RimBottom ? 4 : 3; }

    template <typename T>
    bool operator()(T const* const* blocks, T* residuals) const {
        const std::vector<T> params = m_ties.expand(blocks[0]);
        const T* pose = blocks[1];
        const T focal = m_withFocal ? blocks[2][0] : T(1.0);
        const T fx = focal * m_k.fx, fy = focal * m_k.fy;
        const std::vector<BlockFrame<T>> frames = blockFrames(m_project, m_offsets, params.data());
        const std::array<T, 3> centre{pose[3], pose[4], pose[5]};
        const auto toCamera = [&](const std::array<T, 3>& p_world) {
            const T d[3] = {p_world[0] - centre[0], p_world[1] - centre[1], p_world[2] - centre[2]};
            std::array<T, 3> p;
            ceres::AngleAxisRotatePoint(pose, d, p.data());
            return p;
        };
        if (m_edge.kind == EdgeKind::RimTop || m_edge.kind == EdgeKind::RimBottom)
            return rimResiduals(frames, params.data(), pose, centre, fx, fy, residuals);
        std::array<T, 3> a_world, b_world;
        if (m_edge.kind == EdgeKind::Vertices) {
            a_world = worldVertex(m_project, m_offsets, frames, params.data(), m_edge.block, m_edge.vertices[0]);
            b_world = worldVertex(m_project, m_offsets, frames, params.data(), m_edge.block, m_edge.vertices[1]);
        } else if (!silhouette(frames, params.data(), pose, centre, a_world, b_world)) {
            return false;
        }
        const std::array<T, 3> n = cross3(toCamera(a_world), toCamera(b_world));
        const T l0 = n[0] / fx, l1 = n[1] / fy, l2 = n[2] - T(m_k.cx) * n[0] / fx - T(m_k.cy) * n[1] / fy;
        const T norm = ceres::sqrt(l0 * l0 + l1 * l1);
        if (scalarOf(norm) < 1e-300) return false;
        const double mid[2] = {(m_ideal_px[0] + m_ideal_px[2]) / 2, (m_ideal_px[1] + m_ideal_px[3]) / 2};
        const double points[3][2] = {{m_ideal_px[0], m_ideal_px[1]}, {mid[0], mid[1]}, {m_ideal_px[2], m_ideal_px[3]}};
        for (int i = 0; i < 3; ++i) residuals[i] = (l0 * points[i][0] + l1 * points[i][1] + l2) / norm;
        return true;
    }

private:
    /// The silhouette generator of a vertical cylinder or cone seen from `centre`: the line on its
    /// surface where the tangent plane through the camera centre touches it.
    template <typename T>
    bool silhouette(const std::vector<BlockFrame<T>>& frames, const T* params, const T* pose, const std::array<T, 3>& centre,
                    std::array<T, 3>& a, std::array<T, 3>& b) const {
        const RoundBlock<T> round = roundBlock(m_project, m_offsets, frames, params, m_edge.block);
        const bool cone = m_project.blocks[static_cast<std::size_t>(m_edge.block)].type == PrimitiveType::Cone;
        // The point the tangent planes pass through, in the base plane: for a cylinder the camera
        // centre seen straight down, for a cone where the line from the apex through the camera
        // meets the base plane.
        std::array<T, 2> from{centre[0], centre[1]};
        if (cone) {
            const T dz = centre[2] - round.top_m[2];
            if (std::abs(scalarOf(dz)) < 1e-9) return false;
            const T t = (round.bottom_m[2] - round.top_m[2]) / dz;
            from = {round.top_m[0] + (centre[0] - round.top_m[0]) * t, round.top_m[1] + (centre[1] - round.top_m[1]) * t};
        }
        const T ux = from[0] - round.bottom_m[0], uy = from[1] - round.bottom_m[1];
        const T dist = ceres::sqrt(ux * ux + uy * uy);
        if (scalarOf(dist) <= scalarOf(round.radiusBottom_m) * (1.0 + 1e-9)) return false;  // inside the silhouette cone
        const T cosA = round.radiusBottom_m / dist, sinA = ceres::sqrt(T(1.0) - cosA * cosA);
        // Which tangent is "right": the one on the camera's x axis side (row 0 of R_camera_world).
        T R[9];
        ceres::AngleAxisToRotationMatrix(pose, R);  // column-major: R[0], R[3], R[6] is row 0
        const T wx = -uy / dist, wy = ux / dist;
        const double side = scalarOf(wx * R[0] + wy * R[3]) > 0 ? 1.0 : -1.0;
        const double sign = m_edge.kind == EdgeKind::SilhouetteRight ? side : -side;
        const auto tangent = [&](const T& radius, const T& z) -> std::array<T, 3> {
            return {round.bottom_m[0] + radius * (cosA * ux / dist + sign * sinA * wx),
                    round.bottom_m[1] + radius * (cosA * uy / dist + sign * sinA * wy), z};
        };
        a = tangent(round.radiusBottom_m, round.bottom_m[2]);
        b = cone ? round.top_m : tangent(round.radiusTop_m, round.top_m[2]);
        return true;
    }

    template <typename T>
    bool rimResiduals(const std::vector<BlockFrame<T>>& frames, const T* params, const T* pose, const std::array<T, 3>& centre,
                      const T& fx, const T& fy, T* residuals) const {
        const RoundBlock<T> round = roundBlock(m_project, m_offsets, frames, params, m_edge.block);
        const bool top = m_edge.kind == EdgeKind::RimTop;
        const std::array<T, 3>& axis = top ? round.top_m : round.bottom_m;
        const T& radius = top ? round.radiusTop_m : round.radiusBottom_m;
        const T inverse[3] = {-pose[0], -pose[1], -pose[2]};  // R_world_camera
        // The whole rim shows only for a top rim seen from above; otherwise the half facing the camera.
        const bool nearHalfOnly = !(top && scalarOf(centre[2]) > scalarOf(axis[2]));
        const T toCameraX = centre[0] - axis[0], toCameraY = centre[1] - axis[1];
        const T toCamera = ceres::sqrt(toCameraX * toCameraX + toCameraY * toCameraY);
        if (scalarOf(toCamera) < 1e-9) return false;
        const T ux = toCameraX / toCamera, uy = toCameraY / toCamera;
        for (int i = 0; i < 2; ++i) {
            const T ray_camera[3] = {(T(m_ideal_px[2 * i]) - T(m_k.cx)) / fx, (T(m_ideal_px[2 * i + 1]) - T(m_k.cy)) / fy, T(1.0)};
            T ray[3];
            ceres::AngleAxisRotatePoint(inverse, ray_camera, ray);
            if (std::abs(scalarOf(ray[2])) < 1e-9) return false;
            const T t = (axis[2] - centre[2]) / ray[2];
            T qx = centre[0] + t * ray[0] - axis[0], qy = centre[1] + t * ray[1] - axis[1];
            if (nearHalfOnly) {
                // Only the rim's near half is visible: a ray meeting the far half is reflected onto
                // the near one, else a too tall (or short) block finds a false fit on its hidden side.
                const T along = qx * ux + qy * uy;
                if (scalarOf(along) < 0.0) {
                    qx = qx - T(2.0) * along * ux;
                    qy = qy - T(2.0) * along * uy;
                }
            }
            const T q = ceres::sqrt(qx * qx + qy * qy);
            if (scalarOf(q) < 1e-12) return false;
            const T d[3] = {axis[0] + radius * qx / q - centre[0], axis[1] + radius * qy / q - centre[1], axis[2] - centre[2]};
            T p[3];
            ceres::AngleAxisRotatePoint(pose, d, p);
            if (scalarOf(p[2]) <= 0.0) return false;
            residuals[2 * i] = fx * p[0] / p[2] + T(m_k.cx) - T(m_ideal_px[2 * i]);
            residuals[2 * i + 1] = fy * p[1] / p[2] + T(m_k.cy) - T(m_ideal_px[2 * i + 1]);
        }
        return true;
    }

    const Project& m_project;
    const ParameterTies& m_ties;
    std::vector<int> m_offsets;
    EdgeObservation m_edge;
    PinholeK m_k;
    std::array<double, 4> m_ideal_px;
    bool m_withFocal;
};

}  // namespace cw::photomodel::detail
