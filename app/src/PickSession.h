#pragma once
// What `citywall texture pick` does with input, apart from the window: four corners, which one
// the pointer holds, the view transform (fit, zoom about the cursor, pan), undo, and the keys.
// Pure, so tests drive it with events and no display.
//
//   mouse: drag a corner handle (grabbed within kGrabRadius_px); a click away from every handle
//          proposes the quad around the click; right or middle drag pans; the wheel zooms about
//          the cursor
//   keys:  Enter or S write, Escape or Q cancel, P proposes the whole facade, the arrows nudge
//          the last grabbed corner by kNudge_px, Backspace undoes, F fits the photo again

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include <cw/render/GlWindow.h>
#include <cw/textures/FacadeQuad.h>

namespace cw::app {

/// T_screen_image: screen_px = image_px * scale + offset_px, screen in window pixels from the
/// upper-left corner (y down), image pixel centres at integers.
struct PhotoViewTransform {
    double scale = 1.0;
    glm::dvec2 offset_px{0.0};

    glm::dvec2 screenOf(glm::dvec2 image_px) const noexcept { return image_px * scale + offset_px; }
    glm::dvec2 imageOf(glm::dvec2 screen_px) const noexcept { return (screen_px - offset_px) / scale; }
};

/// The photo (its pixels' outer edges) as large as fits, centred in the window.
PhotoViewTransform fitPhoto(glm::ivec2 photo_px, glm::ivec2 window_px);

enum class PickOutcome { Continue, Write, Cancel };

class PickSession {
public:
    static constexpr double kGrabRadius_px = 12.0;  ///< screen pixels
    static constexpr double kNudge_px = 0.1;        ///< photo pixels
    static constexpr double kZoomStep = 1.25;       ///< per wheel step

    /// A quad proposed from the photo, around `click_px` (photo pixels) when given.
    using Proposer = std::function<std::optional<textures::Quad_px>(std::optional<glm::dvec2> click_px)>;

    PickSession(glm::ivec2 photo_px, const textures::Quad_px& corners_px, glm::ivec2 window_px, Proposer propose);

    /// Refits the photo to a window of this size (also after a resize).
    void fit(glm::ivec2 window_px);
    PickOutcome handle(const render::InputEvent& event);

    const textures::Quad_px& corners_px() const noexcept { return m_corners_px; }
    const PhotoViewTransform& view() const noexcept { return m_view; }
    /// The corner held or last grabbed (UL 0, UR 1, LR 2, LL 3); -1 before any.
    int activeCorner() const noexcept { return m_active; }
    bool dragging() const noexcept { return m_dragging; }
    /// What the last action did, for the status line ("no quad found here", ...).
    const std::string& message() const noexcept { return m_message; }

private:
    PickOutcome key(int code);
    void press(int button, glm::dvec2 cursor_px);
    void move(glm::dvec2 cursor_px);
    void propose(std::optional<glm::dvec2> click_px);
    void remember() { m_undo.push_back(m_corners_px); }
    glm::dvec2 clamped(glm::dvec2 image_px) const;

    glm::ivec2 m_photo_px;
    glm::ivec2 m_window_px;
    textures::Quad_px m_corners_px;
    Proposer m_propose;
    PhotoViewTransform m_view;
    std::vector<textures::Quad_px> m_undo;
    int m_active = -1;
    bool m_dragging = false;
    bool m_panning = false;
    glm::dvec2 m_grabOffset_px{0.0};  // corner minus the photo point under the cursor, kept while dragging
    glm::dvec2 m_lastCursor_px{0.0};
    std::string m_message;
};

}  // namespace cw::app
