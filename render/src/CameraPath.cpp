#include <cw/render/CameraPath.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <span>
#include <sstream>

#include <nlohmann/json.hpp>

#include <cw/core/Angles.h>
#include <cw/core/Error.h>

namespace cw::render {

namespace {

// Bounds that keep every difference and Hermite tangent finite (a step of 2e9 m in 1 us is 2e15
// m/s): far past any city, and 1 us is below any frame time.
constexpr double kMaxCoordinate_m = 1e9;
constexpr double kMinKeyStep_s = 1e-6;

bool isFinite(const glm::dvec3& v) noexcept { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string keyLabel(std::size_t index) { return "keys[" + std::to_string(index) + "]"; }

// Hermite tangents for values v at times t: Catmull-Rom inside, one-sided at the ends.
template <typename T>
std::vector<T> hermiteTangents(const std::vector<double>& t_s, const std::vector<T>& v) {
    const std::size_t n = v.size();
    std::vector<T> tangents(n, T(0.0));
    if (n < 2) return tangents;
    tangents.front() = (v[1] - v[0]) / (t_s[1] - t_s[0]);
    tangents.back() = (v[n - 1] - v[n - 2]) / (t_s[n - 1] - t_s[n - 2]);
    for (std::size_t i = 1; i + 1 < n; ++i) tangents[i] = (v[i + 1] - v[i - 1]) / (t_s[i + 1] - t_s[i - 1]);
    return tangents;
}

template <typename T>
T hermite(const T& p0, const T& m0, const T& p1, const T& m1, double h_s, double s) noexcept {
    const double s2 = s * s;
    const double s3 = s2 * s;
    const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    const double h10 = s3 - 2.0 * s2 + s;
    const double h01 = -2.0 * s3 + 3.0 * s2;
    const double h11 = s3 - s2;
    return h00 * p0 + (h10 * h_s) * m0 + h01 * p1 + (h11 * h_s) * m1;
}

// A finite number field of a key object; throws cw::Error "source: keys[i]: ..." if there is none.
double numberField(const nlohmann::json& key, const char* name, std::string_view source, const std::string& label) {
    const auto it = key.find(name);
    if (it == key.end()) throw Error(source, label + ": missing \"" + name + "\"");
    if (!it->is_number()) throw Error(source, label + ": \"" + name + "\" is not a number");
    const double value = it->get<double>();
    if (!std::isfinite(value)) throw Error(source, label + ": \"" + name + "\" is not finite");
    return value;
}

// What CameraPath::create() requires of its keys; throws cw::Error naming `source` (may be empty),
// the key index and the field otherwise.
void checkKeys(std::span<const CameraKey> keys, std::string_view source) {
    if (keys.empty()) throw Error(source, "camera path has no keys");
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const CameraKey& key = keys[i];
        const char* field = !std::isfinite(key.t_s)                 ? "t"
                            : !isFinite(key.pose.position_city_m) ? "position"
                            : !std::isfinite(key.pose.yaw_rad)    ? "yaw"
                            : !std::isfinite(key.pose.pitch_rad)  ? "pitch"
                                                                  : nullptr;
        if (field) throw Error(source, keyLabel(i) + ": " + field + " is not finite");
        const glm::dvec3& p = key.pose.position_city_m;
        if (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) > kMaxCoordinate_m) {
            throw Error(source, keyLabel(i) + ": position is farther than 1e9 m from the city origin");
        }
        if (i > 0 && !(key.t_s - keys[i - 1].t_s >= kMinKeyStep_s)) {
            char buffer[160];
            std::snprintf(buffer, sizeof buffer, ": t = %.9g s is not after %s's t = %.9g s (t must increase by 1 us or more)",
                          key.t_s, keyLabel(i - 1).c_str(), keys[i - 1].t_s);
            throw Error(source, keyLabel(i) + buffer);
        }
    }
}

}  // namespace

CameraPath CameraPath::create(std::vector<CameraKey> keys) {
    checkKeys(keys, {});
    CameraPath path;
    const std::size_t n = keys.size();
    std::vector<double> t_s(n);
    std::vector<glm::dvec3> position_m(n);
    std::vector<double> pitch_rad(n);
    path.m_unwrappedYaw_rad.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        CameraKey& key = keys[i];
        key.pose.pitch_rad = std::clamp(key.pose.pitch_rad, -kMaxPitch_rad, kMaxPitch_rad);
        key.pose.yaw_rad = wrapAngle_rad(key.pose.yaw_rad);
        t_s[i] = key.t_s;
        position_m[i] = key.pose.position_city_m;
        pitch_rad[i] = key.pose.pitch_rad;
        // Each key's yaw taken the shorter way round from the previous one, so the spline never
        // turns the long way (350 -> 10 degrees through 0).
        path.m_unwrappedYaw_rad[i] = i == 0 ? key.pose.yaw_rad
                                            : path.m_unwrappedYaw_rad[i - 1] +
                                                  wrapAngle_rad(key.pose.yaw_rad - path.m_unwrappedYaw_rad[i - 1]);
    }
    path.m_positionTangent_mps = hermiteTangents(t_s, position_m);
    path.m_yawTangent_radps = hermiteTangents(t_s, path.m_unwrappedYaw_rad);
    path.m_pitchTangent_radps = hermiteTangents(t_s, pitch_rad);
    path.m_keys = std::move(keys);
    return path;
}

