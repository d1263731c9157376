// solveModel(): checks, Façade's initialisation, the per-photo then joint refinement, the
// covariance and the per-edge residuals.

#include <cw/photomodel/Solver.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Dense>

#include <cw/core/Error.h>
#include <cw/photomodel/Geometry.h>

#include "EdgeCost.h"
#include "Initialisation.h"
#include "ParameterTies.h"

namespace cw::photomodel {
namespace {

using detail::EdgeCost;
using detail::ParameterTies;
using detail::PinholeK;
using detail::Pose;

constexpr int kMinEdgesPerPhoto = 3;  // a pose has 6 degrees of freedom, a line fixes 2
/// From a rough start every residual is large, and Huber at the final scale would treat them all
/// as outliers (linear pull, slow and prone to stall): the first joint solve uses a wide scale,
/// the second the configured one, which then only has to reject the wrong links.
constexpr double kCoarseScaleFactor = 20.0;

PinholeK pinholeOf(const Photo& photo) {
    return {photo.intrinsics.fx, photo.intrinsics.fy, photo.intrinsics.cx, photo.intrinsics.cy};
}

/// What the solver works on: the unknowns and everything the costs are built from.
struct State {
    const Project& project;
    const SolveOptions& options;
    ParameterTies ties;
    std::vector<double> unknowns;                   ///< structure
    std::vector<Pose> poses;                        ///< per photo
    std::vector<int> cameraOf;                      ///< per photo: index into focal and radial
    std::vector<std::filesystem::path> cameraFiles; ///< per camera file: as the photos name it
    std::vector<double> focal;                      ///< per camera file: factor on fx and fy
    std::vector<std::array<double, 2>> radial;      ///< per camera file: distortion k1, k2
    std::vector<std::array<double, 4>> ideal_px;    ///< per edge: its endpoints undistorted by the camera file's lens

    detail::EdgeCostBlocks optionalBlocks() const { return {options.refineFocal, options.refineDistortion}; }

    EdgeCost costOf(std::size_t e) const {
        const EdgeObservation& edge = project.edges[e];
        return EdgeCost(project, ties, edge, project.photos[static_cast<std::size_t>(edge.photo)].intrinsics, optionalBlocks());
    }

    /// The parameter blocks edge e's cost reads, in EdgeCost's order.
    std::vector<double*> blocksOf(std::size_t e) {
        const auto photo = static_cast<std::size_t>(project.edges[e].photo);
        const auto camera = static_cast<std::size_t>(cameraOf[photo]);
        std::vector<double*> blocks{unknowns.data(), poses[photo].data()};
        if (options.refineFocal) blocks.push_back(&focal[camera]);
        if (options.refineDistortion) blocks.push_back(radial[camera].data());
        return blocks;
    }

    /// Adds edge e's residuals to `problem`, under Huber's loss at `scale_px`.
    void addEdge(ceres::Problem& problem, std::size_t e, double scale_px) {
        auto* functor = new EdgeCost(costOf(e));
        auto* cost = new ceres::DynamicAutoDiffCostFunction<EdgeCost, 4>(functor);
        cost->AddParameterBlock(ties.freeCount);
        cost->AddParameterBlock(6);
        if (options.refineFocal) cost->AddParameterBlock(1);
        if (options.refineDistortion) cost->AddParameterBlock(2);
        cost->SetNumResiduals(functor->residualCount());
        problem.AddResidualBlock(cost, new ceres::HuberLoss(scale_px), blocksOf(e));
    }

    std::vector<double> flat() const { return ties.expand(unknowns.data()); }

