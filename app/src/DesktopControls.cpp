#include "DesktopControls.h"

#include <GLFW/glfw3.h>

namespace cw::app {
namespace {

double axis(const render::InputState& input, int positive, int positiveAlt, int negative, int negativeAlt) {
    double value = 0.0;
    if (input.down(positive) || input.down(positiveAlt)) value += 1.0;
    if (input.down(negative) || input.down(negativeAlt)) value -= 1.0;
    return value;
}

}  // namespace

DesktopInput mapDesktopInput(const render::InputState& input) {
    DesktopInput out;
    if (!input.mouseDown[GLFW_MOUSE_BUTTON_LEFT]) out.pointer01 = input.cursorInWindow01;
    render::NavigationInput& nav = out.navigation;
    nav.forward = axis(input, GLFW_KEY_W, GLFW_KEY_UP, GLFW_KEY_S, GLFW_KEY_DOWN);
    nav.right = axis(input, GLFW_KEY_D, GLFW_KEY_RIGHT, GLFW_KEY_A, GLFW_KEY_LEFT);
    nav.up = axis(input, GLFW_KEY_E, GLFW_KEY_PAGE_UP, GLFW_KEY_Q, GLFW_KEY_PAGE_DOWN);
    nav.boost = input.down(GLFW_KEY_LEFT_SHIFT) || input.down(GLFW_KEY_RIGHT_SHIFT);
    if (input.mouseDown[GLFW_MOUSE_BUTTON_LEFT]) {
        nav.yawDelta_rad = input.cursorDelta_px.x * kMouseLook_radPerPx;
        nav.pitchDelta_rad = -input.cursorDelta_px.y * kMouseLook_radPerPx;
    }
    nav.yawRate_radps = axis(input, GLFW_KEY_L, GLFW_KEY_L, GLFW_KEY_J, GLFW_KEY_J) * 0.8;
    nav.pitchRate_radps = axis(input, GLFW_KEY_I, GLFW_KEY_I, GLFW_KEY_K, GLFW_KEY_K) * 0.6;
    nav.zoomInSteps = input.scroll;

    ViewerActions& actions = out.actions;
    for (const int key : input.keysPressed) {
        if (key == GLFW_KEY_ESCAPE) actions.quit = true;
        else if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9) actions.showLoa = static_cast<std::uint32_t>(key - GLFW_KEY_0);
        else if (key == GLFW_KEY_0) actions.autoLoa = true;
        else if (key == GLFW_KEY_F) actions.mode = render::NavigationMode::Fly;
        else if (key == GLFW_KEY_G) actions.mode = render::NavigationMode::Giant;
        else if (key == GLFW_KEY_V) actions.mode = render::NavigationMode::Walk;
        else if (key == GLFW_KEY_HOME) actions.resetCamera = true;
        else if (key == GLFW_KEY_C) actions.toggleComfort = true;
    }
    return out;
}

std::string desktopKeyHelp() {
    return "W/S or Up/Down      forward / back\n"
           "A/D or Left/Right   strafe left / right\n"
           "E/Q or PgUp/PgDn    up / down (giant mode: grow / shrink)\n"
           "left mouse drag     look around; J/L and I/K turn and tilt\n"
           "mouse wheel         giant mode: zoom the table-top city\n"
           "Shift               faster (walk: jog)\n"
           "F / V / G           fly / walk / giant mode\n"
           "1..9                show that level of abstraction; 0: choose it from the height again\n"
           "C                   stereo: comfort (depth kept within the disparity budget) / physical eyes\n"
           "Home                back to the start view\n"
           "Esc                 quit\n";
}

}  // namespace cw::app
