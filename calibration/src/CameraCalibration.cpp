#include <cw/core/Angles.h>
#include <cw/calibration/CameraCalibration.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <system_error>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>

#include "BoardReprojectionCost.h"

namespace cw::calibration {
namespace {

using Intrinsics = std::array<double, kIntrinsicParameters>;
using ViewPose = std::array<double, detail::kViewPoseParameters>;  // angle-axis, then translation
constexpr std::size_t kK3 = 8;
// How many rejected images a message names before it says "and N more".
constexpr std::size_t kNamedInMessage = 3;

std::string formatted(const char* format, double value) {
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

std::string sizeText(const BoardView& view) { return std::to_string(view.width_px) + "x" + std::to_string(view.height_px); }

std::vector<cv::Point3f> objectPointsOf(const BoardView& view) {
    std::vector<cv::Point3f> points;
    for (const BoardCorner& corner : view.corners)
        points.emplace_back(static_cast<float>(corner.point.p_board.x), static_cast<float>(corner.point.p_board.y),
                            static_cast<float>(corner.point.p_board.z));
    return points;
}

std::vector<cv::Point2f> imagePointsOf(const BoardView& view) {
    std::vector<cv::Point2f> points;
    for (const BoardCorner& corner : view.corners)
        points.emplace_back(static_cast<float>(corner.pixel_px.x), static_cast<float>(corner.pixel_px.y));
    return points;
}

glm::dvec3 cameraPoint(const ViewPose& pose, const glm::dvec3& p_board) {
    const double point[3] = {p_board.x, p_board.y, p_board.z};
    double p_camera[3];
    ceres::AngleAxisRotatePoint(pose.data(), point, p_camera);
    return {p_camera[0] + pose[3], p_camera[1] + pose[4], p_camera[2] + pose[5]};
}

double viewRms_px(const BoardView& view, const Intrinsics& intrinsics, const ViewPose& pose) {
    double sum = 0.0;
    for (const BoardCorner& corner : view.corners) {
        const glm::dvec3 p_camera = cameraPoint(pose, corner.point.p_board);
        if (!(p_camera.z > 0.0)) return std::numeric_limits<double>::infinity();
        double pixel[2];
        projectPinhole(intrinsics.data(), &p_camera.x, pixel);
        sum += (pixel[0] - corner.pixel_px.x) * (pixel[0] - corner.pixel_px.x) +
               (pixel[1] - corner.pixel_px.y) * (pixel[1] - corner.pixel_px.y);
    }
    return std::sqrt(sum / static_cast<double>(view.corners.size()));
}

// The board's normal (its z axis) in the camera frame.
glm::dvec3 boardNormal_camera(const ViewPose& pose) {
    const double z_board[3] = {0.0, 0.0, 1.0};
    double normal[3];
    ceres::AngleAxisRotatePoint(pose.data(), z_board, normal);
    return {normal[0], normal[1], normal[2]};
}

// The pose of a view with the current intrinsics (IPPE suits planar boards: no initial guess,
// no local minimum), refined by Levenberg-Marquardt; std::nullopt when OpenCV finds none.
std::optional<ViewPose> solveViewPose(const BoardView& view, const Intrinsics& intrinsics) {
    const cv::Matx33d K(intrinsics[0], 0.0, intrinsics[2], 0.0, intrinsics[1], intrinsics[3], 0.0, 0.0, 1.0);
    const cv::Vec<double, 5> distortion(intrinsics[4], intrinsics[5], intrinsics[6], intrinsics[7], intrinsics[8]);
    cv::Vec3d rvec, tvec;
    try {
        if (!cv::solvePnP(objectPointsOf(view), imagePointsOf(view), K, distortion, rvec, tvec, false, cv::SOLVEPNP_IPPE))
            return std::nullopt;
        cv::solvePnPRefineLM(objectPointsOf(view), imagePointsOf(view), K, distortion, rvec, tvec);
    } catch (const cv::Exception&) {
        return std::nullopt;
    }
    const ViewPose pose{rvec[0], rvec[1], rvec[2], tvec[0], tvec[1], tvec[2]};
    if (!std::all_of(pose.begin(), pose.end(), [](double v) { return std::isfinite(v); }) || !(pose[5] > 0.0))
        return std::nullopt;
    return pose;
}

// Zhang's closed form for the focal length (principal point at the centre, no distortion).
std::optional<Intrinsics> initialIntrinsics(std::span<const BoardView* const> views) {
    std::vector<std::vector<cv::Point3f>> objects;
    std::vector<std::vector<cv::Point2f>> images;
    for (const BoardView* view : views) {
        objects.push_back(objectPointsOf(*view));
        images.push_back(imagePointsOf(*view));
    }
    cv::Mat K;
    try {
        K = cv::initCameraMatrix2D(objects, images, cv::Size(views.front()->width_px, views.front()->height_px), 1.0);
    } catch (const cv::Exception&) {
        return std::nullopt;
    }
    const Intrinsics intrinsics{K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2), 0, 0, 0, 0, 0};
    if (!std::isfinite(intrinsics[0]) || !(intrinsics[0] > 0.0) || !std::isfinite(intrinsics[1]) || !(intrinsics[1] > 0.0))
        return std::nullopt;
    return intrinsics;
}

// The largest angle between two views' board normals.
double viewSpread_deg(std::span<const ViewPose> poses) {
    double largest_rad = 0.0;
    for (std::size_t a = 0; a < poses.size(); ++a)
        for (std::size_t b = a + 1; b < poses.size(); ++b) {
            const double cosine = glm::dot(boardNormal_camera(poses[a]), boardNormal_camera(poses[b]));
            largest_rad = std::max(largest_rad, std::acos(std::clamp(cosine, -1.0, 1.0)));
        }
    return degreesFromRadians(largest_rad);
}

// The largest normalised radius at which a corner is seen: how much of the lens the views cover.
double largestRadius(std::span<const BoardView* const> views, std::span<const ViewPose> poses) {
    double largest = 0.0;
    for (std::size_t v = 0; v < views.size(); ++v)
        for (const BoardCorner& corner : views[v]->corners) {
            const glm::dvec3 p_camera = cameraPoint(poses[v], corner.point.p_board);
            if (p_camera.z > 0.0) largest = std::max(largest, std::hypot(p_camera.x, p_camera.y) / p_camera.z);
        }
    return largest;
}

ceres::Solver::Summary bundleAdjust(std::span<const BoardView* const> views, Intrinsics& intrinsics, std::span<ViewPose> poses,
                                    bool estimateK3, const CameraCalibrationSettings& settings) {
    ceres::Problem problem;
    for (std::size_t v = 0; v < views.size(); ++v)
        for (const BoardCorner& corner : views[v]->corners)
            problem.AddResidualBlock(detail::BoardReprojectionCost::create(corner.point.p_board, corner.pixel_px).release(),
                                     new ceres::HuberLoss(settings.huberScale_px), intrinsics.data(), poses[v].data());
    if (!estimateK3) {
        intrinsics[kK3] = 0.0;
        problem.SetManifold(intrinsics.data(), new ceres::SubsetManifold(kIntrinsicParameters, {static_cast<int>(kK3)}));
    }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_SCHUR;
    options.max_num_iterations = settings.maxIterations;
    options.function_tolerance = 1e-12;
    options.parameter_tolerance = 1e-12;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    return summary;
}

// Throws cw::Error when the views' board normals all lie within settings.minViewSpread_deg.
void requireViewSpread(std::span<const ViewPose> poses, const CameraCalibrationSettings& settings) {
    const double spread_deg = viewSpread_deg(poses);
    if (spread_deg >= settings.minViewSpread_deg) return;
    throw Error("camera calibration", "the " + std::to_string(poses.size()) + " views see the board from one direction (normals within " +
                                          formatted("%.1f", spread_deg) + " deg, need " + formatted("%.0f", settings.minViewSpread_deg) +
                                          "): tilt the board between photos");
}

std::string rejectedList(const std::vector<CalibrationImage>& images) {
    std::string list;
    std::size_t named = 0, more = 0;
    for (const CalibrationImage& image : images) {
        if (image.used || image.rejection.empty()) continue;
        if (named == kNamedInMessage) {
            ++more;
            continue;
        }
        list += (named++ ? "; " : "") + image.name + " (" + image.rejection + ")";
    }
    if (more) list += "; and " + std::to_string(more) + " more";
    return list.empty() ? "" : "; rejected: " + list;
}

Error tooFewViews(int usable, const CameraCalibrationSettings& settings, const std::vector<CalibrationImage>& images) {
    return Error("camera calibration", std::to_string(usable) + " usable view" + (usable == 1 ? "" : "s") + " of the board in " +
                     std::to_string(images.size()) + " image" + (images.size() == 1 ? "" : "s") + ", need at least " +
                     std::to_string(settings.minViews) + " (a planar board gives the intrinsics only from several views at different angles)" +
                     rejectedList(images));
}

}  // namespace

int CameraCalibrationResult::imagesUsed() const noexcept {
    return static_cast<int>(std::count_if(images.begin(), images.end(), [](const CalibrationImage& i) { return i.used; }));
}

int CameraCalibrationResult::imagesRejected() const noexcept { return static_cast<int>(images.size()) - imagesUsed(); }

CameraCalibrationResult calibrateCamera(std::span<const BoardView> views, const CameraCalibrationSettings& settings) {
    if (views.empty()) throw Error("camera calibration", "no images given");
    for (const BoardView& view : views)
        if (view.width_px != views.front().width_px || view.height_px != views.front().height_px)
            throw Error("camera calibration", view.name + " is " + sizeText(view) + " but " + views.front().name + " is " +
                                                  sizeText(views.front()) + " (one camera mode per calibration)");

    CameraCalibrationResult result;
    std::vector<std::size_t> used;  // indices into views
    for (std::size_t i = 0; i < views.size(); ++i) {
        const BoardView& view = views[i];
        CalibrationImage& image = result.images.emplace_back();
        image.name = view.name;
        image.corners = static_cast<int>(view.corners.size());
        if (view.corners.empty()) image.rejection = "board not found";
        else if (view.tagCount > 0 && view.tagCount < settings.minTagsPerView)
            image.rejection = std::to_string(view.tagCount) + " tag" + (view.tagCount == 1 ? "" : "s") + ", need " +
                              std::to_string(settings.minTagsPerView);
        else if (image.corners < settings.minCornersPerView)
            image.rejection = std::to_string(image.corners) + " corners, need " + std::to_string(settings.minCornersPerView);
        else used.push_back(i);
    }
    const auto usedViews = [&] {
        std::vector<const BoardView*> list;
        for (std::size_t i : used) list.push_back(&views[i]);
        return list;
    };
    // At least one view whatever the settings say: everything below reads the first.
    const std::size_t minViews = static_cast<std::size_t>(std::max(settings.minViews, 1));
    if (used.size() < minViews) throw tooFewViews(static_cast<int>(used.size()), settings, result.images);

    std::optional<Intrinsics> initial = initialIntrinsics(usedViews());
    if (!initial)
        throw Error("camera calibration", "no initial focal length from the board's homographies (are the views all parallel?)");
    Intrinsics intrinsics = *initial;
    std::vector<ViewPose> poses;
    for (std::size_t k = 0; k < used.size();) {
        if (auto pose = solveViewPose(views[used[k]], intrinsics)) {
            poses.push_back(*pose);
            ++k;
        } else {
            result.images[used[k]].rejection = "no board pose";
            used.erase(used.begin() + static_cast<std::ptrdiff_t>(k));
        }
    }

    bool estimateK3 = settings.k3 == K3Policy::Estimate;
    ceres::Solver::Summary summary;
    for (int round = 0;; ++round) {
        if (used.size() < minViews) throw tooFewViews(static_cast<int>(used.size()), settings, result.images);
        requireViewSpread(poses, settings);
        const std::vector<const BoardView*> list = usedViews();
        summary = bundleAdjust(list, intrinsics, poses, estimateK3, settings);
        // The initial poses come from a guessed focal length and no distortion, so nearly
        // parallel views can look tilted until the adjustment has run (and then it often fails
        // to converge, as focal length and distance trade off): the spread is checked again.
        requireViewSpread(poses, settings);
        // Ceres counts the evaluation at the start as iteration 0.
        if (summary.termination_type != ceres::CONVERGENCE)
            throw Error("camera calibration", "the solver did not converge after " + std::to_string(summary.iterations.size() - 1) +
                                                  " iterations (" + summary.message + ")");
        std::size_t corners = 0;
        for (const BoardView* view : list) corners += view->corners.size();
        if (settings.k3 == K3Policy::Auto && !estimateK3 && largestRadius(list, poses) >= settings.k3MinRadius &&
            corners >= static_cast<std::size_t>(settings.k3MinCorners)) {
            estimateK3 = true;  // a wide field is covered: solve again with k3 free
            continue;
        }
        std::vector<double> rms_px;
        for (std::size_t k = 0; k < used.size(); ++k) rms_px.push_back(viewRms_px(*list[k], intrinsics, poses[k]));
        std::vector<double> sorted = rms_px;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
        const double median_px = sorted[sorted.size() / 2];
        const double limit_px = std::max(settings.outlierFactor * median_px, settings.outlierFloor_px);
        // Outliers are dropped for at most kDropRounds rounds; whatever is dropped is followed by
        // a new adjustment, so the result is always fitted to exactly the views it reports as used.
        constexpr int kDropRounds = 6;
        bool dropped = false;
        for (std::size_t k = used.size(); round < kDropRounds && k-- > 0;) {
            if (rms_px[k] <= limit_px) continue;
            result.images[used[k]].rejection =
                "outlier: RMS " + formatted("%.2f", rms_px[k]) + " px, median " + formatted("%.2f", median_px) + " px";
            used.erase(used.begin() + static_cast<std::ptrdiff_t>(k));
            poses.erase(poses.begin() + static_cast<std::ptrdiff_t>(k));
            dropped = true;
        }
        if (!dropped) break;
    }

    const bool plausible = std::all_of(intrinsics.begin(), intrinsics.end(), [](double v) { return std::isfinite(v); }) &&
                           intrinsics[0] > 0.0 && intrinsics[1] > 0.0 && intrinsics[2] >= 0.0 && intrinsics[3] >= 0.0 &&
                           intrinsics[2] < views.front().width_px && intrinsics[3] < views.front().height_px;
    if (!plausible)
        throw Error("camera calibration", "degenerate solution (fx " + formatted("%.1f", intrinsics[0]) + ", cx " +
                                              formatted("%.1f", intrinsics[2]) + " px): the views do not determine the intrinsics");

    for (std::size_t i : used) result.images[i].used = true;
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < used.size(); ++k) {
        const BoardView& view = views[used[k]];
        const double rms = viewRms_px(view, intrinsics, poses[k]);
        result.images[used[k]].rms_px = rms;
        sum += rms * rms * static_cast<double>(view.corners.size());
        count += view.corners.size();
    }
    // Rejected views keep a figure too, from their own pose under the final intrinsics, so a
    // report shows how far off they are.
    for (std::size_t i = 0; i < views.size(); ++i)
        if (!result.images[i].used && views[i].corners.size() >= 4)
            if (auto pose = solveViewPose(views[i], intrinsics)) result.images[i].rms_px = viewRms_px(views[i], intrinsics, *pose);
    result.intrinsics = intrinsicsOf(intrinsics, views.front().width_px, views.front().height_px);
    result.rms_px = std::sqrt(sum / static_cast<double>(count));
    result.k3Estimated = estimateK3;
    result.solverIterations = static_cast<int>(summary.iterations.size());
    return result;
}