    /// Edge e's residuals (pixels) at the current state.
    std::vector<double> residualsOf(std::size_t e) {
        const EdgeCost cost = costOf(e);
        std::vector<double> residuals(static_cast<std::size_t>(cost.residualCount()), std::nan(""));
        const std::vector<double*> blocks = blocksOf(e);
        if (!cost(blocks.data(), residuals.data())) std::fill(residuals.begin(), residuals.end(), std::nan(""));
        return residuals;
    }
};

ceres::Solver::Options solverOptions(const SolveOptions& options) {
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_SCHUR;
    solver.max_num_iterations = options.maxIterations;
    solver.function_tolerance = 1e-10;
    solver.gradient_tolerance = 1e-12;
    solver.parameter_tolerance = 1e-10;
    solver.num_threads = 1;  // deterministic, and the problems are small
    solver.logging_type = ceres::SILENT;
    return solver;
}

void checkEdgesPerPhoto(const Project& project) {
    std::vector<int> count(project.photos.size(), 0);
    for (const EdgeObservation& edge : project.edges) ++count[static_cast<std::size_t>(edge.photo)];
    for (std::size_t p = 0; p < project.photos.size(); ++p)
        if (count[p] < kMinEdgesPerPhoto)
            throw Error(project.source.string(), "photo '" + project.photos[p].id + "' has " +
                                                     (count[p] == 0 ? std::string("no edges") : "only " + std::to_string(count[p]) + " edges") +
                                                     " (a pose needs at least " + std::to_string(kMinEdgesPerPhoto) + ")");
}

/// Photo p's pose alone refined from `start` against the current structure and lens; the final
/// cost, or std::nullopt where the edges cannot be evaluated there (a rim's ray meeting its plane
/// behind the camera: the start is too far off).
std::optional<double> refinePoseAlone(State& state, std::size_t p, const Pose& start) {
    state.poses[p] = start;
    ceres::Problem problem;
    for (std::size_t e = 0; e < state.project.edges.size(); ++e)
        if (state.project.edges[e].photo == static_cast<int>(p)) state.addEdge(problem, e, kCoarseScaleFactor * state.options.robustScale_px);
    if (state.ties.freeCount > 0) problem.SetParameterBlockConstant(state.unknowns.data());
    const auto camera = static_cast<std::size_t>(state.cameraOf[p]);
    if (state.options.refineFocal) problem.SetParameterBlockConstant(&state.focal[camera]);
    if (state.options.refineDistortion) problem.SetParameterBlockConstant(state.radial[camera].data());
    // Checked before solving: Ceres would say it through glog, on stderr, for a start we drop.
    double initialCost = 0.0;
    if (!problem.Evaluate(ceres::Problem::EvaluateOptions(), &initialCost, nullptr, nullptr, nullptr)) return std::nullopt;
    ceres::Solver::Summary summary;
    ceres::Solve(solverOptions(state.options), &problem, &summary);
    if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost)) return std::nullopt;
    return summary.final_cost;
}

/// Each photo's first pose: the rotation (and a centre) its edges give at the start structure
/// (Façade's vanishing directions), else its guess.
std::vector<Pose> firstPoses(const State& state) {
    const Project& project = state.project;
    const std::vector<double> flat = state.flat();
    std::vector<Pose> poses;
    for (std::size_t p = 0; p < project.photos.size(); ++p) {
        const Photo& photo = project.photos[p];
        std::optional<Pose> guess;
        if (photo.guess) guess = detail::poseFromGuess(*photo.guess);
        std::optional<Pose> pose = detail::poseFromEdges(project, static_cast<int>(p), flat, state.ideal_px, pinholeOf(photo), guess);
        if (!pose) pose = guess;
        if (!pose)
            throw Error(project.source.string(), "photo '" + photo.id + "' has no guess and its edges give no pose "
                                                 "(mark at least two edges on each of two model axis directions, or give a guess)");
        poses.push_back(*pose);
    }
    return poses;
}

/// Façade's initialisation: rotations first (firstPoses), then every centre and the structure at
/// once, linearly (detail::linearStart), then each photo's pose alone from the best of its starts:
/// the linear one, what its edges give at the new structure, and its guess, each refined against
/// that structure, the one with the lowest cost kept. Several because any can be the far one: the
/// linear step where a rotation was off, the edges' pose from short pieces of lines an unknown
/// lens bows (metres off), the guess wherever the user only pointed.
void initialisePoses(State& state) {
    const Project& project = state.project;
    const std::optional<detail::LinearStart> linear = detail::linearStart(project, state.ties, state.unknowns, firstPoses(state), state.ideal_px);
    if (linear && state.ties.freeCount > 0) state.unknowns = linear->unknowns;
    const std::vector<double> flat = state.flat();
    for (std::size_t p = 0; p < project.photos.size(); ++p) {
        const Photo& photo = project.photos[p];
        std::vector<Pose> starts;
        if (linear) starts.push_back(linear->poses[p]);
        std::optional<Pose> guess;
        if (photo.guess) guess = detail::poseFromGuess(*photo.guess);
        if (const auto fromEdges = detail::poseFromEdges(project, static_cast<int>(p), flat, state.ideal_px, pinholeOf(photo), guess))
            starts.push_back(*fromEdges);
        if (guess) starts.push_back(*guess);
        if (starts.empty()) starts = firstPoses(state);  // the edges gave a pose at the start structure only
        std::optional<double> bestCost;
        Pose best = starts.front();
        for (const Pose& start : starts)
            if (const std::optional<double> cost = refinePoseAlone(state, p, start); cost && (!bestCost || *cost < *bestCost)) {
                bestCost = cost;
                best = state.poses[p];
            }
        state.poses[p] = best;
    }
}

