#pragma once
/// \file
/// Camera paths: timed camera poses (flythroughs, benchmarks, recorded videos), interpolated in time.
///
/// File format (JSON, UTF-8), city frame (x east, y north, z up, metres), times in seconds:
///
///     {
///       "keys": [
///         {"t": 0.0, "position": [0.0, -800.0, 300.0], "yaw_deg": 0.0, "pitch_deg": -20.0},
///         {"t": 8.0, "position": [400.0, 0.0, 120.0], "yaw_deg": 90.0, "pitch_deg": -10.0}
///       ]
///     }
///
///  - "keys": a non-empty array, strictly increasing "t", each at least 1 us after the one before
///    (any start, need not be 0); positions within 1e9 m of the origin on each axis.
///  - every key needs all four fields: "t" (s), "position" (an array of three numbers, metres),
///    "yaw_deg" and "pitch_deg" (degrees, the conventions of Navigation.h: yaw 0 north, +90 east;
///    pitch positive up). Pitch is clamped to [-89, 89] degrees; yaw may be any value.
///  - other fields (at the top or in a key, e.g. "comment") are ignored.
///
/// Interpolation: position, yaw and pitch each follow a cubic Hermite spline in time whose
/// tangent at an inner key is the Catmull-Rom one, (v[i+1] - v[i-1]) / (t[i+1] - t[i-1]), and at
/// the first and last key the one-sided difference. So the path passes exactly through every key,
/// its velocity is continuous (C1), a two-key path is linear and keys at a constant velocity give
/// constant velocity. Yaw is unwrapped key to key along the shorter way round (350 -> 10 degrees
/// passes through 0, not 180). Before the first and after the last key the pose is clamped.
///
///     const CameraPath path = loadCameraPath("flight.json");  // throws cw::Error naming the file
///     navigator.setPose(path.at(path.startTime_s() + elapsed_s));

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include <cw/render/Navigation.h>

namespace cw::render {

/// One key of a camera path: the pose at time t_s (seconds on the path's own clock).
struct CameraKey {
    double t_s = 0.0;
    CameraPose pose;  ///< yaw_rad, pitch_rad in radians here (degrees only in the file)
};

/// A validated, immutable camera path; see the file comment for the interpolation. Copyable plain
/// value, safe to share between threads for reading.
class CameraPath {
public:
    /// A path through `keys`; throws cw::Error with a one-line message naming the key index and the
    /// field when there are no keys, a value is not finite, a position is more than 1e9 m out or t
    /// does not increase by at least 1 us. Pitches are clamped to kMaxPitch_rad.
    static CameraPath create(std::vector<CameraKey> keys);

    /// The interpolated pose at t_s (the path's clock, seconds), clamped to the first / last key
    /// outside [startTime_s(), endTime_s()]. yaw_rad in (-pi, pi], pitch_rad in [-kMaxPitch_rad,
    /// kMaxPitch_rad]. A non-finite t_s gives the first key.
    CameraPose at(double t_s) const noexcept;

    double startTime_s() const noexcept { return m_keys.front().t_s; }
    double endTime_s() const noexcept { return m_keys.back().t_s; }
    /// endTime_s() - startTime_s(); 0 for a single key.
    double duration_s() const noexcept { return endTime_s() - startTime_s(); }

    /// The keys, in time order (pitch clamped, yaw wrapped to (-pi, pi]).
    std::span<const CameraKey> keys() const noexcept { return m_keys; }

private:
    CameraPath() = default;

    std::vector<CameraKey> m_keys;
    // Per key: position, unwrapped yaw and pitch, and their Hermite tangents (per second).
    std::vector<glm::dvec3> m_positionTangent_mps;
    std::vector<double> m_unwrappedYaw_rad;
    std::vector<double> m_yawTangent_radps;
    std::vector<double> m_pitchTangent_radps;
};

/// Reads a camera path file (format in the file comment). Throws cw::Error with a one-line message
/// that starts with the file name and names the key index and field where there is one (cannot
/// open, not JSON, no "keys" array, missing or wrongly typed field, non-finite value, t not
/// increasing).
CameraPath loadCameraPath(const std::filesystem::path& file);

/// The same, for the file's contents `text` already in memory; `sourceName` (a path or "<stdin>")
/// starts every message.
CameraPath parseCameraPath(std::string_view text, std::string_view sourceName);

}  // namespace cw::render
