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

// Each throws cw::Error "SOURCE: \"KEY\" ..." for a missing or mistyped key.
int readInteger(const Json& root, const char* key, std::string_view sourceName) {
    const auto found = root.find(key);
    if (found == root.end()) throw Error(sourceName, std::string("\"") + key + "\" is missing");
    const bool positive = found->is_number_integer() && found->get<std::int64_t>() > 0 &&
                          found->get<std::int64_t>() <= 1'000'000;
    if (!positive) throw Error(sourceName, std::string("\"") + key + "\" must be a positive integer");
    return static_cast<int>(found->get<std::int64_t>());
}

double readNumber(const Json& root, const char* key, std::string_view sourceName) {
    const auto found = root.find(key);
    if (found == root.end()) throw Error(sourceName, std::string("\"") + key + "\" is missing");
    // nlohmann::json refuses numbers that overflow a double while parsing, so a number here is
    // finite; ranges are checked by checkIntrinsics().
    if (!found->is_number()) throw Error(sourceName, std::string("\"") + key + "\" must be a number");
    return found->get<double>();
}

}  // namespace

CameraIntrinsics readCameraJson(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string(), "cannot open camera file");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parseCameraJson(text, path.string());
}

CameraIntrinsics parseCameraJson(std::string_view text, std::string_view sourceName) {
    Json root;
    try {
        root = Json::parse(text);
    } catch (const Json::exception& failure) {
        throw Error(sourceName, std::string("not valid JSON (") + failure.what() + ")");
    }
    if (!root.is_object()) throw Error(sourceName, "expected a JSON object");

    CameraIntrinsics intrinsics;
    intrinsics.width = readInteger(root, "width", sourceName);
    intrinsics.height = readInteger(root, "height", sourceName);
    intrinsics.fx = readNumber(root, "fx", sourceName);
    intrinsics.fy = readNumber(root, "fy", sourceName);
    intrinsics.cx = readNumber(root, "cx", sourceName);
    intrinsics.cy = readNumber(root, "cy", sourceName);
    const auto distortion = root.find("distortion");
    if (distortion == root.end()) throw Error(sourceName, "\"distortion\" is missing");
    if (!distortion->is_array() || distortion->size() != intrinsics.distortion.size())
        throw Error(sourceName, "\"distortion\" must be an array of 5 numbers [k1, k2, p1, p2, k3]");
    for (std::size_t i = 0; i < intrinsics.distortion.size(); ++i) {
        const Json& coefficient = (*distortion)[i];
        if (!coefficient.is_number())
            throw Error(sourceName, std::string("\"distortion\" ") + kDistortionNames[i] + " must be a number");
        intrinsics.distortion[i] = coefficient.get<double>();
    }
    if (const std::string problem = checkIntrinsics(intrinsics); !problem.empty()) throw Error(sourceName, problem);
    return intrinsics;
}

void writeCameraJson(const std::filesystem::path& path, const CameraIntrinsics& intrinsics,
                     const std::map<std::string, double, std::less<>>& extraNumbers) {
    const std::string where = path.string();
    if (const std::string problem = checkIntrinsics(intrinsics); !problem.empty())
        throw Error(where, "not written: " + problem);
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
        if (root.contains(key)) throw Error(where, "not written: extra key \"" + key + "\" is a standard key");
        if (!std::isfinite(value)) throw Error(where, "not written: extra key \"" + key + "\" must be a finite number");
        root[key] = value;
    }
    writeFileAtomically(path, root.dump(2) + "\n");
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

glm::dvec2 undistortedRay(const CameraIntrinsics& intrinsics, const glm::dvec2& p_px, int iterations) noexcept {
    const auto& [k1, k2, p1, p2, k3] = intrinsics.distortion;
    const double xd = (p_px.x - intrinsics.cx) / intrinsics.fx;
    const double yd = (p_px.y - intrinsics.cy) / intrinsics.fy;
    double x = xd, y = yd;
    for (int i = 0; i < iterations; ++i) {
        const double r2 = x * x + y * y;
        const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
        x = (xd - (2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x))) / radial;
        y = (yd - (p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y)) / radial;
    }
    return {x, y};
}

}  // namespace cw::tracking
