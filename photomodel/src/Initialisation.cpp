#include "Initialisation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include <cw/photomodel/Geometry.h>

namespace cw::photomodel::detail {
namespace {

/// The model direction of an edge and where it lies, at the current structure.
struct StraightEdge {
    Eigen::Vector3d a_world, b_world;
    Eigen::Vector3d normal_camera;  ///< of the plane through the camera centre and the observed segment
    bool alongBlockAxis = false;    ///< its direction does not depend on the dimensions
};

Eigen::Matrix3d rotationOf(const Pose& pose) {
    Eigen::Matrix3d R;
    ceres::AngleAxisToRotationMatrix(pose.data(), ceres::ColumnMajorAdapter3x3(R.data()));
    return R;
}

Pose poseOf(const Eigen::Matrix3d& R_camera_world, const Eigen::Vector3d& centre) {
    Pose pose{};
    ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(R_camera_world.data()), pose.data());
    pose[3] = centre.x();
    pose[4] = centre.y();
    pose[5] = centre.z();
    return pose;
}

/// The centre c with n_w . (P - c) = 0 for both endpoints of every edge, in least squares.
std::optional<Eigen::Vector3d> centreOf(const std::vector<StraightEdge>& edges, const Eigen::Matrix3d& R) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (const StraightEdge& edge : edges) {
        const Eigen::Vector3d n = R.transpose() * edge.normal_camera;
        A += 2.0 * n * n.transpose();
        rhs += n * n.dot(edge.a_world) + n * n.dot(edge.b_world);
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A);
    if (svd.singularValues()(2) < 1e-9 * svd.singularValues()(0)) return std::nullopt;
    return A.ldlt().solve(rhs);
}

/// How badly pose (R, c) explains the edges: the sum of squared sines between observed planes
/// and model edges, plus a large penalty per endpoint behind the camera.
double scoreOf(const std::vector<StraightEdge>& edges, const Eigen::Matrix3d& R, const Eigen::Vector3d& c) {
    double score = 0.0;
    for (const StraightEdge& edge : edges)
        for (const Eigen::Vector3d& p : {edge.a_world, edge.b_world}) {
            const Eigen::Vector3d p_camera = R * (p - c);
            if (p_camera.z() <= 0.0) score += 100.0;
            score += std::pow(edge.normal_camera.dot(p_camera.normalized()), 2);
        }
    return score;
}

/// Kabsch: the rotation taking each world direction onto its camera direction.
Eigen::Matrix3d rotationBetween(const std::vector<Eigen::Vector3d>& world, const std::vector<Eigen::Vector3d>& camera) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < world.size(); ++i) H += camera[i] * world[i].transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    return svd.matrixU() * D * svd.matrixV().transpose();
}

/// One straight edge's endpoint as the linear step sees it: X(u) = X0 + J (u - u0).
struct AffineVertex {
    int photo = 0;
    Eigen::Vector3d normal_world;  ///< of the observed plane, unit
    Eigen::Vector3d at_u0;         ///< X(u0)
    Eigen::MatrixXd J;             ///< 3 x unknowns
};

