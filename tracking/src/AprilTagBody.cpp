#include <cw/tracking/AprilTagBody.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include <cw/core/Error.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace cw::tracking {
namespace {

using Json = nlohmann::json;

constexpr int kLargestTag36h11Id = kTag36h11Count - 1;
// A previous pose farther than this from the new one is too old to choose between IPPE's
// solutions.
constexpr double kHintRadius_m = 0.05;

// --- OpenCV conversions ------------------------------------------------------------------------

cv::Matx33d cameraMatrix(const CameraIntrinsics& intrinsics) {
    return {intrinsics.fx, 0.0, intrinsics.cx, 0.0, intrinsics.fy, intrinsics.cy, 0.0, 0.0, 1.0};
}

cv::Mat distortionCoefficients(const CameraIntrinsics& intrinsics) {
    return cv::Mat(intrinsics.distortion, true).reshape(1, 1);
}

// Rotation vectors and quaternions share their axis-angle meaning, so no matrix (and no
// row/column-major question) is needed between OpenCV and glm.
glm::dquat quaternionFromRotationVector(const cv::Vec3d& rvec) {
    const double angle_rad = cv::norm(rvec);
    if (angle_rad < 1e-15) return {1.0, 0.0, 0.0, 0.0};
    return glm::angleAxis(angle_rad, glm::dvec3(rvec[0], rvec[1], rvec[2]) / angle_rad);
}

cv::Vec3d rotationVector(const glm::dquat& rotation) {
    const double angle_rad = glm::angle(rotation);
    const glm::dvec3 axis = glm::axis(rotation);
    return {axis.x * angle_rad, axis.y * angle_rad, axis.z * angle_rad};
}

RigidTransform transformFromOpenCv(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
    return {quaternionFromRotationVector(rvec), glm::dvec3(tvec[0], tvec[1], tvec[2])};
}

RigidTransform inverse(const RigidTransform& T_A_B) {
    const glm::dquat rotation_B_A = glm::conjugate(T_A_B.rotation);
    return {rotation_B_A, -(rotation_B_A * T_A_B.translation_m)};
}

RigidTransform compose(const RigidTransform& T_A_B, const RigidTransform& T_B_C) {
    return {glm::normalize(T_A_B.rotation * T_B_C.rotation), T_A_B.apply(T_B_C.translation_m)};
}

double rotationAngle_rad(const glm::dquat& a, const glm::dquat& b) {
    const double cosHalf = std::min(1.0, std::abs(glm::dot(a, b)));
    return 2.0 * std::acos(cosHalf);
}

// The tag's corners in its own frame, in the order AprilTagDetection::corners_px has them.
std::array<glm::dvec3, 4> tagCorners_tag(double size_m) {
    const double half = 0.5 * size_m;
    return {glm::dvec3(-half, half, 0.0), glm::dvec3(half, half, 0.0), glm::dvec3(half, -half, 0.0),
            glm::dvec3(-half, -half, 0.0)};
}

// --- body files --------------------------------------------------------------------------------

// Each throws cw::Error "WHERE: what", `where` naming the file and the entry ("body.json: tags[2]").

/// The array `key` of `size` finite numbers into `values`; left alone when `key` is absent.
void readVector(const Json& entry, const char* key, std::size_t size, std::vector<double>& values,
                const std::string& where) {
    const auto found = entry.find(key);
    if (found == entry.end()) return;
    if (!found->is_array() || found->size() != size ||
        !std::all_of(found->begin(), found->end(), [](const Json& v) { return v.is_number(); }))
        throw Error(where, std::string("\"") + key + "\" must be an array of " + std::to_string(size) + " numbers");
    values = found->get<std::vector<double>>();
    if (!std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); }))
        throw Error(where, std::string("\"") + key + "\" must be finite");
}

