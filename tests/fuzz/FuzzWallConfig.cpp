// libFuzzer target for parseWallConfig(): any bytes give either a wall that keeps the promises of
// WallConfig.h (at least one screen, named uniquely, finite corners, viewports with area inside
// the window and apart, a finite default head, non-negative filter settings) or a cw::Error whose
// one-line message starts with the file name (anything else escaping is a bug).

#include <cw/core/Error.h>
#include <cw/render/WallConfig.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

constexpr std::string_view kSource = "fuzz-wall.json";

void requireFinite(const glm::dvec3& v) {
    for (int axis = 0; axis < 3; ++axis) require(std::isfinite(v[axis]));
}

void checkWall(const cw::render::WallConfig& wall) {
    require(!wall.screens.empty());
    require(wall.windowWidth_px > 0 && wall.windowHeight_px > 0);
    for (std::size_t i = 0; i < wall.screens.size(); ++i) {
        const cw::render::WallScreen& screen = wall.screens[i];
        require(!screen.screen.name.empty());
        requireFinite(screen.screen.pa_m);
        requireFinite(screen.screen.pb_m);
        requireFinite(screen.screen.pc_m);
        const cw::render::WindowRect& v = screen.viewport;
        require(v.x_px >= 0 && v.y_px >= 0 && v.width_px > 0 && v.height_px > 0);
        require(v.width_px <= wall.windowWidth_px - v.x_px && v.height_px <= wall.windowHeight_px - v.y_px);
        for (std::size_t j = 0; j < i; ++j) require(wall.screens[j].screen.name != screen.screen.name);
    }
    requireFinite(wall.defaultHead.position_wall_m);
    require(std::isfinite(wall.eyeSeparation_m) && wall.eyeSeparation_m >= 0.0);
    const cw::render::WallFiltering& f = wall.filtering;
    for (const double value : {f.positionMinCutoff_hz, f.positionBeta, f.orientationMinCutoff_hz, f.orientationBeta,
                               f.predict_ms, f.timeout_s, f.hold_s, f.ease_s, f.recover_s})
        require(std::isfinite(value) && value >= 0.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        checkWall(cw::render::parseWallConfig(text, kSource));
    } catch (const cw::Error& error) {
        requireOneLineError(error.what(), kSource);
    }
    return 0;
}