/// Every straight edge's endpoints, affine in the unknowns. J by unit differences: exact, X is affine.
std::vector<AffineVertex> affineVertices(const Project& project, const ParameterTies& ties, const std::vector<double>& u0,
                                         const std::vector<Pose>& poses, const std::vector<std::array<double, 4>>& ideal_px) {
    const std::vector<int> offsets = parameterOffsets(project);
    const auto at = [&](const std::vector<double>& u, const EdgeObservation& edge, int end) {
        const std::vector<double> flat = ties.expand(u.data());
        const auto p = worldVertex(project, offsets, blockFrames(project, offsets, flat.data()), flat.data(), edge.block, edge.vertices[end]);
        return Eigen::Vector3d(p[0], p[1], p[2]);
    };
    std::vector<AffineVertex> vertices;
    for (std::size_t e = 0; e < project.edges.size(); ++e) {
        const EdgeObservation& edge = project.edges[e];
        if (edge.kind != EdgeKind::Vertices) continue;
        const tracking::CameraIntrinsics& k = project.photos[static_cast<std::size_t>(edge.photo)].intrinsics;
        const Eigen::Vector3d x0((ideal_px[e][0] - k.cx) / k.fx, (ideal_px[e][1] - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d x1((ideal_px[e][2] - k.cx) / k.fx, (ideal_px[e][3] - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d n_world = rotationOf(poses[static_cast<std::size_t>(edge.photo)]).transpose() * x0.cross(x1).normalized();
        for (int end = 0; end < 2; ++end) {
            AffineVertex v{edge.photo, n_world, at(u0, edge, end), Eigen::MatrixXd::Zero(3, ties.freeCount)};
            for (int j = 0; j < ties.freeCount; ++j) {
                std::vector<double> u = u0;
                u[static_cast<std::size_t>(j)] += 1.0;
                v.J.col(j) = at(u, edge, end) - v.at_u0;
            }
            vertices.push_back(std::move(v));
        }
    }
    return vertices;
}

}  // namespace

std::optional<LinearStart> linearStart(const Project& project, const ParameterTies& ties, const std::vector<double>& unknowns,
                                       const std::vector<Pose>& poses, const std::vector<std::array<double, 4>>& ideal_px) {
    const std::vector<AffineVertex> vertices = affineVertices(project, ties, unknowns, poses, ideal_px);
    const int structure = ties.freeCount, columns = structure + 3 * static_cast<int>(poses.size());
    // Columns no straight edge moves (a spire's radius) stay out of the system, at their start.
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(vertices.size()), columns);
    Eigen::VectorXd b(static_cast<Eigen::Index>(vertices.size()));
    const Eigen::Map<const Eigen::VectorXd> u0(unknowns.data(), structure);
    std::optional<LinearStart> result;
    std::vector<double> weight(vertices.size(), 1.0);
    for (int pass = 0; pass < 2; ++pass) {
        for (std::size_t i = 0; i < vertices.size(); ++i) {
            const AffineVertex& v = vertices[i];
            const auto row = static_cast<Eigen::Index>(i);
            A.row(row).head(structure) = weight[i] * v.normal_world.transpose() * v.J;
            A.block(row, structure + 3 * v.photo, 1, 3) = -weight[i] * v.normal_world.transpose();
            b(row) = weight[i] * v.normal_world.dot(v.J * u0 - v.at_u0);
        }
        std::vector<Eigen::Index> active;
        for (Eigen::Index c = 0; c < columns; ++c)
            if (A.col(c).norm() > 1e-12 * (1.0 + A.norm())) active.push_back(c);
        Eigen::MatrixXd Aa(A.rows(), static_cast<Eigen::Index>(active.size()));
        for (std::size_t c = 0; c < active.size(); ++c) Aa.col(static_cast<Eigen::Index>(c)) = A.col(active[c]);
        const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Aa);
        if (qr.rank() < Aa.cols()) return std::nullopt;
        const Eigen::VectorXd xa = qr.solve(b);
        Eigen::VectorXd x = Eigen::VectorXd::Zero(columns);
        x.head(structure) = u0;
        for (std::size_t c = 0; c < active.size(); ++c) x(active[c]) = xa(static_cast<Eigen::Index>(c));
        LinearStart start{std::vector<double>(x.data(), x.data() + structure), poses};
        for (std::size_t p = 0; p < poses.size(); ++p)
            for (int i = 0; i < 3; ++i) start.poses[p][3 + static_cast<std::size_t>(i)] = x(structure + 3 * static_cast<Eigen::Index>(p) + i);
        for (double value : start.unknowns)
            if (!(value > 0.0)) return std::nullopt;  // every block parameter is a length
        // Depths at the solution: they weight the second pass, and a photo whose edges end up
        // behind it had its rotation's sense wrong.
        std::vector<double> depthSum(poses.size(), 0.0);
        for (std::size_t i = 0; i < vertices.size(); ++i) {
            const AffineVertex& v = vertices[i];
            const Pose& pose = start.poses[static_cast<std::size_t>(v.photo)];
            const Eigen::Vector3d X = v.at_u0 + v.J * (x.head(structure) - u0);
            const double depth_m = (rotationOf(pose) * (X - Eigen::Vector3d(pose[3], pose[4], pose[5]))).z();
            depthSum[static_cast<std::size_t>(v.photo)] += depth_m;
            const double f_px = project.photos[static_cast<std::size_t>(v.photo)].intrinsics.fx;
            weight[i] = f_px / std::max(depth_m, 1e-3 * f_px);
        }
        for (double sum : depthSum)
            if (!(sum > 0.0)) return std::nullopt;
        result = std::move(start);
    }
    return result;
}

Pose poseFromGuess(const PoseGuess& guess) {
    const glm::dvec3 z = glm::normalize(guess.look_at_m - guess.position_m);
    const glm::dvec3 x = glm::normalize(glm::cross(z, glm::dvec3(0.0, 0.0, 1.0)));
    const glm::dvec3 y = glm::cross(z, x);
    Eigen::Matrix3d R;
    R << x.x, x.y, x.z, y.x, y.y, y.z, z.x, z.y, z.z;  // rows: the camera axes in the world
    return poseOf(R, {guess.position_m.x, guess.position_m.y, guess.position_m.z});
}

std::array<double, 4> undistortSegment(const tracking::CameraIntrinsics& camera, const std::array<double, 4>& segment_px) {
    std::array<double, 4> ideal{};
    for (std::size_t i = 0; i < 2; ++i) {
        const glm::dvec2 ray = tracking::undistortedRay(camera, {segment_px[2 * i], segment_px[2 * i + 1]});
        ideal[2 * i] = camera.fx * ray.x + camera.cx;
        ideal[2 * i + 1] = camera.fy * ray.y + camera.cy;
    }
    return ideal;
}

std::optional<Pose> poseFromEdges(const Project& project, int photo, const std::vector<double>& params,
                                  const std::vector<std::array<double, 4>>& ideal_px, const PinholeK& k,
                                  const std::optional<Pose>& guess) {
    const std::vector<int> offsets = parameterOffsets(project);
    const std::vector<BlockFrame<double>> frames = blockFrames(project, offsets, params.data());
    std::vector<StraightEdge> edges;
    for (std::size_t e = 0; e < project.edges.size(); ++e) {
        const EdgeObservation& edge = project.edges[e];
        if (edge.photo != photo || edge.kind != EdgeKind::Vertices) continue;
        const auto a = worldVertex(project, offsets, frames, params.data(), edge.block, edge.vertices[0]);
        const auto b = worldVertex(project, offsets, frames, params.data(), edge.block, edge.vertices[1]);
        const Eigen::Vector3d x0((ideal_px[e][0] - k.cx) / k.fx, (ideal_px[e][1] - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d x1((ideal_px[e][2] - k.cx) / k.fx, (ideal_px[e][3] - k.cy) / k.fy, 1.0);
        const BlockFrame<double>& frame = frames[static_cast<std::size_t>(edge.block)];
        const Eigen::Vector3d d = (Eigen::Vector3d(b[0], b[1], b[2]) - Eigen::Vector3d(a[0], a[1], a[2])).normalized();
        const Eigen::Vector3d d_block(frame.cosYaw * d.x() + frame.sinYaw * d.y(), -frame.sinYaw * d.x() + frame.cosYaw * d.y(), d.z());
        const bool alongAxis = d_block.cwiseAbs().maxCoeff() > std::cos(radiansFromDegrees(1.0));
        edges.push_back({{a[0], a[1], a[2]}, {b[0], b[1], b[2]}, x0.cross(x1).normalized(), alongAxis});
    }

    // Group the edges by model direction (within 1 degree, either sense); a direction seen in two
    // or more edges has a vanishing point: the camera direction orthogonal to all their planes.
    // Only edges along their block's axes: a slope's direction depends on the very dimensions
    // the start may have wrong (a gable 50 % too steep would turn the rotation).
    std::vector<Eigen::Vector3d> directions_world, directions_camera;
    std::vector<bool> used(edges.size(), false);
    for (std::size_t i = 0; i < edges.size(); ++i) used[i] = !edges[i].alongBlockAxis;
    for (std::size_t i = 0; i < edges.size(); ++i) {
        if (used[i]) continue;
        const Eigen::Vector3d d = (edges[i].b_world - edges[i].a_world).normalized();
        Eigen::MatrixXd planes(0, 3);
        for (std::size_t j = i; j < edges.size(); ++j) {
            const Eigen::Vector3d dj = (edges[j].b_world - edges[j].a_world).normalized();
            if (used[j] || std::abs(d.dot(dj)) < std::cos(radiansFromDegrees(1.0))) continue;
            used[j] = true;
            planes.conservativeResize(planes.rows() + 1, 3);
            planes.row(planes.rows() - 1) = edges[j].normal_camera.transpose();
        }
        if (planes.rows() < 2) continue;
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(planes, Eigen::ComputeFullV);
        directions_world.push_back(d);
        directions_camera.push_back(svd.matrixV().col(2));
    }
    if (directions_world.size() < 2) return std::nullopt;
    // Two independent directions at least (parallel groups merged above, so any two differ).

    // Each vanishing direction is known up to its sense: try them all (at most 2^4 kept).
    const std::size_t n = std::min<std::size_t>(directions_world.size(), 4);
    std::optional<Pose> best;
    double bestScore = std::numeric_limits<double>::infinity();
    for (unsigned signs = 0; signs < (1u << n); ++signs) {
        std::vector<Eigen::Vector3d> world(directions_world.begin(), directions_world.begin() + static_cast<long>(n));
        std::vector<Eigen::Vector3d> camera;
        for (std::size_t i = 0; i < n; ++i) camera.push_back(((signs >> i) & 1u ? -1.0 : 1.0) * directions_camera[i]);
        const Eigen::Matrix3d R = rotationBetween(world, camera);
        double misfit = 0.0;
        for (std::size_t i = 0; i < n; ++i) misfit += (R * world[i] - camera[i]).squaredNorm();
        if (misfit > 0.1) continue;  // no rotation maps these senses: a mirror
        const std::optional<Eigen::Vector3d> centre = centreOf(edges, R);
        if (!centre) continue;
        double score = scoreOf(edges, R, *centre);
        // With a guess the rotation nearest to it wins unless it explains the edges far worse.
        if (guess) score += Eigen::AngleAxisd(R * rotationOf(*guess).transpose()).angle();
        if (score < bestScore) {
            bestScore = score;
            best = poseOf(R, *centre);
        }
    }
    return best;
}

}  // namespace cw::photomodel::detail
