#include <cw/tracking/CameraModel.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>

namespace cw::tracking {
namespace {

using Json = nlohmann::json;

constexpr std::array<const char*, 5> kDistortionNames{"k1", "k2", "p1", "p2", "k3"};

std::string where(const std::filesystem::path& path) { return path.string() + ": "; }
std::string where(std::string_view source) { return std::string(source) + ": "; }

// The checks shared by reading and writing, so that a file we write is always one we can read.
// Empty when `intrinsics` is valid, else what is wrong (without the file name).
std::string checkIntrinsics(const CameraIntrinsics& intrinsics) {
    if (intrinsics.width <= 0) return "\"width\" must be a positive integer";
    if (intrinsics.height <= 0) return "\"height\" must be a positive integer";
    if (!std::isfinite(intrinsics.fx) || intrinsics.fx <= 0.0) return "\"fx\" must be a positive finite number";
    if (!std::isfinite(intrinsics.fy) || intrinsics.fy <= 0.0) return "\"fy\" must be a positive finite number";
    if (!std::isfinite(intrinsics.cx)) return "\"cx\" must be a finite number";
    if (!std::isfinite(intrinsics.cy)) return "\"cy\" must be a finite number";
    for (std::size_t i = 0; i < intrinsics.distortion.size(); ++i)
        if (!std::isfinite(intrinsics.distortion[i]))
            return std::string("\"distortion\" ") + kDistortionNames[i] + " must be a finite number";
    return {};
}

bool readInteger(const Json& root, const char* key, int& value, std::string& problem) {
    const auto found = root.find(key);
    if (found == root.end()) {
        problem = std::string("\"") + key + "\" is missing";
        return false;
    }
    if (!found->is_number_integer()) {
        problem = std::string("\"") + key + "\" must be a positive integer";
        return false;
    }
    const auto wide = found->get<std::int64_t>();
    if (wide <= 0 || wide > 1'000'000) {
        problem = std::string("\"") + key + "\" must be a positive integer";
        return false;
    }
    value = static_cast<int>(wide);
    return true;
}

bool readNumber(const Json& root, const char* key, double& value, std::string& problem) {
    const auto found = root.find(key);
    if (found == root.end()) {
        problem = std::string("\"") + key + "\" is missing";
        return false;
    }
    // nlohmann::json refuses numbers that overflow a double while parsing, so a number here is
    // finite; ranges are checked by checkIntrinsics().
    if (!found->is_number()) {
        problem = std::string("\"") + key + "\" must be a number";
        return false;
    }
    value = found->get<double>();
    return true;
}

}  // namespace

std::optional<CameraIntrinsics> readCameraJson(const std::filesystem::path& path, std::string& error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = where(path) + "cannot open camera file";
        return std::nullopt;
    }
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parseCameraJson(text, path.string(), error);
}

std::optional<CameraIntrinsics> parseCameraJson(std::string_view text, std::string_view sourceName, std::string& error) {
    Json root;
    try {
        root = Json::parse(text);
    } catch (const Json::exception& failure) {
        error = where(sourceName) + "not valid JSON (" + failure.what() + ")";
        return std::nullopt;
    }
    if (!root.is_object()) {
        error = where(sourceName) + "expected a JSON object";
        return std::nullopt;
    }

    CameraIntrinsics intrinsics;
    std::string problem;
    if (!readInteger(root, "width", intrinsics.width, problem) || !readInteger(root, "height", intrinsics.height, problem) ||
        !readNumber(root, "fx", intrinsics.fx, problem) || !readNumber(root, "fy", intrinsics.fy, problem) ||
        !readNumber(root, "cx", intrinsics.cx, problem) || !readNumber(root, "cy", intrinsics.cy, problem)) {
        error = where(sourceName) + problem;
        return std::nullopt;
    }
    const auto distortion = root.find("distortion");
    if (distortion == root.end()) {
        error = where(sourceName) + "\"distortion\" is missing";
        return std::nullopt;
    }
    if (!distortion->is_array() || distortion->size() != intrinsics.distortion.size()) {
        error = where(sourceName) + "\"distortion\" must be an array of 5 numbers [k1, k2, p1, p2, k3]";
        return std::nullopt;
    }
    for (std::size_t i = 0; i < intrinsics.distortion.size(); ++i) {
        const Json& coefficient = (*distortion)[i];
        if (!coefficient.is_number()) {
            error = where(sourceName) + "\"distortion\" " + kDistortionNames[i] + " must be a number";
            return std::nullopt;
        }
        intrinsics.distortion[i] = coefficient.get<double>();
    }
    if (problem = checkIntrinsics(intrinsics); !problem.empty()) {
        error = where(sourceName) + problem;
        return std::nullopt;
    }
    return intrinsics;
}

bool writeCameraJson(const std::filesystem::path& path, const CameraIntrinsics& intrinsics, std::string& error,
                     const std::map<std::string, double, std::less<>>& extraNumbers) {
    if (const std::string problem = checkIntrinsics(intrinsics); !problem.empty()) {
        error = where(path) + "not written: " + problem;
        return false;
    }
    // nlohmann::ordered_json keeps the documented key order, which makes the file easy to read.
    nlohmann::ordered_json root;
    root["width"] = intrinsics.width;
    root["height"] = intrinsics.height;
    root["fx"] = intrinsics.fx;
    root["fy"] = intrinsics.fy;
    root["cx"] = intrinsics.cx;
    root["cy"] = intrinsics.cy;
    root["distortion"] = intrinsics.distortion;
    for (const auto& [key, value] : extraNumbers) {
        if (root.contains(key)) {
            error = where(path) + "not written: extra key \"" + key + "\" is a standard key";
            return false;
        }
        if (!std::isfinite(value)) {
            error = where(path) + "not written: extra key \"" + key + "\" must be a finite number";
            return false;
        }
        root[key] = value;
    }

    return reportErrorInto(error, [&] { writeFileAtomically(path, root.dump(2) + "\n"); });
}

std::optional<glm::dvec2> projectToPixel(const CameraIntrinsics& intrinsics, const glm::dvec3& p_camera) noexcept {
    if (!(p_camera.z > 0.0)) return std::nullopt;
    const double x = p_camera.x / p_camera.z;
    const double y = p_camera.y / p_camera.z;
    const auto& [k1, k2, p1, p2, k3] = intrinsics.distortion;
    // OpenCV's projectPoints model, so that poses solved with OpenCV reproject identically.
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    return glm::dvec2(intrinsics.fx * xd + intrinsics.cx, intrinsics.fy * yd + intrinsics.cy);
}

}  // namespace cw::tracking
