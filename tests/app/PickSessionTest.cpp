// `texture pick`'s input handling without a window (PickSession.h): events in, corners, view
// and outcome out.
#include "PickSession.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

namespace {

using cw::app::PickOutcome;
using cw::app::PickSession;
using cw::render::InputEvent;
using cw::textures::Quad_px;

const Quad_px kQuad{glm::dvec2(100, 100), glm::dvec2(300, 100), glm::dvec2(300, 250), glm::dvec2(100, 250)};

InputEvent at(InputEvent::Kind kind, glm::dvec2 cursor_px, int code = GLFW_MOUSE_BUTTON_LEFT) { return {kind, code, cursor_px, 0.0}; }
InputEvent keyEvent(int code) { return {InputEvent::Kind::KeyPress, code, {0.0, 0.0}, 0.0}; }

// A 400 x 300 photo in an 800 x 600 window: scale 2, the photo's outer edge on the window's.
PickSession session(PickSession::Proposer propose = {}) { return PickSession({400, 300}, kQuad, {800, 600}, std::move(propose)); }

TEST(PickSession, FitsThePhotosOuterEdgeIntoTheWindow) {
    const cw::app::PhotoViewTransform view = cw::app::fitPhoto({400, 300}, {1000, 600});
    EXPECT_DOUBLE_EQ(view.scale, 2.0);
    EXPECT_DOUBLE_EQ(view.screenOf({-0.5, -0.5}).x, 100.0);  // centred: 100 px either side
    EXPECT_DOUBLE_EQ(view.screenOf({-0.5, -0.5}).y, 0.0);
    EXPECT_DOUBLE_EQ(view.screenOf({399.5, 299.5}).x, 900.0);
}

TEST(PickSession, DragsTheGrabbedCornerWithoutAJump) {
    PickSession pick = session();
    const glm::dvec2 handle = pick.view().screenOf(kQuad[1]);
    pick.handle(at(InputEvent::Kind::ButtonPress, handle + glm::dvec2(5.0, -3.0)));  // near, not on, the handle
    EXPECT_EQ(pick.activeCorner(), 1);
    EXPECT_TRUE(pick.dragging());
    pick.handle(at(InputEvent::Kind::CursorMove, handle + glm::dvec2(25.0, 7.0)));
    pick.handle(at(InputEvent::Kind::ButtonRelease, handle + glm::dvec2(25.0, 7.0)));
    EXPECT_FALSE(pick.dragging());
    EXPECT_DOUBLE_EQ(pick.corners_px()[1].x, 310.0);  // moved 20 screen px = 10 photo px
    EXPECT_DOUBLE_EQ(pick.corners_px()[1].y, 105.0);
    EXPECT_EQ(pick.corners_px()[0], kQuad[0]);
    // Arrows nudge it by a tenth of a pixel; Backspace takes back one step at a time.
    pick.handle(keyEvent(GLFW_KEY_LEFT));
    EXPECT_NEAR(pick.corners_px()[1].x, 309.9, 1e-9);
    pick.handle(keyEvent(GLFW_KEY_BACKSPACE));
    pick.handle(keyEvent(GLFW_KEY_BACKSPACE));
    EXPECT_EQ(pick.corners_px()[1], kQuad[1]);
}

TEST(PickSession, CornersStayOnThePhoto) {
    PickSession pick = session();
    const glm::dvec2 handle = pick.view().screenOf(kQuad[0]);
    pick.handle(at(InputEvent::Kind::ButtonPress, handle));
    pick.handle(at(InputEvent::Kind::CursorMove, {-50.0, -50.0}));
    EXPECT_EQ(pick.corners_px()[0], glm::dvec2(-0.5, -0.5));
}

TEST(PickSession, AClickAwayFromTheHandlesProposesAroundIt) {
    std::optional<glm::dvec2> asked;
    const Quad_px proposed{glm::dvec2(10, 10), glm::dvec2(50, 12), glm::dvec2(52, 40), glm::dvec2(9, 41)};
    PickSession pick = session([&](std::optional<glm::dvec2> click_px) {
        asked = click_px;
        return std::optional<Quad_px>(proposed);
    });
    pick.handle(at(InputEvent::Kind::ButtonPress, pick.view().screenOf({60.0, 30.0})));
    ASSERT_TRUE(asked);
    EXPECT_NEAR(asked->x, 60.0, 1e-9);
    EXPECT_EQ(pick.corners_px(), proposed);
    pick.handle(keyEvent(GLFW_KEY_BACKSPACE));
    EXPECT_EQ(pick.corners_px(), kQuad);
    asked.reset();
    pick.handle(keyEvent(GLFW_KEY_P));  // the whole facade: no click
    EXPECT_EQ(pick.corners_px(), proposed);
    EXPECT_FALSE(asked);
}

TEST(PickSession, ZoomKeepsThePointUnderTheCursor) {
    PickSession pick = session();
    const glm::dvec2 cursor(333.0, 222.0);
    const glm::dvec2 under = pick.view().imageOf(cursor);
    pick.handle({InputEvent::Kind::Scroll, 0, cursor, 2.0});
    EXPECT_NEAR(pick.view().scale, 2.0 * 1.25 * 1.25, 1e-12);
    EXPECT_NEAR(pick.view().imageOf(cursor).x, under.x, 1e-9);
    EXPECT_NEAR(pick.view().imageOf(cursor).y, under.y, 1e-9);
}

TEST(PickSession, EnterWritesOnlyAConvexQuadAndEscapeCancels) {
    PickSession pick = session();
    EXPECT_EQ(pick.handle(keyEvent(GLFW_KEY_ENTER)), PickOutcome::Write);
    // Drag the lower-right corner past the upper-left: no longer convex, so Enter stays.
    pick.handle(at(InputEvent::Kind::ButtonPress, pick.view().screenOf(kQuad[2])));
    pick.handle(at(InputEvent::Kind::CursorMove, pick.view().screenOf({50.0, 50.0})));
    pick.handle(at(InputEvent::Kind::ButtonRelease, pick.view().screenOf({50.0, 50.0})));
    EXPECT_EQ(pick.handle(keyEvent(GLFW_KEY_ENTER)), PickOutcome::Continue);
    EXPECT_NE(pick.message().find("convex"), std::string::npos);
    EXPECT_EQ(pick.handle(keyEvent(GLFW_KEY_ESCAPE)), PickOutcome::Cancel);
}

}  // namespace