/// "parameter 'body.depth_m'", "the pose of photo 'p2'" or "the distortion of camera
/// 'camera.json'" for a column of the covariance blocks (lensBlocks() after the poses).
std::string unknownAt(const State& state, int column) {
    if (column < state.ties.freeCount) {
        const int flatIndex = state.ties.representative[static_cast<std::size_t>(column)];
        const std::vector<int> offsets = parameterOffsets(state.project);
        const auto block = static_cast<int>(std::upper_bound(offsets.begin(), offsets.end(), flatIndex) - offsets.begin() - 1);
        return "parameter '" + parameterLabel(state.project, {block, flatIndex - offsets[static_cast<std::size_t>(block)]}) + "'";
    }
    const int poseColumns = 6 * static_cast<int>(state.project.photos.size());
    if (column < state.ties.freeCount + poseColumns)
        return "the pose of photo '" + state.project.photos[static_cast<std::size_t>((column - state.ties.freeCount) / 6)].id + "'";
    const int perCamera = (state.options.refineFocal ? 1 : 0) + (state.options.refineDistortion ? 2 : 0);
    const int lensColumn = column - state.ties.freeCount - poseColumns;
    const bool focal = state.options.refineFocal && lensColumn % perCamera == 0;
    return std::string(focal ? "the focal length" : "the distortion k1, k2") + " of camera '" +
           state.cameraFiles[static_cast<std::size_t>(lensColumn / perCamera)].string() + "'";
}

/// The refined lens blocks, camera file after camera file (focal, then k1 k2), as unknownAt() counts them.
std::vector<double*> lensBlocks(State& state) {
    std::vector<double*> blocks;
    for (std::size_t c = 0; c < state.cameraFiles.size(); ++c) {
        if (state.options.refineFocal) blocks.push_back(&state.focal[c]);
        if (state.options.refineDistortion) blocks.push_back(state.radial[c].data());
    }
    return blocks;
}

/// Every unknown must move some residual: a column of zeros is a parameter no edge sees.
void checkConstrained(const State& state, ceres::Problem& problem) {
    if (state.ties.freeCount == 0) return;
    ceres::Problem::EvaluateOptions evaluate;
    evaluate.parameter_blocks = {const_cast<double*>(state.unknowns.data())};
    ceres::CRSMatrix jacobian;
    if (!problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &jacobian))
        throw Error(state.project.source.string(), "degenerate configuration: the edges cannot be evaluated at the initial poses "
                                                   "(a rim or silhouette the start pose cannot see: give the photos better guesses)");
    std::vector<double> columnNorm(static_cast<std::size_t>(state.ties.freeCount), 0.0);
    for (std::size_t i = 0; i < jacobian.values.size(); ++i)
        columnNorm[static_cast<std::size_t>(jacobian.cols[i])] += jacobian.values[i] * jacobian.values[i];
    for (int u = 0; u < state.ties.freeCount; ++u)
        if (columnNorm[static_cast<std::size_t>(u)] < 1e-18)
            throw Error(state.project.source.string(),
                        unknownAt(state, u) + " is constrained by no edge (link an edge that depends on it, or fix it)");
}

/// Standard deviations from the covariance, scaled by the residuals' own variance.
struct Deviations {
    std::vector<double> unknowns_m;
};

/// -1 when the Jacobian at the solution has full column rank, else the column that moves most in
/// its near null space (what the edges cannot fix). Checked here, with a margin over Ceres' own
/// test, because ceres::Covariance reports a rank deficiency through glog on stderr, and a
/// failure must stay one line.
int weakestColumn(ceres::Problem& problem, const std::vector<double*>& blocks) {
    ceres::Problem::EvaluateOptions evaluate;
    evaluate.parameter_blocks = blocks;
    ceres::CRSMatrix crs;
    problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &crs);
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int row = 0; row < crs.num_rows; ++row)
        for (int i = crs.rows[static_cast<std::size_t>(row)]; i < crs.rows[static_cast<std::size_t>(row) + 1]; ++i)
            jacobian(row, crs.cols[static_cast<std::size_t>(i)]) = crs.values[static_cast<std::size_t>(i)];
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeFullV);
    const Eigen::VectorXd& sigma = svd.singularValues();
    const Eigen::Index last = jacobian.cols() - 1;
    const double smallest = last < sigma.size() ? sigma(last) : 0.0;
    if (smallest > 1e-6 * sigma(0)) return -1;  // Ceres' default is 1e-7 on the Jacobian
    Eigen::Index column = 0;
    svd.matrixV().col(last).cwiseAbs().maxCoeff(&column);
    return static_cast<int>(column);
}


