// libFuzzer target for parseCameraJson(): any bytes give either intrinsics that pass the checks of
// CameraModel.h (positive sizes and focal lengths, every value finite) or a cw::Error (the expected
// rejection) whose one-line message starts with the file name. Anything else thrown escapes, and
// libFuzzer reports it.

#include <cw/core/Error.h>
#include <cw/tracking/CameraModel.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

constexpr std::string_view kSource = "camera.json";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    cw::tracking::CameraIntrinsics camera;
    try {
        camera = cw::tracking::parseCameraJson(text, kSource);
    } catch (const cw::Error& error) {
        requireOneLineError(error.what(), kSource);
        return 0;
    }
    require(camera.width > 0 && camera.height > 0);
    require(std::isfinite(camera.fx) && camera.fx > 0.0 && std::isfinite(camera.fy) && camera.fy > 0.0);
    require(std::isfinite(camera.cx) && std::isfinite(camera.cy));
    for (const double coefficient : camera.distortion) require(std::isfinite(coefficient));
    return 0;
}