CameraPose CameraPath::at(double t_s) const noexcept {
    if (!std::isfinite(t_s) || t_s <= m_keys.front().t_s) return m_keys.front().pose;
    if (t_s >= m_keys.back().t_s) return m_keys.back().pose;
    // The segment [i, i + 1] with t[i] <= t_s < t[i + 1]; at a key's own time s = 0 returns it exactly.
    const auto next = std::upper_bound(m_keys.begin(), m_keys.end(), t_s,
                                       [](double t, const CameraKey& key) { return t < key.t_s; });
    const std::size_t i = static_cast<std::size_t>(next - m_keys.begin()) - 1;
    const CameraKey& k0 = m_keys[i];
    const CameraKey& k1 = m_keys[i + 1];
    const double h_s = k1.t_s - k0.t_s;
    const double s = (t_s - k0.t_s) / h_s;
    CameraPose pose;
    pose.position_city_m = hermite(k0.pose.position_city_m, m_positionTangent_mps[i], k1.pose.position_city_m,
                                   m_positionTangent_mps[i + 1], h_s, s);
    pose.yaw_rad = wrapAngle_rad(hermite(m_unwrappedYaw_rad[i], m_yawTangent_radps[i], m_unwrappedYaw_rad[i + 1],
                                     m_yawTangent_radps[i + 1], h_s, s));
    pose.pitch_rad = std::clamp(hermite(k0.pose.pitch_rad, m_pitchTangent_radps[i], k1.pose.pitch_rad,
                                        m_pitchTangent_radps[i + 1], h_s, s),
                                -kMaxPitch_rad, kMaxPitch_rad);
    return pose;
}

CameraPath loadCameraPath(const std::filesystem::path& file) {
    std::ifstream stream(file, std::ios::binary);
    if (!stream) throw Error(file.string(), "cannot open camera path file");
    std::ostringstream text;
    text << stream.rdbuf();
    return parseCameraPath(text.str(), file.string());
}

CameraPath parseCameraPath(std::string_view text, std::string_view sourceName) {
    nlohmann::json document;
    try {
        document = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        // e.what() is one line: "[json.exception.parse_error.101] parse error at line 3, column 5: ...".
        throw Error(sourceName, std::string("not valid JSON: ") + e.what());
    }
    if (!document.is_object()) throw Error(sourceName, "expected a JSON object with a \"keys\" array");
    const auto keysIt = document.find("keys");
    if (keysIt == document.end() || !keysIt->is_array()) throw Error(sourceName, "missing \"keys\" array");
    if (keysIt->empty()) throw Error(sourceName, "\"keys\" is empty");

    std::vector<CameraKey> keys;
    keys.reserve(keysIt->size());
    for (std::size_t i = 0; i < keysIt->size(); ++i) {
        const nlohmann::json& entry = (*keysIt)[i];
        const std::string label = keyLabel(i);
        if (!entry.is_object()) throw Error(sourceName, label + " is not an object");
        CameraKey key;
        key.t_s = numberField(entry, "t", sourceName, label);
        const auto positionIt = entry.find("position");
        if (positionIt == entry.end()) throw Error(sourceName, label + ": missing \"position\"");
        if (!positionIt->is_array() || positionIt->size() != 3 ||
            !std::all_of(positionIt->begin(), positionIt->end(), [](const nlohmann::json& v) { return v.is_number(); })) {
            throw Error(sourceName, label + ": \"position\" is not an array of three numbers [x, y, z]");
        }
        key.pose.position_city_m = {(*positionIt)[0].get<double>(), (*positionIt)[1].get<double>(),
                                    (*positionIt)[2].get<double>()};
        if (!isFinite(key.pose.position_city_m)) throw Error(sourceName, label + ": \"position\" is not finite");
        key.pose.yaw_rad = numberField(entry, "yaw_deg", sourceName, label) * kDegToRad;
        key.pose.pitch_rad = numberField(entry, "pitch_deg", sourceName, label) * kDegToRad;
        keys.push_back(key);
    }
    checkKeys(keys, sourceName);  // so that a rejected key is named with the file
    return CameraPath::create(std::move(keys));
}

}  // namespace cw::render
