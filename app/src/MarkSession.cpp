#include "MarkSession.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include <GLFW/glfw3.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <cw/photomodel/Geometry.h>
#include <cw/photomodel/Solver.h>

namespace cw::app {
namespace {

bool sameEdge(const photomodel::EdgeObservation& a, const photomodel::EdgeObservation& b) {
    return a.photo == b.photo && a.block == b.block && a.kind == b.kind && a.vertices == b.vertices && a.segment_px == b.segment_px;
}

std::string formatted(const char* format, double value) {
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

}  // namespace

MarkSession::MarkSession(photomodel::Project project, int photo, glm::ivec2 photo_px, glm::ivec2 window_px)
    : m_project(std::move(project)), m_startEdges(m_project.edges), m_photo(photo), m_photo_px(photo_px), m_window_px(window_px),
      m_view(fitPhoto(photo_px, window_px)), m_params(photomodel::initialParameters(m_project)),
      m_pose(photomodel::startingPose(m_project, photo)), m_modelEdges(photomodel::projectModel(m_project, m_params, photo, m_pose)),
      m_residual_px(m_project.edges.size()), m_distrusted(m_project.edges.size(), false) {}

bool MarkSession::edited() const noexcept {
    return !std::equal(m_project.edges.begin(), m_project.edges.end(), m_startEdges.begin(), m_startEdges.end(), sameEdge);
}

void MarkSession::fit(glm::ivec2 window_px) {
    m_window_px = window_px;
    m_view = fitPhoto(m_photo_px, window_px);
}

glm::dvec2 MarkSession::clamped(glm::dvec2 image_px) const {
    return glm::clamp(image_px, glm::dvec2(-0.5), glm::dvec2(m_photo_px) - 0.5);
}

MarkOutcome MarkSession::handle(const render::InputEvent& event) {
    using Kind = render::InputEvent::Kind;
    switch (event.kind) {
    case Kind::KeyPress: return key(event.code);
    case Kind::ButtonPress: press(event.code, event.cursor_px); break;
    case Kind::ButtonRelease: release(event.cursor_px); break;
    case Kind::CursorMove: move(event.cursor_px); break;
    case Kind::Scroll: {
        const double factor = std::pow(kZoomStep, event.scroll);
        // The photo point under the cursor stays under it.
        m_view.offset_px = event.cursor_px - (event.cursor_px - m_view.offset_px) * factor;
        m_view.scale *= factor;
        m_hover = nearestModelEdge(event.cursor_px);
        break;
    }
    }
    return MarkOutcome::Continue;
}

MarkOutcome MarkSession::key(int code) {
    switch (code) {
    case GLFW_KEY_ENTER:
    case GLFW_KEY_KP_ENTER: return MarkOutcome::Write;
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q: return MarkOutcome::Cancel;
    case GLFW_KEY_S: solve(); return MarkOutcome::Solved;
    case GLFW_KEY_DELETE:
    case GLFW_KEY_X: removeSelected(); break;
    case GLFW_KEY_F: fit(m_window_px); break;
    case GLFW_KEY_BACKSPACE: {
        if (m_undo.empty()) {
            m_message = "nothing to undo";
            break;
        }
        Marks& last = m_undo.back();
        m_project.edges = std::move(last.edges);
        m_residual_px = std::move(last.residual_px);
        m_distrusted = std::move(last.distrusted);
        m_pending_px = last.pending_px;
        m_selected = last.selected;
        m_undo.pop_back();
        m_message = "undone";
        break;
    }
    default: break;
    }
    return MarkOutcome::Continue;
}

MarkSession::Marks MarkSession::marks() const {
    return {m_project.edges, m_residual_px, m_distrusted, m_pending_px, m_selected};
}

void MarkSession::remember() { m_undo.push_back(marks()); }

void MarkSession::press(int button, glm::dvec2 cursor_px) {
    m_lastCursor_px = cursor_px;
    if (button != GLFW_MOUSE_BUTTON_LEFT) {
        m_panning = true;
        return;
    }
    m_pressed = true;
    m_pressAt_px = cursor_px;
}

void MarkSession::move(glm::dvec2 cursor_px) {
    if (m_panning) m_view.offset_px += cursor_px - m_lastCursor_px;
    m_lastCursor_px = cursor_px;
    // A press that moves beyond the slop is a drag: it draws a new segment from where it began.
    if (m_pressed && !m_drawing && glm::length(cursor_px - m_pressAt_px) > kClickSlop_px) {
        remember();
        m_drawing = true;
        m_selected = -1;
    }
    if (m_drawing) {
        m_pending_px = std::array<glm::dvec2, 2>{clamped(m_view.imageOf(m_pressAt_px)), clamped(m_view.imageOf(cursor_px))};
        m_hover = -1;
        return;
    }
    m_hover = m_panning ? -1 : nearestModelEdge(cursor_px);
}

void MarkSession::release(glm::dvec2 cursor_px) {
    const bool wasClick = m_pressed && !m_drawing;
    if (m_drawing) {
        move(cursor_px);
        const std::array<glm::dvec2, 2>& segment = *m_pending_px;
        // parseProject refuses segments under a pixel.
        if (glm::length(segment[1] - segment[0]) < 1.0) {
            m_pending_px.reset();
            m_message = "the segment is shorter than 1 px: drag along the edge in the photo";
        } else {
            m_message = "now click the model edge this segment shows";
        }
    }
    m_pressed = m_drawing = m_panning = false;
    if (wasClick) click(cursor_px);
    m_hover = nearestModelEdge(cursor_px);
}

void MarkSession::click(glm::dvec2 cursor_px) {
    const int edge = nearestModelEdge(cursor_px);
    if (m_pending_px && edge >= 0) {
        remember();
        // To a thousandth of a pixel, far finer than a hand can place it: the file stays readable.
        const auto rounded = [](double x_px) { return std::round(x_px * 1000.0) / 1000.0; };
        const std::array<glm::dvec2, 2>& s = *m_pending_px;
        m_project.edges.push_back(photomodel::linkTo(m_modelEdges[static_cast<std::size_t>(edge)], m_photo,
                                                     {rounded(s[0].x), rounded(s[0].y), rounded(s[1].x), rounded(s[1].y)}));
        m_residual_px.emplace_back();
        m_distrusted.push_back(false);
        m_pending_px.reset();
        m_selected = static_cast<int>(m_project.edges.size()) - 1;
        m_message = "linked to " + photomodel::edgeLabel(m_project, m_project.edges.back()) + " (S solves, Delete removes it)";
        return;
    }
    if (const int mark = nearestMark(cursor_px); mark >= 0) {
        m_selected = mark;
        m_message = "selected the mark on " + photomodel::edgeLabel(m_project, m_project.edges[static_cast<std::size_t>(mark)]) +
                    " (Delete removes it)";
        return;
    }
    m_selected = -1;
    m_message = m_pending_px ? "no model edge within " + formatted("%.0f", kLinkRadius_px) + " px: click on the model edge the segment shows"
                             : (edge >= 0 ? "drag along the edge in the photo first, then click this model edge" : "");
}

void MarkSession::removeSelected() {
    if (m_selected < 0) {
        m_message = "select a mark first (click it), then Delete removes it";
        return;
    }
    remember();
    const auto at = static_cast<std::ptrdiff_t>(m_selected);
    const std::string label = photomodel::edgeLabel(m_project, m_project.edges[static_cast<std::size_t>(m_selected)]);
    m_project.edges.erase(m_project.edges.begin() + at);
    m_residual_px.erase(m_residual_px.begin() + at);
    m_distrusted.erase(m_distrusted.begin() + at);
    m_selected = -1;
    m_message = "removed the mark on " + label;
}

void MarkSession::solve() {
    photomodel::ModelSolution solution;
    try {
        solution = photomodel::solveModel(m_project);
    } catch (const std::exception& error) {
        // Nothing is lost: the marks stay, the model stays as the last solve left it.
        m_message = std::string("solve failed: ") + error.what();
        return;
    }
    m_params = solution.params;
    m_pose = photomodel::solvedPose(solution.photos[static_cast<std::size_t>(m_photo)]);
    m_modelEdges = photomodel::projectModel(m_project, m_params, m_photo, m_pose);
    int distrusted = 0;
    std::string worst;
    for (std::size_t e = 0; e < solution.edges.size(); ++e) {
        m_residual_px[e] = solution.edges[e].rms_px;
        m_distrusted[e] = solution.edges[e].distrusted;
        if (!m_distrusted[e]) continue;
        if (++distrusted <= 2)
            worst += "; distrusted: photo " + solution.edges[e].photo + " " + solution.edges[e].label + formatted(" (%.1f px)", solution.edges[e].rms_px);
    }
    m_solvedRms_px = solution.edgeRms_px;
    m_solvedPhotoRms_px = solution.photos[static_cast<std::size_t>(m_photo)].rms_px;
    m_message = "solved: edge rms " + formatted("%.3f px", solution.edgeRms_px) + " over " + std::to_string(solution.edges.size()) +
                " edges (this photo " + formatted("%.3f px", *m_solvedPhotoRms_px) + "), " + std::to_string(distrusted) + " distrusted" +
                (solution.converged ? "" : " (not converged)") + worst;
    m_hover = nearestModelEdge(m_lastCursor_px);
}

int MarkSession::nearestModelEdge(glm::dvec2 cursor_px) const {
    const glm::dvec2 at_px = m_view.imageOf(cursor_px);
    int nearest = -1;
    double nearest_px = kLinkRadius_px;
    for (std::size_t i = 0; i < m_modelEdges.size(); ++i) {
        // In screen pixels, so the radius holds at every zoom. An edge facing away loses to a facing
        // one it overlaps, and of coincident edges (a roof's eaves on its parent's top) the first
        // block's wins: the parent's, which the user sees.
        const photomodel::ProjectedEdge& edge = m_modelEdges[i];
        const double d = photomodel::distanceTo(edge.polyline_px, at_px) * m_view.scale + (edge.facing ? 0.0 : kHiddenPenalty_px);
        if (d < nearest_px - 1e-6) {
            nearest = static_cast<int>(i);
            nearest_px = d;
        }
    }
    return nearest;
}

int MarkSession::nearestMark(glm::dvec2 cursor_px) const {
    const glm::dvec2 at_px = m_view.imageOf(cursor_px);
    int nearest = -1;
    double nearest_px = kLinkRadius_px / m_view.scale;
    for (std::size_t i = 0; i < m_project.edges.size(); ++i) {
        const photomodel::EdgeObservation& e = m_project.edges[i];
        if (e.photo != m_photo) continue;
        const double d = photomodel::distanceTo({{e.segment_px[0], e.segment_px[1]}, {e.segment_px[2], e.segment_px[3]}}, at_px);
        if (d <= nearest_px) {
            nearest = static_cast<int>(i);
            nearest_px = d;
        }
    }
    return nearest;
}

std::vector<render::OverlayPolyline> MarkSession::overlay() const {
    std::vector<render::OverlayPolyline> lines;
    for (std::size_t i = 0; i < m_modelEdges.size(); ++i) {
        const photomodel::ProjectedEdge& edge = m_modelEdges[i];
        if (static_cast<int>(i) == m_hover) continue;  // drawn last, on top
        lines.push_back({edge.polyline_px, edge.facing ? MarkColours::kModelFacing : MarkColours::kModelHidden, edge.facing ? 1.5f : 1.0f});
    }
    for (std::size_t e = 0; e < m_project.edges.size(); ++e) {
        const photomodel::EdgeObservation& mark = m_project.edges[e];
        if (mark.photo != m_photo) continue;
        const glm::vec3 colour = !m_residual_px[e]                                       ? MarkColours::kUnsolved
                                 : m_distrusted[e]                                       ? MarkColours::kDistrusted
                                 : *m_residual_px[e] <= MarkColours::kGoodResidual_px    ? MarkColours::kGood
                                                                                         : MarkColours::kFair;
        lines.push_back({{{mark.segment_px[0], mark.segment_px[1]}, {mark.segment_px[2], mark.segment_px[3]}}, colour,
                         static_cast<int>(e) == m_selected ? 4.0f : 2.5f});
    }
    if (m_pending_px) lines.push_back({{(*m_pending_px)[0], (*m_pending_px)[1]}, MarkColours::kPending, 2.5f});
    if (m_hover >= 0) lines.push_back({m_modelEdges[static_cast<std::size_t>(m_hover)].polyline_px, MarkColours::kHover, 3.0f});
    return lines;
}

std::string MarkSession::status() const {
    int here = 0;
    for (const photomodel::EdgeObservation& e : m_project.edges) here += e.photo == m_photo ? 1 : 0;
    std::string line = m_solvedRms_px ? "edge rms " + formatted("%.2f px", *m_solvedRms_px) + " (here " + formatted("%.2f px", *m_solvedPhotoRms_px) + ")"
                                      : std::string("not solved yet");
    line += " | " + std::to_string(here) + " marks here";
    if (m_hover >= 0)
        line += " | on " + photomodel::edgeLabel(m_project, photomodel::linkTo(m_modelEdges[static_cast<std::size_t>(m_hover)], m_photo, {}));
    line += " | drag: segment, click: link | S solve | Del | Backspace undo | Enter write | Esc";
    if (!m_message.empty()) line = m_message + "  |  " + line;
    return line;
}

}  // namespace cw::app
