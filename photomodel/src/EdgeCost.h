#pragma once
// Façade's edge objective for one observed segment, templated for Ceres' automatic derivatives.
// Parameter blocks: the structure unknowns (ParameterTies), the photo's pose (angle-axis
// R_camera_world, then the camera centre in the world), then optionally a focal-length factor and
// optionally the radial distortion k1, k2 of the photo's camera file (EdgeCostBlocks).
//
// The segment's three points (its endpoints and midpoint, as marked in distorted pixels) are
// undistorted to ideal pinhole pixels: once in the constructor with the camera file's lens, or,
// where the distortion is refined, inside the cost with the current k1, k2 (undistortNormalised).
// Straight edges and silhouettes: the model edge and the camera centre span a plane whose normal n
// (camera frame) is the image line K^-T n; the residuals are the signed ideal-pixel distances of the
// three points from that infinite line (valid even where the edge passes behind the camera). Rims:
// each endpoint's ray meets the rim's plane; the nearest rim point (on the half the camera can see)
// is projected back, and the residual is its pixel offset from the observed point.

#include <array>
#include <cmath>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cw/photomodel/Geometry.h>
#include <cw/tracking/CameraModel.h>

#include "ParameterTies.h"

namespace cw::photomodel::detail {

/// The photo's ideal pinhole (distortion removed), with the file's focal lengths.
struct PinholeK {
    double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
};

/// Which optional parameter blocks follow the structure and the pose, in this order.
struct EdgeCostBlocks {
    bool focal = false;       ///< 1 value: a factor on fx and fy
    bool distortion = false;  ///< 2 values: radial k1, k2 (OpenCV's model)
};

inline double scalarOf(double x) { return x; }
template <typename T, int N>
double scalarOf(const ceres::Jet<T, N>& x) { return x.a; }

template <typename T>
std::array<T, 3> cross3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// The lens terms the solver never refines (OpenCV's order: tangential p1, p2, radial k3).
struct FixedLensTerms {
    double p1 = 0.0, p2 = 0.0, k3 = 0.0;
};

/// The ideal normalised ray (x/z, y/z) of the distorted normalised point (xd, yd) under OpenCV's
/// model with radial k1, k2 and the fixed terms. Solved in doubles by tracking::undistortedRay's
/// fixed-point iteration, then one Newton step on T from there: that step leaves the value
/// where it is and carries the implicit derivative -J^-1 d(distort)/d(k, xd) exactly, which the
/// iteration's own derivative approaches only as slowly as the iteration converges.
template <typename T>
std::array<T, 2> undistortNormalised(const T& xd, const T& yd, const T& k1, const T& k2, const FixedLensTerms& lens,
                                     int iterations = 30) {
    const double xd0 = scalarOf(xd), yd0 = scalarOf(yd), k10 = scalarOf(k1), k20 = scalarOf(k2);
    const auto& [p1, p2, k3] = lens;
    tracking::CameraIntrinsics normalised;  // unit focal length, principal point at 0: normalised coordinates
    normalised.fx = normalised.fy = 1.0;
    normalised.distortion = {k10, k20, p1, p2, k3};
    const glm::dvec2 ray = tracking::undistortedRay(normalised, {xd0, yd0}, iterations);
    const double x = ray.x, y = ray.y;
    const double r2 = x * x + y * y;
    const T radial = T(1.0) + r2 * (k1 + r2 * (k2 + T(r2 * k3)));
    const T misfitX = x * radial + T(2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x)) - xd;
    const T misfitY = y * radial + T(p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y) - yd;
    // The distortion's Jacobian in x, y at the solution (doubles: it only scales the step).
    const double radial0 = 1.0 + r2 * (k10 + r2 * (k20 + r2 * k3));
    const double dRadial_dr2 = k10 + 2.0 * k20 * r2 + 3.0 * k3 * r2 * r2;
    const double jxx = radial0 + 2.0 * x * x * dRadial_dr2 + 2.0 * p1 * y + 6.0 * p2 * x;
    const double jxy = 2.0 * x * y * dRadial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    const double jyx = 2.0 * x * y * dRadial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    const double jyy = radial0 + 2.0 * y * y * dRadial_dr2 + 6.0 * p1 * y + 2.0 * p2 * x;
    const double det = jxx * jyy - jxy * jyx;
    return {T(x) - (jyy * misfitX - jxy * misfitY) / det, T(y) - (-jyx * misfitX + jxx * misfitY) / det};
}