CameraCalibrationResult calibrateCameraFromImages(std::span<const std::filesystem::path> images, const BoardSpec& board,
                                                  const CameraCalibrationSettings& settings) {
    BoardDetector detector(board);
    std::vector<BoardView> views;
    for (const std::filesystem::path& path : images) {
        BoardView view = detector.detectFile(path);
        if (!views.empty() && (view.width_px != views.front().width_px || view.height_px != views.front().height_px))
            throw Error(view.name, "image is " + sizeText(view) + " but " + views.front().name + " is " + sizeText(views.front()) +
                                       " (one camera mode per calibration)");
        views.push_back(std::move(view));
    }
    if (!views.empty() && std::all_of(views.begin(), views.end(), [](const BoardView& v) { return v.corners.empty(); }))
        throw Error("camera calibration", "board '" + board.text + "' not found in any of the " + std::to_string(views.size()) +
                                              " images (wrong --board?)");
    return calibrateCamera(views, settings);
}

void writeCameraCalibration(const CameraCalibrationResult& result, const std::filesystem::path& cameraJsonPath,
                            const std::filesystem::path& reportPath) {
    const tracking::CameraIntrinsics& c = result.intrinsics;
    std::string reportText;
    if (!reportPath.empty()) {
        nlohmann::json images = nlohmann::json::array();
        for (const CalibrationImage& image : result.images) {
            nlohmann::json entry{{"name", image.name}, {"corners", image.corners}, {"used", image.used}};
            entry["rms_px"] = image.rms_px >= 0.0 ? nlohmann::json(image.rms_px) : nlohmann::json(nullptr);
            if (!image.used) entry["rejection"] = image.rejection;
            images.push_back(std::move(entry));
        }
        const nlohmann::json report{
            {"rms_px", result.rms_px},
            {"images_used", result.imagesUsed()},
            {"images_rejected", result.imagesRejected()},
            {"k3_estimated", result.k3Estimated},
            {"solver_iterations", result.solverIterations},
            {"camera",
             {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}, {"distortion", c.distortion}}},
            {"images", std::move(images)}};
        reportText = report.dump(2) + "\n";
    }
    const std::map<std::string, double, std::less<>> extras{{"rms_px", result.rms_px}};
    // The camera file first: it is what the next command needs; the report only describes it.
    tracking::writeCameraJson(cameraJsonPath, c, extras);
    if (reportPath.empty()) return;
    try {
        writeFileAtomically(reportPath, reportText);
    } catch (const Error& failure) {
        // The message already names the report; the user must also learn that camera.json is new.
        throw Error(std::string(failure.what()) + " (camera file " + cameraJsonPath.string() + " was written)");
    }
}

}  // namespace cw::calibration
