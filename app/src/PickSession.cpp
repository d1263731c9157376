#include "PickSession.h"

#include <algorithm>
#include <cmath>

#include <GLFW/glfw3.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace cw::app {

PhotoViewTransform fitPhoto(glm::ivec2 photo_px, glm::ivec2 window_px) {
    const glm::dvec2 photo(std::max(photo_px.x, 1), std::max(photo_px.y, 1));
    const glm::dvec2 window(std::max(window_px.x, 1), std::max(window_px.y, 1));
    PhotoViewTransform view;
    view.scale = std::min(window.x / photo.x, window.y / photo.y);
    // The photo spans [-0.5, size - 0.5] in pixel-centre coordinates.
    view.offset_px = 0.5 * (window - view.scale * photo) + 0.5 * view.scale;
    return view;
}

PickSession::PickSession(glm::ivec2 photo_px, const textures::Quad_px& corners_px, glm::ivec2 window_px, Proposer propose)
    : m_photo_px(photo_px), m_window_px(window_px), m_corners_px(corners_px), m_propose(std::move(propose)),
      m_view(fitPhoto(photo_px, window_px)) {}

void PickSession::fit(glm::ivec2 window_px) {
    m_window_px = window_px;
    m_view = fitPhoto(m_photo_px, window_px);
}

glm::dvec2 PickSession::clamped(glm::dvec2 image_px) const {
    // texture run refuses corners outside the photo.
    return glm::clamp(image_px, glm::dvec2(-0.5), glm::dvec2(m_photo_px) - 0.5);
}

PickOutcome PickSession::handle(const render::InputEvent& event) {
    using Kind = render::InputEvent::Kind;
    switch (event.kind) {
    case Kind::KeyPress: return key(event.code);
    case Kind::ButtonPress: press(event.code, event.cursor_px); break;
    case Kind::ButtonRelease:
        // A grab that moved nothing leaves nothing to undo.
        if (m_dragging && !m_undo.empty() && m_undo.back() == m_corners_px) m_undo.pop_back();
        m_dragging = m_panning = false;
        break;
    case Kind::CursorMove: move(event.cursor_px); break;
    case Kind::Scroll: {
        const double factor = std::pow(kZoomStep, event.scroll);
        // The photo point under the cursor stays under it.
        m_view.offset_px = event.cursor_px - (event.cursor_px - m_view.offset_px) * factor;
        m_view.scale *= factor;
        break;
    }
    }
    return PickOutcome::Continue;
}

PickOutcome PickSession::key(int code) {
    switch (code) {
    case GLFW_KEY_ENTER:
    case GLFW_KEY_KP_ENTER:
    case GLFW_KEY_S:
        if (textures::isClockwiseConvexQuad(m_corners_px)) return PickOutcome::Write;
        m_message = "the corners must make a convex quad (upper-left, upper-right, lower-right, lower-left)";
        return PickOutcome::Continue;
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q: return PickOutcome::Cancel;
    case GLFW_KEY_P: propose(std::nullopt); break;
    case GLFW_KEY_F: fit(m_window_px); break;
    case GLFW_KEY_BACKSPACE:
        if (m_undo.empty()) {
            m_message = "nothing to undo";
        } else {
            m_corners_px = m_undo.back();
            m_undo.pop_back();
            m_message = "undone";
        }
        break;
    case GLFW_KEY_LEFT:
    case GLFW_KEY_RIGHT:
    case GLFW_KEY_UP:
    case GLFW_KEY_DOWN: {
        if (m_active < 0) {
            m_message = "grab a corner first, then nudge it";
            break;
        }
        const glm::dvec2 step = code == GLFW_KEY_LEFT ? glm::dvec2(-kNudge_px, 0.0)
                                : code == GLFW_KEY_RIGHT ? glm::dvec2(kNudge_px, 0.0)
                                : code == GLFW_KEY_UP    ? glm::dvec2(0.0, -kNudge_px)
                                                         : glm::dvec2(0.0, kNudge_px);
        remember();
        glm::dvec2& corner = m_corners_px[static_cast<std::size_t>(m_active)];
        corner = clamped(corner + step);
        break;
    }
    default: break;
    }
    return PickOutcome::Continue;
}

void PickSession::press(int button, glm::dvec2 cursor_px) {
    m_lastCursor_px = cursor_px;
    if (button != GLFW_MOUSE_BUTTON_LEFT) {
        m_panning = true;
        return;
    }
    int nearest = -1;
    double nearest_px = kGrabRadius_px;
    for (int i = 0; i < 4; ++i) {
        const double distance_px = glm::length(m_view.screenOf(m_corners_px[static_cast<std::size_t>(i)]) - cursor_px);
        if (distance_px <= nearest_px) {
            nearest = i;
            nearest_px = distance_px;
        }
    }
    if (nearest < 0) return propose(clamped(m_view.imageOf(cursor_px)));
    remember();
    m_active = nearest;
    m_dragging = true;
    m_grabOffset_px = m_corners_px[static_cast<std::size_t>(nearest)] - m_view.imageOf(cursor_px);
    m_message.clear();
}

void PickSession::move(glm::dvec2 cursor_px) {
    if (m_dragging) m_corners_px[static_cast<std::size_t>(m_active)] = clamped(m_view.imageOf(cursor_px) + m_grabOffset_px);
    if (m_panning) m_view.offset_px += cursor_px - m_lastCursor_px;
    m_lastCursor_px = cursor_px;
}

void PickSession::propose(std::optional<glm::dvec2> click_px) {
    const std::optional<textures::Quad_px> quad = m_propose ? m_propose(click_px) : std::nullopt;
    if (!quad) {
        m_message = click_px ? "no facade quad found around the click" : "no facade quad found";
        return;
    }
    remember();
    m_corners_px = *quad;
    for (glm::dvec2& corner : m_corners_px) corner = clamped(corner);
    m_message = click_px ? "proposed the quad around the click" : "proposed the facade's quad";
}

}  // namespace cw::app
