#include <cw/core/Angles.h>
#include <cw/calibration/WallRegistration.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <numeric>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cw/core/Error.h>
#include <cw/tracking/AprilTagDetector.h>

#include "GrayImageFile.h"
#include "ScreenCornerCost.h"

namespace cw::calibration {
namespace {

/// T_wall_camera from the solver's T_camera_wall (angle-axis, translation).
tracking::RigidTransform inverseOfAngleAxisPose(const std::array<double, 6>& T_camera_wall) {
    double q[4];  // w, x, y, z
    ceres::AngleAxisToQuaternion(T_camera_wall.data(), q);
    const glm::dquat R_camera_wall = glm::normalize(glm::dquat(q[0], q[1], q[2], q[3]));
    const glm::dquat R_wall_camera = glm::conjugate(R_camera_wall);
    const glm::dvec3 t_camera_wall(T_camera_wall[3], T_camera_wall[4], T_camera_wall[5]);
    return {R_wall_camera, -(R_wall_camera * t_camera_wall)};
}

/// A screen's unknowns (see WallRegistration.h): T_wall_screen of its pixel frame and its pitch.
struct ScreenState {
    std::array<double, 6> pose{};  ///< angle-axis R_wall_screen, then pc in the wall frame
    std::array<double, 2> pitch_m{};
};

/// One detected tag corner of a used photo, with the screen pixel it shows.
struct Observation {
    int photo = 0;
    int screen = 0;
    int id = 0;
    glm::dvec2 p_screen_px{0.0};
    glm::dvec2 detected_px{0.0};
};

/// Where a tag id is shown: the screen and its 4 corners in that screen's pixel frame.
struct TagOnScreen {
    int screen = 0;
    std::array<glm::dvec2, 4> corners_px{};
};

std::string screenGeometryProblem(const ScreenToCalibrate& s) {
    for (const glm::dvec3& p : {s.pa_m, s.pb_m, s.pc_m})
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return "a corner is not finite";
    const glm::dvec3 right = s.pb_m - s.pa_m;
    const glm::dvec3 up = s.pc_m - s.pa_m;
    if (glm::length(right) < 1e-3 || glm::length(up) < 1e-3) return "an edge is shorter than 1 mm";
    // The same tolerance as the wall file's (render::kScreenRightAngleTolerance_rad, 0.5 degrees).
    const double cosine = glm::dot(right, up) / (glm::length(right) * glm::length(up));
    if (std::abs(cosine) > std::sin(radiansFromDegrees(0.5)))
        return "pb - pa and pc - pa are not at a right angle";
    return {};
}

/// The initial state from the corners as given: x along pb - pa, y from pc toward pa (down).
ScreenState stateOf(const ScreenToCalibrate& s) {
    const glm::dvec3 x = glm::normalize(s.pb_m - s.pa_m);
    const glm::dvec3 yRaw = s.pa_m - s.pc_m;
    // Gram-Schmidt: the wall file's right angle holds to 0.5 degrees, the rotation must be exact.
    const glm::dvec3 y = glm::normalize(yRaw - glm::dot(yRaw, x) * x);
    const glm::dvec3 z = glm::cross(x, y);
    // Column-major, as ceres::RotationMatrixToAngleAxis expects by default.
    const double R[9] = {x.x, x.y, x.z, y.x, y.y, y.z, z.x, z.y, z.z};
    ScreenState state;
    ceres::RotationMatrixToAngleAxis(R, state.pose.data());
    state.pose[3] = s.pc_m.x;
    state.pose[4] = s.pc_m.y;
    state.pose[5] = s.pc_m.z;
    state.pitch_m = {glm::length(s.pb_m - s.pa_m) / s.width_px, glm::length(s.pa_m - s.pc_m) / s.height_px};
    return state;
}

glm::dvec3 wallPointOf(const ScreenState& state, glm::dvec2 p_px) {
    const double p_screen[3] = {p_px.x * state.pitch_m[0], p_px.y * state.pitch_m[1], 0.0};
    double p_wall[3];
    ceres::AngleAxisRotatePoint(state.pose.data(), p_screen, p_wall);
    return {p_wall[0] + state.pose[3], p_wall[1] + state.pose[4], p_wall[2] + state.pose[5]};
}

cv::Mat cameraMatrixOf(const tracking::CameraIntrinsics& c) {
    return (cv::Mat_<double>(3, 3) << c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0);
}

double rmsOf(double sumSquares, int count) { return count > 0 ? std::sqrt(sumSquares / count) : 0.0; }

}  // namespace

WallPhoto loadWallPhoto(const std::filesystem::path& path) {
    const cv::Mat gray = detail::readGrayImage(path);
    WallPhoto photo{path.filename().string(), {gray.cols, gray.rows, {}}};
    photo.image.pixels.resize(static_cast<std::size_t>(gray.cols) * gray.rows);
    for (int y = 0; y < gray.rows; ++y) std::copy_n(gray.ptr<std::uint8_t>(y), gray.cols, photo.image.pixels.data() + y * gray.cols);
    return photo;
}

WallRegistrationResult registerWall(std::span<const ScreenToCalibrate> screens, const tracking::CameraIntrinsics& camera,
                                    std::span<const WallPhoto> photos, const WallRegistrationSettings& settings) {
    if (screens.empty()) throw Error("wall registration: the wall has no screens");
    for (const ScreenToCalibrate& s : screens)
        if (const std::string problem = screenGeometryProblem(s); !problem.empty())
            throw Error("screen '" + s.name + "': impossible geometry: " + problem);
    if (std::none_of(screens.begin(), screens.end(), [](const ScreenToCalibrate& s) { return s.measured; }))
        throw Error("nothing fixes the scale: mark a screen measured (\"measured\": true in the wall file)");
    if (photos.empty()) throw Error("wall registration: no photos given");
    for (const WallPhoto& photo : photos)
        if (photo.image.width_px != camera.width || photo.image.height_px != camera.height)
            throw Error("photo '" + photo.name + "': " + std::to_string(photo.image.width_px) + "x" +
                        std::to_string(photo.image.height_px) + " px, but the camera is calibrated for " +
                        std::to_string(camera.width) + "x" + std::to_string(camera.height) + " px");

    const std::vector<ScreenPattern> patterns = planWallPatterns(screens);
    std::map<int, TagOnScreen> tagsById;
    for (std::size_t s = 0; s < patterns.size(); ++s)
        for (const PatternCorner& corner : patternCorners(patterns[s])) {
            TagOnScreen& tag = tagsById[corner.id];
            tag.screen = static_cast<int>(s);
            tag.corners_px[corner.corner] = corner.p_px;
        }

    std::vector<ScreenState> states;
    for (const ScreenToCalibrate& s : screens) states.push_back(stateOf(s));

    WallRegistrationResult result;
    const std::array<double, kIntrinsicParameters> intrinsics = parametersOf(camera);
    const cv::Mat K = cameraMatrixOf(camera);
    const cv::Mat distortion(camera.distortion, true);
    tracking::AprilTagDetector detector({.threads = settings.threads, .quadDecimate = 1.0f, .borderCells = 1});
    std::vector<Observation> observations;
    std::vector<std::array<double, 6>> cameraPoses;  // per used photo
    std::vector<int> usedPhotoIndex(photos.size(), -1);

    for (std::size_t p = 0; p < photos.size(); ++p) {
        const WallPhoto& photo = photos[p];
        PhotoReport report;
        report.name = photo.name;
        const auto reject = [&](std::string why) {
            report.rejection = std::move(why);
            result.photos.push_back(report);
        };
        std::vector<tracking::AprilTagDetection> detections = detector.detect(
            {photo.image.width_px, photo.image.height_px, photo.image.width_px, photo.image.pixels.data()});
        std::erase_if(detections, [&](const tracking::AprilTagDetection& d) { return !tagsById.contains(d.id); });
        std::sort(detections.begin(), detections.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
        for (std::size_t i = 1; i < detections.size(); ++i)
            if (detections[i].id == detections[i - 1].id)
                throw Error("photo '" + photo.name + "': tag " + std::to_string(detections[i].id) +
                            " is seen twice (a reflection, or the pattern shown twice?)");
        report.tags = static_cast<int>(detections.size());
        if (report.tags < settings.minTagsPerPhoto) {
            reject(std::to_string(report.tags) + " pattern tags decoded (at least " +
                   std::to_string(settings.minTagsPerPhoto) + " needed)");
            continue;
        }

        // The camera pose from the initial corners; the measured screens' alone when they suffice,
        // since the others are only roughly known.
        std::vector<cv::Point3d> allWall, measuredWall;
        std::vector<cv::Point2d> allImage, measuredImage;
        for (const tracking::AprilTagDetection& d : detections) {
            const TagOnScreen& tag = tagsById.at(d.id);
            for (int c = 0; c < 4; ++c) {
                const glm::dvec3 w = wallPointOf(states[tag.screen], tag.corners_px[c]);
                allWall.emplace_back(w.x, w.y, w.z);
                allImage.emplace_back(d.corners_px[c].x, d.corners_px[c].y);
                if (screens[tag.screen].measured) {
                    measuredWall.push_back(allWall.back());
                    measuredImage.push_back(allImage.back());
                }
            }
        }
        const bool fromMeasured = static_cast<int>(measuredWall.size()) >= 4 * settings.minTagsPerPhoto;
        const std::vector<cv::Point3d>& pnpWall = fromMeasured ? measuredWall : allWall;
        const std::vector<cv::Point2d>& pnpImage = fromMeasured ? measuredImage : allImage;
        cv::Mat rvec, tvec;
        bool posed = false;
        try {
            posed = cv::solvePnP(pnpWall, pnpImage, K, distortion, rvec, tvec, false, cv::SOLVEPNP_SQPNP) &&
                    cv::solvePnP(pnpWall, pnpImage, K, distortion, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
        } catch (const cv::Exception&) {
            posed = false;
        }
        if (!posed) {
            reject("no camera pose fits its tags (solvePnP failed)");
            continue;
        }
        const std::array<double, 6> pose{rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2),
                                         tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)};
        usedPhotoIndex[p] = static_cast<int>(cameraPoses.size());
        cameraPoses.push_back(pose);
        for (const tracking::AprilTagDetection& d : detections) {
            const TagOnScreen& tag = tagsById.at(d.id);
            for (int c = 0; c < 4; ++c)
                observations.push_back({usedPhotoIndex[p], tag.screen, d.id, tag.corners_px[c], d.corners_px[c]});
        }
        report.used = true;
        result.photos.push_back(report);
    }
    if (cameraPoses.empty())
        throw Error("no photo shows at least " + std::to_string(settings.minTagsPerPhoto) +
                    " of the patterns' tags (are the patterns shown, and camera.json this camera's?)");

    // Each screen must be seen, by enough tags, and tied to a measured screen by photos that show
    // both (directly or through other screens): otherwise nothing fixes its pose.
    std::vector<int> group(screens.size());
    std::iota(group.begin(), group.end(), 0);
    const auto root = [&](int s) {
        while (group[s] != s) s = group[s] = group[group[s]];
        return s;
    };
    std::vector<std::vector<int>> screensOfPhoto(cameraPoses.size());
    std::vector<std::map<int, int>> tagsOfScreen(screens.size());
    for (const Observation& o : observations) {
        screensOfPhoto[o.photo].push_back(o.screen);
        ++tagsOfScreen[o.screen][o.id];
    }
    for (const std::vector<int>& seen : screensOfPhoto)
        for (int s : seen) group[root(s)] = root(seen.front());
    for (std::size_t s = 0; s < screens.size(); ++s) {
        const std::string where = "screen '" + screens[s].name + "'";
        if (tagsOfScreen[s].empty()) throw Error(where + " appears in no usable photo");
        if (screens[s].measured) continue;
        if (static_cast<int>(tagsOfScreen[s].size()) < settings.minTagsPerPhoto)
            throw Error(where + ": only " + std::to_string(tagsOfScreen[s].size()) + " of its tags seen (at least " +
                        std::to_string(settings.minTagsPerPhoto) + " needed for its pose and pitch)");
        bool tied = false;
        for (std::size_t m = 0; m < screens.size(); ++m) tied |= screens[m].measured && root(static_cast<int>(m)) == root(static_cast<int>(s));
        if (!tied)
            throw Error(where + " shares no photo with a measured screen (directly or through other screens): "
                        "take photos that show it together with a measured one");
    }

    ceres::Problem problem;
    for (const Observation& o : observations) {
        auto cost = std::make_unique<ceres::AutoDiffCostFunction<detail::ScreenCornerCost, 2, 6, 6, 2>>(
            new detail::ScreenCornerCost(intrinsics, o.p_screen_px.x, o.p_screen_px.y, o.detected_px.x, o.detected_px.y));
        problem.AddResidualBlock(cost.release(), new ceres::HuberLoss(settings.robustLoss_px), cameraPoses[o.photo].data(),
                                 states[o.screen].pose.data(), states[o.screen].pitch_m.data());
    }
    for (std::size_t s = 0; s < screens.size(); ++s)
        if (screens[s].measured) {
            problem.SetParameterBlockConstant(states[s].pose.data());
            problem.SetParameterBlockConstant(states[s].pitch_m.data());
        }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_SCHUR;
    options.max_num_iterations = settings.maxIterations;
    options.num_threads = std::max(1, settings.threads);
    options.function_tolerance = 1e-12;
    options.gradient_tolerance = 1e-12;
    options.parameter_tolerance = 1e-12;
    ceres::Solver::Summary summary;
    try {
        ceres::Solve(options, &problem, &summary);
    } catch (const std::exception& e) {
        throw Error(std::string("wall registration: the adjustment failed: ") + e.what());
    }
    if (!summary.IsSolutionUsable())
        throw Error("wall registration: the adjustment failed (" + summary.message + ")");

    // Rank-deficient (a screen whose pose or pitch the photos leave open): the covariance of the
    // free screens' unknowns does not exist.
    {
        ceres::Covariance::Options covarianceOptions;
        covarianceOptions.algorithm_type = ceres::DENSE_SVD;
        covarianceOptions.null_space_rank = 0;
        ceres::Covariance covariance(covarianceOptions);
        std::vector<std::pair<const double*, const double*>> blocks;
        for (std::size_t s = 0; s < screens.size(); ++s)
            if (!screens[s].measured) {
                blocks.emplace_back(states[s].pose.data(), states[s].pose.data());
                blocks.emplace_back(states[s].pitch_m.data(), states[s].pitch_m.data());
            }
        if (!blocks.empty() && !covariance.Compute(blocks, &problem))
            throw Error("wall registration: the photos do not determine the screens (rank-deficient); "
                        "take photos from more positions, each showing two screens or more");
    }

    // Plain (not robustified) reprojection errors for the report.
    std::vector<double> photoSum(cameraPoses.size(), 0.0), screenSum(screens.size(), 0.0);
    std::vector<int> photoCount(cameraPoses.size(), 0), screenCount(screens.size(), 0);
    std::map<int, std::pair<double, int>> tagSum;
    double totalSum = 0.0;
    for (const Observation& o : observations) {
        const detail::ScreenCornerCost cost(intrinsics, o.p_screen_px.x, o.p_screen_px.y, o.detected_px.x, o.detected_px.y);
        double r[2] = {0.0, 0.0};
        cost(cameraPoses[o.photo].data(), states[o.screen].pose.data(), states[o.screen].pitch_m.data(), r);
        const double squared = r[0] * r[0] + r[1] * r[1];
        photoSum[o.photo] += squared;
        ++photoCount[o.photo];
        screenSum[o.screen] += squared;
        ++screenCount[o.screen];
        tagSum[o.id].first += squared;
        ++tagSum[o.id].second;
        totalSum += squared;
    }
    result.rms_px = rmsOf(totalSum, static_cast<int>(observations.size()));
    if (!(result.rms_px <= settings.maxRms_px))
        throw Error("wall registration: the adjustment ends at " + std::to_string(result.rms_px) + " px RMS (at most " +
                    std::to_string(settings.maxRms_px) + " allowed): is camera.json this camera's, did a screen move?");

    for (std::size_t p = 0; p < photos.size(); ++p) {
        PhotoReport& report = result.photos[p];
        if (report.used) {
            const int used = usedPhotoIndex[p];
            report.rms_px = rmsOf(photoSum[used], photoCount[used]);
            report.T_wall_camera = inverseOfAngleAxisPose(cameraPoses[used]);
            ++result.imagesUsed;
        } else {
            ++result.imagesRejected;
        }
    }
    for (std::size_t s = 0; s < screens.size(); ++s) {
        const ScreenToCalibrate& given = screens[s];
        RegisteredScreen out;
        out.name = given.name;
        const ScreenState& state = states[s];
        out.measured = given.measured;
        if (given.measured) {
            out.pa_m = given.pa_m, out.pb_m = given.pb_m, out.pc_m = given.pc_m;
        } else {
            out.pa_m = wallPointOf(state, {0.0, given.height_px});
            out.pb_m = wallPointOf(state, {static_cast<double>(given.width_px), static_cast<double>(given.height_px)});
            out.pc_m = wallPointOf(state, {0.0, 0.0});
        }
        out.pitchX_m = state.pitch_m[0];
        out.pitchY_m = state.pitch_m[1];
        for (const std::vector<int>& seen : screensOfPhoto) out.photos += std::find(seen.begin(), seen.end(), s) != seen.end();
        out.corners = screenCount[s];
        out.rms_px = rmsOf(screenSum[s], screenCount[s]);
        result.screens.push_back(out);
    }
    for (const auto& [id, sum] : tagSum)
        result.tags.push_back({id, screens[tagsById.at(id).screen].name, sum.second, rmsOf(sum.first, sum.second)});
    return result;
}

}  // namespace cw::calibration
