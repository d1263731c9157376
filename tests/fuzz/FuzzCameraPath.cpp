// libFuzzer target for parseCameraPath(): any bytes give either a path whose poses are finite
// with yaw in [-pi, pi] and pitch within kMaxPitch_rad wherever it is sampled, or a cw::Error
// whose one-line message starts with the file name (anything else escaping is a bug).

#include <cw/core/Error.h>
#include <cw/render/CameraPath.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <string_view>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

constexpr std::string_view kSource = "flight.json";

void checkPose(const cw::render::CameraPose& pose) {
    for (int axis = 0; axis < 3; ++axis) require(std::isfinite(pose.position_city_m[axis]));
    require(std::abs(pose.yaw_rad) <= std::numbers::pi);
    require(std::abs(pose.pitch_rad) <= cw::render::kMaxPitch_rad);
}

void checkPath(const cw::render::CameraPath& path) {
    const auto& keys = path.keys();
    require(!keys.empty());
    for (std::size_t i = 0; i < keys.size(); ++i) {
        checkPose(path.at(keys[i].t_s));
        if (i + 1 < keys.size()) checkPose(path.at(keys[i].t_s + 0.5 * (keys[i + 1].t_s - keys[i].t_s)));
    }
    checkPose(path.at(path.startTime_s() - 1.0));
    checkPose(path.at(path.endTime_s() + 1.0));
    require(!(path.duration_s() < 0.0));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        checkPath(cw::render::parseCameraPath(text, kSource));
    } catch (const cw::Error& error) {
        requireOneLineError(error.what(), kSource);
    }
    return 0;
}