class EdgeCost {
public:
    /// `camera`: the photo's camera file (its focal lengths, principal point and lens).
    EdgeCost(const Project& project, const ParameterTies& ties, const EdgeObservation& edge,
             const tracking::CameraIntrinsics& camera, EdgeCostBlocks optional)
        : m_project(project), m_ties(ties), m_offsets(parameterOffsets(project)), m_edge(edge),
          m_k{camera.fx, camera.fy, camera.cx, camera.cy}, m_lens{camera.distortion[2], camera.distortion[3], camera.distortion[4]},
          m_optional(optional) {
        const std::array<double, 4>& s = edge.segment_px;
        m_points_px = {s[0], s[1], (s[0] + s[2]) / 2, (s[1] + s[3]) / 2, s[2], s[3]};
        for (std::size_t i = 0; i < 3; ++i) {
            const glm::dvec2 ray = tracking::undistortedRay(camera, {m_points_px[2 * i], m_points_px[2 * i + 1]});
            m_ideal_px[2 * i] = camera.fx * ray.x + camera.cx;
            m_ideal_px[2 * i + 1] = camera.fy * ray.y + camera.cy;
        }
    }

    int residualCount() const { return m_edge.kind == EdgeKind::RimTop || m_edge.kind == EdgeKind::RimBottom ? 4 : 3; }

    template <typename T>
    bool operator()(T const* const* blocks, T* residuals) const {
        const std::vector<T> params = m_ties.expand(blocks[0]);
        const T* pose = blocks[1];
        const T focal = m_optional.focal ? blocks[2][0] : T(1.0);
        const T fx = focal * m_k.fx, fy = focal * m_k.fy;
        const std::array<T, 6> ideal = idealPoints(fx, fy, m_optional.distortion ? blocks[m_optional.focal ? 3 : 2] : nullptr);
        const std::vector<BlockFrame<T>> frames = blockFrames(m_project, m_offsets, params.data());
        const std::array<T, 3> centre{pose[3], pose[4], pose[5]};
        const auto toCamera = [&](const std::array<T, 3>& p_world) {
            const T d[3] = {p_world[0] - centre[0], p_world[1] - centre[1], p_world[2] - centre[2]};
            std::array<T, 3> p;
            ceres::AngleAxisRotatePoint(pose, d, p.data());
            return p;
        };
        if (m_edge.kind == EdgeKind::RimTop || m_edge.kind == EdgeKind::RimBottom)
            return rimResiduals(frames, params.data(), pose, centre, fx, fy, ideal, residuals);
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
        for (int i = 0; i < 3; ++i) residuals[i] = (l0 * ideal[2 * i] + l1 * ideal[2 * i + 1] + l2) / norm;
        return true;
    }

private:
    /// The segment's endpoints and midpoint in ideal pixels (x0, y0, xm, ym, x1, y1): as the
    /// constructor undistorted them, or, with `radial` (k1, k2) refined, undistorted here.
    template <typename T>
    std::array<T, 6> idealPoints(const T& fx, const T& fy, const T* radial) const {
        std::array<T, 6> ideal;
        for (std::size_t i = 0; i < 3; ++i) {
            if (radial == nullptr) {
                ideal[2 * i] = T(m_ideal_px[2 * i]);
                ideal[2 * i + 1] = T(m_ideal_px[2 * i + 1]);
                continue;
            }
            const std::array<T, 2> ray = undistortNormalised<T>((T(m_points_px[2 * i]) - m_k.cx) / fx,
                                                                (T(m_points_px[2 * i + 1]) - m_k.cy) / fy, radial[0], radial[1], m_lens);
            ideal[2 * i] = fx * ray[0] + m_k.cx;
            ideal[2 * i + 1] = fy * ray[1] + m_k.cy;
        }
        return ideal;
    }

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
                      const T& fx, const T& fy, const std::array<T, 6>& ideal, T* residuals) const {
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
            const T& u_px = ideal[4 * i];  // the endpoints: points 0 and 2
            const T& v_px = ideal[4 * i + 1];
            const T ray_camera[3] = {(u_px - T(m_k.cx)) / fx, (v_px - T(m_k.cy)) / fy, T(1.0)};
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
            residuals[2 * i] = fx * p[0] / p[2] + T(m_k.cx) - u_px;
            residuals[2 * i + 1] = fy * p[1] / p[2] + T(m_k.cy) - v_px;
        }
        return true;
    }

    const Project& m_project;
    const ParameterTies& m_ties;
    std::vector<int> m_offsets;
    EdgeObservation m_edge;
    PinholeK m_k;
    FixedLensTerms m_lens;
    EdgeCostBlocks m_optional;
    std::array<double, 6> m_points_px{};  ///< endpoints and midpoint as marked (distorted)
    std::array<double, 6> m_ideal_px{};   ///< the same undistorted with the camera file's lens
};

}  // namespace cw::photomodel::detail