Deviations covarianceOf(State& state, ceres::Problem& problem, double variance_px2) {
    ceres::Covariance::Options options;
    options.algorithm_type = ceres::DENSE_SVD;
    options.num_threads = 1;
    ceres::Covariance covariance(options);
    std::vector<std::pair<const double*, const double*>> blocks;
    if (state.ties.freeCount > 0) blocks.emplace_back(state.unknowns.data(), state.unknowns.data());
    for (const Pose& pose : state.poses) blocks.emplace_back(pose.data(), pose.data());
    std::vector<double*> parameterBlocks;
    for (const auto& block : blocks) parameterBlocks.push_back(const_cast<double*>(block.first));
    // The lens blocks too: Ceres' covariance sees every free block, so one the edges cannot fix
    // must be named here, not fail there.
    for (double* block : lensBlocks(state)) parameterBlocks.push_back(block);
    if (const int weak = weakestColumn(problem, parameterBlocks); weak >= 0)
        throw Error(state.project.source.string(),
                    "degenerate configuration: the edges do not fix " + unknownAt(state, weak) +
                        " (the covariance is rank-deficient: add edges in other directions, or more photos)");
    if (!covariance.Compute(blocks, &problem))
        throw Error(state.project.source.string(), "degenerate configuration: the covariance cannot be computed");
    Deviations deviations;
    const auto n = static_cast<std::size_t>(state.ties.freeCount);
    std::vector<double> c(n * n, 0.0);
    if (n > 0) covariance.GetCovarianceBlock(state.unknowns.data(), state.unknowns.data(), c.data());
    for (std::size_t i = 0; i < n; ++i) deviations.unknowns_m.push_back(std::sqrt(std::max(0.0, c[i * n + i] * variance_px2)));
    return deviations;
}

PhotoResult photoResultOf(const State& state, std::size_t p) {
    const Photo& photo = state.project.photos[p];
    const Pose& pose = state.poses[p];
    double q[4];
    ceres::AngleAxisToQuaternion(pose.data(), q);  // R_camera_world
    PhotoResult result;
    result.id = photo.id;
    result.position_m = {pose[3], pose[4], pose[5]};
    result.rotation_wxyz = glm::conjugate(glm::normalize(glm::dquat(q[0], q[1], q[2], q[3])));
    const double factor = state.focal[static_cast<std::size_t>(state.cameraOf[p])];
    result.fx_px = photo.intrinsics.fx * factor;
    result.fy_px = photo.intrinsics.fy * factor;
    const std::array<double, 2>& radial = state.radial[static_cast<std::size_t>(state.cameraOf[p])];
    result.k1 = radial[0];
    result.k2 = radial[1];
    return result;
}

/// Each edge's and photo's residuals into `solution`; returns the sum of squares and the point count.
std::pair<double, int> addEdgeResiduals(State& state, ModelSolution& solution) {
    const Project& project = state.project;
    const SolveOptions& options = state.options;
    double sumSquares = 0.0;
    int points = 0;
    std::vector<double> photoSquares(project.photos.size(), 0.0);
    std::vector<int> photoPoints(project.photos.size(), 0);
    for (std::size_t e = 0; e < project.edges.size(); ++e) {
        const std::vector<double> residuals = state.residualsOf(e);
        double squares = 0.0;
        for (double r : residuals) squares += r * r;
        // Rims give 2 residuals per point, lines 1: count points, so the RMS is a distance.
        const int edgePoints = residuals.size() == 4 ? 2 : 3;
        const auto photo = static_cast<std::size_t>(project.edges[e].photo);
        sumSquares += squares;
        points += edgePoints;
        photoSquares[photo] += squares;
        photoPoints[photo] += edgePoints;
        ++solution.photos[photo].edges;
        EdgeResult result{edgeLabel(project, project.edges[e]), project.photos[photo].id, std::sqrt(squares / edgePoints), false};
        result.distrusted = !(result.rms_px <= 3.0 * options.robustScale_px);
        solution.edges.push_back(std::move(result));
    }
    solution.edgeRms_px = std::sqrt(sumSquares / std::max(points, 1));
    for (std::size_t p = 0; p < project.photos.size(); ++p)
        solution.photos[p].rms_px = std::sqrt(photoSquares[p] / std::max(photoPoints[p], 1));

    return {sumSquares, points};
}

}  // namespace

