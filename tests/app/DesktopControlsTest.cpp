// The desktop's mouse and keys as the viewer reads them: where the pointer names a landmark.

#include "DesktopControls.h"

#include <gtest/gtest.h>

#include <GLFW/glfw3.h>

namespace cw::app {
namespace {

TEST(DesktopControls, ThePointerFollowsTheCursorUnlessTheViewIsBeingTurned) {
    render::InputState input;
    EXPECT_FALSE(mapDesktopInput(input).pointer01) << "no cursor over the window yet";
    input.cursorInWindow01 = glm::dvec2(0.25, 0.75);
    const std::optional<glm::dvec2> pointer = mapDesktopInput(input).pointer01;
    ASSERT_TRUE(pointer);
    EXPECT_EQ(*pointer, glm::dvec2(0.25, 0.75));
    // Dragging turns the view: nothing is named under a moving pointer.
    input.mouseDown[GLFW_MOUSE_BUTTON_LEFT] = true;
    input.cursorDelta_px = glm::dvec2(10.0, 0.0);
    const DesktopInput turning = mapDesktopInput(input);
    EXPECT_FALSE(turning.pointer01);
    EXPECT_NE(turning.navigation.yawDelta_rad, 0.0);
}

TEST(DesktopControls, CTogglesComfortStereoAndTheKeyMapSaysSo) {
    render::InputState input;
    EXPECT_FALSE(mapDesktopInput(input).actions.toggleComfort);
    input.keysPressed.push_back(GLFW_KEY_C);
    EXPECT_TRUE(mapDesktopInput(input).actions.toggleComfort);
    EXPECT_NE(desktopKeyHelp().find("C                   stereo: comfort"), std::string::npos) << desktopKeyHelp();
}

}  // namespace
}  // namespace cw::app
