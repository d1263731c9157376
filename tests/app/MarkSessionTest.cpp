// `model mark`'s input handling without a window (MarkSession.h): a synthetic house seen from its
// true cameras, events in, marks, residuals, overlay and outcome out.
#include "MarkSession.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <cw/core/Error.h>

#include "SyntheticLandmark.h"

namespace {

using cw::app::MarkColours;
using cw::app::MarkOutcome;
using cw::app::MarkSession;
using cw::photomodel::EdgeObservation;
using cw::render::InputEvent;

InputEvent at(InputEvent::Kind kind, glm::dvec2 cursor_px, int code = GLFW_MOUSE_BUTTON_LEFT) { return {kind, code, cursor_px, 0.0}; }
InputEvent keyEvent(int code) { return {InputEvent::Kind::KeyPress, code, {0.0, 0.0}, 0.0}; }

// The gable house, each photo guessed at its true camera; photo 0's edges taken out to be marked
// again (`kept` of them, the shortest, left in).
struct House {
    cw::photomodel::Project project;
    std::vector<EdgeObservation> removed;  // photo 0's, longest first
};

House house(std::size_t kept) {
    cw::test::SyntheticScene scene = cw::test::gableHouse(0.5);
    House h{scene.truth, {}};
    for (std::size_t p = 0; p < scene.cameras.size(); ++p)
        h.project.photos[p].guess = cw::photomodel::PoseGuess{scene.cameras[p].centre_m, scene.cameras[p].lookAt_m};
    std::vector<EdgeObservation> others;
    // A roof's eaves coincide with the body's top edges, and a click there links the body's: photo
    // 0's are left out.
    const auto eaves = [](const EdgeObservation& e) { return e.block == 1 && e.vertices[0] < 4 && e.vertices[1] < 4; };
    for (const EdgeObservation& e : h.project.edges) {
        if (e.photo != 0) others.push_back(e);
        else if (!eaves(e)) h.removed.push_back(e);
    }
    const auto length = [](const EdgeObservation& e) { return std::hypot(e.segment_px[2] - e.segment_px[0], e.segment_px[3] - e.segment_px[1]); };
    std::sort(h.removed.begin(), h.removed.end(), [&](const auto& a, const auto& b) { return length(a) > length(b); });
    for (std::size_t i = 0; i < kept && !h.removed.empty(); ++i) {
        others.push_back(h.removed.back());
        h.removed.pop_back();
    }
    h.project.edges = others;
    return h;
}

// A 3000 x 2000 photo in a 1500 x 1000 window: scale 0.5.
MarkSession sessionOf(const House& h) { return MarkSession(h.project, 0, {3000, 2000}, {1500, 1000}); }

int modelEdgeOf(const MarkSession& session, const EdgeObservation& e) {
    for (std::size_t i = 0; i < session.modelEdges().size(); ++i)
        if (session.modelEdges()[i].links(e)) return static_cast<int>(i);
    return -1;
}

glm::dvec2 middleOf(const std::vector<glm::dvec2>& polyline) { return 0.5 * (polyline.front() + polyline.back()); }

// Drags along `observed`'s segment, then clicks the middle of `linkTo`'s model edge.
void mark(MarkSession& session, const EdgeObservation& observed, const EdgeObservation& linkTo) {
    const glm::dvec2 a = session.view().screenOf({observed.segment_px[0], observed.segment_px[1]});
    const glm::dvec2 b = session.view().screenOf({observed.segment_px[2], observed.segment_px[3]});
    session.handle(at(InputEvent::Kind::ButtonPress, a));
    for (int step = 1; step <= 4; ++step) session.handle(at(InputEvent::Kind::CursorMove, a + (b - a) * (step / 4.0)));
    session.handle(at(InputEvent::Kind::ButtonRelease, b));
    const int edge = modelEdgeOf(session, linkTo);
    ASSERT_GE(edge, 0);
    const glm::dvec2 click = session.view().screenOf(middleOf(session.modelEdges()[static_cast<std::size_t>(edge)].polyline_px));
    session.handle(at(InputEvent::Kind::CursorMove, click));
    session.handle(at(InputEvent::Kind::ButtonPress, click));
    session.handle(at(InputEvent::Kind::ButtonRelease, click));
}

TEST(MarkSession, ADragThenAClickOnAModelEdgeLinksTheSegmentToIt) {
    const House h = house(0);
    MarkSession session = sessionOf(h);
    const EdgeObservation& observed = h.removed.front();
    mark(session, observed, observed);
    ASSERT_EQ(session.project().edges.size(), h.project.edges.size() + 1);
    const EdgeObservation& added = session.project().edges.back();
    EXPECT_EQ(added.photo, 0);
    EXPECT_EQ(added.block, observed.block);
    EXPECT_EQ(added.kind, observed.kind);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(added.segment_px[static_cast<std::size_t>(i)], observed.segment_px[static_cast<std::size_t>(i)], 5e-4);
    EXPECT_TRUE(session.edited());
    EXPECT_FALSE(session.pending_px());
    EXPECT_EQ(session.selectedMark(), static_cast<int>(session.project().edges.size()) - 1);
    EXPECT_NE(session.message().find("linked to block"), std::string::npos) << session.message();
}

TEST(MarkSession, HoveringAModelEdgeHighlightsItAndAClickAwayLinksNothing) {
    const House h = house(0);
    MarkSession session = sessionOf(h);
    const int edge = modelEdgeOf(session, h.removed.front());
    const glm::dvec2 on = session.view().screenOf(middleOf(session.modelEdges()[static_cast<std::size_t>(edge)].polyline_px));
    session.handle(at(InputEvent::Kind::CursorMove, on + glm::dvec2(0.0, 4.0)));
    EXPECT_EQ(session.hoveredEdge(), edge);
    EXPECT_EQ(session.overlay().back().colour, MarkColours::kHover);
    EXPECT_NE(session.status().find("on block '"), std::string::npos) << session.status();

    // A segment, then a click in the sky above the house: no edge near, the segment waits.
    session.handle(at(InputEvent::Kind::ButtonPress, {100, 100}));
    session.handle(at(InputEvent::Kind::CursorMove, {160, 100}));
    session.handle(at(InputEvent::Kind::ButtonRelease, {160, 100}));
    ASSERT_TRUE(session.pending_px());
    session.handle(at(InputEvent::Kind::ButtonPress, {20, 20}));
    session.handle(at(InputEvent::Kind::ButtonRelease, {20, 20}));
    EXPECT_EQ(session.project().edges.size(), h.project.edges.size());
    EXPECT_TRUE(session.pending_px());
    EXPECT_NE(session.message().find("no model edge within"), std::string::npos) << session.message();
    EXPECT_FALSE(session.edited());
}

TEST(MarkSession, AFailedSolveKeepsTheMarksAndASolveShowsEachResidual) {
    const House h = house(1);
    MarkSession session = sessionOf(h);
    mark(session, h.removed[0], h.removed[0]);
    EXPECT_EQ(session.handle(keyEvent(GLFW_KEY_S)), MarkOutcome::Solved);
    EXPECT_NE(session.message().find("solve failed: gable.json: photo 'p0' has only 2 edges"), std::string::npos) << session.message();
    EXPECT_EQ(session.message().find('\n'), std::string::npos);
    EXPECT_EQ(session.project().edges.size(), h.project.edges.size() + 1);

    for (std::size_t i = 1; i < 5; ++i) mark(session, h.removed[i], h.removed[i]);
    // A wrong link: the segment of one edge linked to another.
    mark(session, h.removed[5], h.removed[6]);
    const auto coloured = [&](glm::vec3 colour) {
        const auto lines = session.overlay();
        return std::count_if(lines.begin(), lines.end(), [&](const auto& line) { return line.colour == colour; });
    };
    EXPECT_EQ(coloured(MarkColours::kUnsolved), 7);  // the one kept and the six marked: none solved yet
    EXPECT_EQ(session.handle(keyEvent(GLFW_KEY_S)), MarkOutcome::Solved);
    EXPECT_NE(session.message().find("solved: edge rms"), std::string::npos) << session.message();
    EXPECT_NE(session.message().find("1 distrusted"), std::string::npos) << session.message();
    const auto& residuals = session.residuals_px();
    ASSERT_EQ(residuals.size(), session.project().edges.size());
    for (std::size_t e = 0; e + 1 < residuals.size(); ++e) {
        ASSERT_TRUE(residuals[e]);
        EXPECT_LT(*residuals[e], 2.0) << e;
    }
    EXPECT_GT(*residuals.back(), 4.5);
    // The wrong link is red, the right ones of this photo mostly green.
    EXPECT_EQ(coloured(MarkColours::kDistrusted), 1);
    EXPECT_GE(coloured(MarkColours::kGood), 4);
    EXPECT_EQ(coloured(MarkColours::kUnsolved), 0);
    EXPECT_NE(session.status().find("edge rms"), std::string::npos);
}

TEST(MarkSession, DeleteRemovesTheSelectedMarkAndBackspaceUndoes) {
    const House h = house(2);
    MarkSession session = sessionOf(h);
    const std::size_t start = session.project().edges.size();
    // Select one of the marks already there by clicking it.
    const EdgeObservation& there = session.project().edges.back();
    const glm::dvec2 middle = session.view().screenOf({0.5 * (there.segment_px[0] + there.segment_px[2]), 0.5 * (there.segment_px[1] + there.segment_px[3])});
    session.handle(at(InputEvent::Kind::ButtonPress, middle));
    session.handle(at(InputEvent::Kind::ButtonRelease, middle));
    // On a model edge too, but with no segment drawn the click selects the mark.
    EXPECT_EQ(session.selectedMark(), static_cast<int>(start) - 1);
    session.handle(keyEvent(GLFW_KEY_DELETE));
    EXPECT_EQ(session.project().edges.size(), start - 1);
    EXPECT_EQ(session.selectedMark(), -1);
    EXPECT_TRUE(session.edited());
    session.handle(keyEvent(GLFW_KEY_BACKSPACE));
    EXPECT_EQ(session.project().edges.size(), start);
    EXPECT_FALSE(session.edited());

    mark(session, h.removed[0], h.removed[0]);
    session.handle(keyEvent(GLFW_KEY_BACKSPACE));  // the link
    EXPECT_EQ(session.project().edges.size(), start);
    EXPECT_TRUE(session.pending_px());
    session.handle(keyEvent(GLFW_KEY_BACKSPACE));  // the segment
    EXPECT_FALSE(session.pending_px());
    EXPECT_FALSE(session.edited());
    session.handle(keyEvent(GLFW_KEY_BACKSPACE));
    EXPECT_EQ(session.message(), "nothing to undo");
}

TEST(MarkSession, TheWheelZoomsAboutTheCursorAndTheKeysEndTheSession) {
    const House h = house(0);
    MarkSession session = sessionOf(h);
    const glm::dvec2 cursor{700.0, 400.0};
    const glm::dvec2 under = session.view().imageOf(cursor);
    session.handle({InputEvent::Kind::Scroll, 0, cursor, 2.0});
    EXPECT_NEAR(session.view().scale, 0.5 * 1.25 * 1.25, 1e-12);
    EXPECT_NEAR(glm::length(session.view().imageOf(cursor) - under), 0.0, 1e-9);
    // Linking still works at this zoom.
    mark(session, h.removed[0], h.removed[0]);
    EXPECT_EQ(session.project().edges.size(), h.project.edges.size() + 1);
    EXPECT_EQ(session.handle(keyEvent(GLFW_KEY_ENTER)), MarkOutcome::Write);
    EXPECT_EQ(session.handle(keyEvent(GLFW_KEY_ESCAPE)), MarkOutcome::Cancel);
}

TEST(MarkSession, APhotoWithNeitherGuessNorEdgesHasNoPose) {
    House h = house(0);
    h.project.photos[0].guess.reset();
    EXPECT_THROW(sessionOf(h), cw::Error);
}

}  // namespace