ModelSolution solveModel(const Project& project, const SolveOptions& options) {
    State state{project, options, detail::tieParameters(project), {}, {}, {}, {}, {}, {}, {}};
    checkEdgesPerPhoto(project);
    const std::vector<double> initial = initialParameters(project);
    for (int u = 0; u < state.ties.freeCount; ++u)
        state.unknowns.push_back(initial[static_cast<std::size_t>(state.ties.representative[static_cast<std::size_t>(u)])]);
    if (state.unknowns.empty()) state.unknowns.push_back(0.0);  // Ceres wants a block; no cost reads it
    state.poses.resize(project.photos.size());
    std::map<std::filesystem::path, int> cameras;
    for (const Photo& photo : project.photos) {
        const auto [it, added] = cameras.emplace(photo.camera, static_cast<int>(cameras.size()));
        state.cameraOf.push_back(it->second);
        if (!added) continue;
        state.cameraFiles.push_back(photo.camera);
        state.radial.push_back({photo.intrinsics.distortion[0], photo.intrinsics.distortion[1]});
    }
    state.focal.assign(cameras.size(), 1.0);
    for (const EdgeObservation& edge : project.edges)
        state.ideal_px.push_back(detail::undistortSegment(project.photos[static_cast<std::size_t>(edge.photo)].intrinsics, edge.segment_px));

    initialisePoses(state);

    {
        ceres::Problem coarse;
        for (std::size_t e = 0; e < project.edges.size(); ++e) state.addEdge(coarse, e, kCoarseScaleFactor * options.robustScale_px);
        if (state.ties.freeCount == 0) coarse.SetParameterBlockConstant(state.unknowns.data());
        checkConstrained(state, coarse);
        ceres::Solver::Summary summary;
        ceres::Solve(solverOptions(options), &coarse, &summary);
    }
    ceres::Problem problem;
    for (std::size_t e = 0; e < project.edges.size(); ++e) state.addEdge(problem, e, options.robustScale_px);
    if (state.ties.freeCount == 0) problem.SetParameterBlockConstant(state.unknowns.data());
    ceres::Solver::Summary summary;
    ceres::Solve(solverOptions(options), &problem, &summary);
    if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost))
        throw Error(project.source.string(), "degenerate configuration: the solver failed (" + summary.message + ")");

    ModelSolution solution;
    solution.params = state.flat();
    solution.iterations = static_cast<int>(summary.iterations.size());
    solution.converged = summary.termination_type == ceres::CONVERGENCE;
    for (std::size_t p = 0; p < project.photos.size(); ++p) solution.photos.push_back(photoResultOf(state, p));
    const auto [sumSquares, points] = addEdgeResiduals(state, solution);
    // The residual variance per point scales the unit-weight covariance to metres.
    const int lensUnknowns = static_cast<int>(cameras.size()) * ((options.refineFocal ? 1 : 0) + (options.refineDistortion ? 2 : 0));
    const int dof = std::max(1, points - state.ties.freeCount - 6 * static_cast<int>(project.photos.size()) - lensUnknowns);
    const Deviations deviations = covarianceOf(state, problem, sumSquares / dof);
    const std::vector<int> offsets = parameterOffsets(project);
    for (std::size_t b = 0; b < project.blocks.size(); ++b)
        for (std::size_t i = 0; i < project.blocks[b].params.size(); ++i) {
            const auto flatIndex = static_cast<std::size_t>(offsets[b]) + i;
            const int unknown = state.ties.freeIndex[flatIndex];
            solution.parameters.push_back({parameterLabel(project, {static_cast<int>(b), static_cast<int>(i)}),
                                           solution.params[flatIndex],
                                           unknown >= 0 ? deviations.unknowns_m[static_cast<std::size_t>(unknown)] : 0.0,
                                           unknown < 0});
        }
    return solution;
}

}  // namespace cw::photomodel
