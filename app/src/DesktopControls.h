#pragma once
// Keyboard and mouse of the desktop viewer, mapped to device-neutral navigation input and to
// viewer actions. The key map is printed by `citywall view --help-keys` and kept in one table.

#include <cstdint>
#include <optional>
#include <string>

#include <cw/render/GlWindow.h>
#include <cw/render/Navigation.h>

namespace cw::app {

struct ViewerActions {
    bool quit = false;
    std::optional<std::uint32_t> showLoa;  ///< a number key
    bool autoLoa = false;                  ///< 0: LOA from the camera height again
    std::optional<render::NavigationMode> mode;
    bool resetCamera = false;
    bool toggleComfort = false;  ///< comfort stereo on / off (the physical eyes)
};

struct DesktopInput {
    render::NavigationInput navigation;
    ViewerActions actions;
    /// The cursor over the window (0..1 from its lower-left corner) while no button turns the view:
    /// the legend names the dynamic landmark under it.
    std::optional<glm::dvec2> pointer01;
};

/// Mouse look radians per pixel of cursor motion while the left button is held.
inline constexpr double kMouseLook_radPerPx = 0.003;

DesktopInput mapDesktopInput(const render::InputState& input);

/// The key map, one line per binding, for --help-keys and the README.
std::string desktopKeyHelp();

}  // namespace cw::app