AprilTagOnBody readBodyTag(const Json& entry, double defaultSize_m, const std::string& where) {
    if (!entry.is_object()) throw Error(where, "must be an object");
    AprilTagOnBody tag;
    const auto id = entry.find("id");
    if (id == entry.end()) throw Error(where, "\"id\" is missing");
    if (!id->is_number_integer() || id->get<std::int64_t>() < 0 || id->get<std::int64_t>() > kLargestTag36h11Id)
        throw Error(where, "\"id\" must be a tag36h11 id 0.." + std::to_string(kLargestTag36h11Id));
    tag.id = id->get<int>();
    tag.size_m = defaultSize_m;
    if (const auto size = entry.find("size_m"); size != entry.end()) {
        tag.size_m = size->is_number() ? size->get<double>() : 0.0;
        if (!std::isfinite(tag.size_m) || tag.size_m <= 0.0)
            throw Error(where, "\"size_m\" must be a positive number of metres");
    } else if (defaultSize_m <= 0.0) {
        throw Error(where, "\"size_m\" is missing (and no tag_size given)");
    }
    std::vector<double> position{0.0, 0.0, 0.0}, orientation{1.0, 0.0, 0.0, 0.0};
    readVector(entry, "position_m", 3, position, where);
    readVector(entry, "orientation_wxyz", 4, orientation, where);
    const glm::dquat rotation(orientation[0], orientation[1], orientation[2], orientation[3]);
    if (glm::length(rotation) < 1e-6) throw Error(where, "\"orientation_wxyz\" must be a non-zero quaternion");
    tag.T_body_tag = {glm::normalize(rotation), glm::dvec3(position[0], position[1], position[2])};
    return tag;
}

}  // namespace

const AprilTagOnBody* AprilTagBody::find(int id) const noexcept {
    const auto found = std::find_if(tags.begin(), tags.end(), [id](const AprilTagOnBody& tag) { return tag.id == id; });
    return found == tags.end() ? nullptr : &*found;
}

AprilTagBody singleTagBody(int id, double size_m) { return AprilTagBody{{AprilTagOnBody{id, size_m, {}}}}; }

AprilTagBody aprilGridBody(int rows, int cols, double tagSize_m, double spacingRatio) {
    const double pitch_m = tagSize_m * (1.0 + spacingRatio);
    AprilTagBody grid;
    for (int id = 0; id < rows * cols; ++id)
        grid.tags.push_back({id, tagSize_m,
                             {glm::dquat(0.0, 1.0, 0.0, 0.0),  // half a turn about x
                              glm::dvec3((id % cols) * pitch_m + tagSize_m / 2, (id / cols) * pitch_m + tagSize_m / 2, 0.0)}});
    return grid;
}

AprilTagBody readAprilTagBodyJson(const std::filesystem::path& path, double defaultSize_m) {
    const std::string file = path.string();
    std::ifstream in(path);
    if (!in) throw Error(file, "cannot open body file");
    Json root;
    try {
        root = Json::parse(in);
    } catch (const Json::exception& failure) {
        throw Error(file, std::string("not valid JSON (") + failure.what() + ")");
    }
    const auto tags = root.is_object() ? root.find("tags") : root.end();
    if (!root.is_object() || tags == root.end() || !tags->is_array() || tags->empty())
        throw Error(file, "expected {\"tags\": [ ... ]} with at least one tag");
    AprilTagBody body;
    for (std::size_t i = 0; i < tags->size(); ++i) {
        const std::string where = file + ": tags[" + std::to_string(i) + "]";
        const AprilTagOnBody tag = readBodyTag((*tags)[i], defaultSize_m, where);
        if (body.find(tag.id)) throw Error(where, "id " + std::to_string(tag.id) + " is listed twice");
        body.tags.push_back(tag);
    }
    return body;
}

std::optional<AprilTagBodyPose> estimateBodyPose(std::span<const AprilTagDetection> detections,
                                                 const CameraIntrinsics& intrinsics, const AprilTagBody& body,
                                                 const std::optional<RigidTransform>& hint_T_camera_body) {
    // Of an id seen twice (a reflection, a false decode) the more confident one is used.
    std::map<int, const AprilTagDetection*> seen;
    for (const AprilTagDetection& detection : detections) {
        if (!body.find(detection.id)) continue;
        auto [slot, inserted] = seen.try_emplace(detection.id, &detection);
        if (!inserted && detection.decisionMargin > slot->second->decisionMargin) slot->second = &detection;
    }
    if (seen.empty()) return std::nullopt;

    std::vector<cv::Point3d> points_body;
    std::vector<cv::Point2d> points_px;
    for (const auto& [id, detection] : seen) {
        const AprilTagOnBody& tag = *body.find(id);
        const auto corners_tag = tagCorners_tag(tag.size_m);
        for (std::size_t corner = 0; corner < 4; ++corner) {
            const glm::dvec3 p_body = tag.T_body_tag.apply(corners_tag[corner]);
            points_body.emplace_back(p_body.x, p_body.y, p_body.z);
            points_px.emplace_back(detection->corners_px[corner].x, detection->corners_px[corner].y);
        }
    }

    try {
        const cv::Matx33d K = cameraMatrix(intrinsics);
        const cv::Mat distortion = distortionCoefficients(intrinsics);
        // Undistorted to ideal pixels (P = K) rather than normalised coordinates keeps the solvers'
        // pixel-scaled tolerances meaningful. More iterations than the default 5 matter at the
        // image edges of wide lenses.
        std::vector<cv::Point2d> undistorted_px;
        cv::undistortPoints(points_px, undistorted_px, K, distortion, cv::noArray(), K,
                            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-10));

        RigidTransform T_camera_body;
        if (seen.size() == 1) {
            const AprilTagOnBody& tag = *body.find(seen.begin()->first);
            std::vector<cv::Point3d> corners_tag;
            for (const glm::dvec3& corner : tagCorners_tag(tag.size_m)) corners_tag.emplace_back(corner.x, corner.y, corner.z);
            std::vector<cv::Vec3d> rvecs, tvecs;
            std::vector<double> errors_px;
            const int solutions = cv::solvePnPGeneric(corners_tag, undistorted_px, K, cv::noArray(), rvecs, tvecs, false,
                                                      cv::SOLVEPNP_IPPE_SQUARE, cv::noArray(), cv::noArray(), errors_px);
            if (solutions < 1) return std::nullopt;
            std::size_t chosen = 0;
            // A tag seen nearly face-on leaves IPPE two mirror solutions whose errors differ by
            // less than the corner noise; then the one nearer the previous pose wins, provided
            // that pose is from about here (the head moves centimetres per frame, not decimetres).
            const bool ambiguous = solutions == 2 && errors_px.size() == 2 && errors_px[1] < 1.5 * errors_px[0] + 0.1;
            if (ambiguous && hint_T_camera_body) {
                const RigidTransform hint_T_camera_tag = compose(*hint_T_camera_body, tag.T_body_tag);
                const glm::dvec3 t0(tvecs[0][0], tvecs[0][1], tvecs[0][2]);
                if (glm::length(t0 - hint_T_camera_tag.translation_m) < kHintRadius_m &&
                    rotationAngle_rad(quaternionFromRotationVector(rvecs[1]), hint_T_camera_tag.rotation) <
                        rotationAngle_rad(quaternionFromRotationVector(rvecs[0]), hint_T_camera_tag.rotation))
                    chosen = 1;
            }
            T_camera_body = compose(transformFromOpenCv(rvecs[chosen], tvecs[chosen]), inverse(tag.T_body_tag));
        } else {
            cv::Vec3d rvec, tvec;
            if (!cv::solvePnP(points_body, undistorted_px, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_SQPNP))
                return std::nullopt;
            cv::solvePnPRefineLM(points_body, undistorted_px, K, cv::noArray(), rvec, tvec);
            T_camera_body = transformFromOpenCv(rvec, tvec);
        }
        if (!std::isfinite(T_camera_body.translation_m.x + T_camera_body.translation_m.y + T_camera_body.translation_m.z))
            return std::nullopt;

        // The error is measured where the detector measured: in distorted pixels.
        const cv::Vec3d rvec = rotationVector(T_camera_body.rotation);
        const cv::Vec3d tvec(T_camera_body.translation_m.x, T_camera_body.translation_m.y, T_camera_body.translation_m.z);
        std::vector<cv::Point2d> reprojected_px;
        cv::projectPoints(points_body, rvec, tvec, K, distortion, reprojected_px);
        double squared_px2 = 0.0;
        for (std::size_t i = 0; i < points_px.size(); ++i) {
            const cv::Point2d d = reprojected_px[i] - points_px[i];
            squared_px2 += d.dot(d);
        }
        return AprilTagBodyPose{T_camera_body, std::sqrt(squared_px2 / static_cast<double>(points_px.size())),
                                static_cast<int>(seen.size())};
    } catch (const cv::Exception&) {
        return std::nullopt;
    }
}

}  // namespace cw::tracking
