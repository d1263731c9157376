#pragma once
// What `citywall model mark` does with input, apart from the window: the edges marked in one
// photo, the segment being drawn, which model edge the pointer is on, the model as the last solve
// left it, the view transform (PickSession's), undo, and the keys. Pure (no GL), so tests drive
// it with events and no display.
//
//   mouse: a left drag draws a segment (magnified while dragging); a left click near a model edge
//          (within kLinkRadius_px) links the drawn segment to it; a click near a marked segment
//          selects it; right or middle drag pans; the wheel zooms about the cursor
//   keys:  S solves (the project with the marks as they are now) and shows each edge's residual;
//          Delete (or X) removes the selected mark; Backspace undoes; F fits the photo again;
//          Enter writes, Escape or Q cancels

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cw/photomodel/Project.h>
#include <cw/photomodel/Projection.h>
#include <cw/render/GlWindow.h>
#include <cw/render/PhotoView.h>

#include "PickSession.h"  // PhotoViewTransform, fitPhoto

namespace cw::app {

enum class MarkOutcome { Continue, Solved, Write, Cancel };

/// Overlay colours (linear 0..1, written as they are): what each means is in README.md.
struct MarkColours {
    static constexpr glm::vec3 kModelFacing{0.2f, 0.85f, 1.0f};    ///< a model edge that faces the camera
    static constexpr glm::vec3 kModelHidden{0.25f, 0.4f, 0.55f};   ///< one that faces away
    static constexpr glm::vec3 kHover{1.0f, 1.0f, 1.0f};           ///< the model edge a click would link to
    static constexpr glm::vec3 kPending{1.0f, 0.3f, 1.0f};         ///< the segment drawn, not linked yet
    static constexpr glm::vec3 kUnsolved{1.0f, 0.6f, 0.1f};        ///< a mark the last solve did not see
    static constexpr glm::vec3 kGood{0.2f, 0.95f, 0.3f};           ///< residual <= kGoodResidual_px
    static constexpr glm::vec3 kFair{1.0f, 0.95f, 0.2f};           ///< residual up to the distrust threshold
    static constexpr glm::vec3 kDistrusted{1.0f, 0.15f, 0.15f};    ///< the solver distrusts it (a wrong link?)
    static constexpr double kGoodResidual_px = 1.0;
};

class MarkSession {
public:
    static constexpr double kLinkRadius_px = 10.0;   ///< screen pixels: how near a click must be to an edge
    static constexpr double kClickSlop_px = 3.0;     ///< screen pixels a press may move and still be a click
    static constexpr double kHiddenPenalty_px = 2.0; ///< screen pixels a model edge facing away counts as farther
    static constexpr double kZoomStep = 1.25;

    /// Starts from `project`'s parameters and photo `photo`'s starting pose (the solver's:
    /// from its edges, else its guess). \throws cw::Error when the photo has no pose.
    MarkSession(photomodel::Project project, int photo, glm::ivec2 photo_px, glm::ivec2 window_px);

    void fit(glm::ivec2 window_px);
    MarkOutcome handle(const render::InputEvent& event);

    /// The project with the marks as they are now (every photo's edges, this photo's edited).
    const photomodel::Project& project() const noexcept { return m_project; }
    /// Whether the marks differ from those the project started with.
    bool edited() const noexcept;
    const PhotoViewTransform& view() const noexcept { return m_view; }
    bool drawing() const noexcept { return m_drawing; }
    /// The segment drawn and not linked yet (photo pixels).
    const std::optional<std::array<glm::dvec2, 2>>& pending_px() const noexcept { return m_pending_px; }
    /// The model edge under the pointer (index into modelEdges()), -1: none.
    int hoveredEdge() const noexcept { return m_hover; }
    /// The selected mark (index into project().edges), -1: none.
    int selectedMark() const noexcept { return m_selected; }
    const std::vector<photomodel::ProjectedEdge>& modelEdges() const noexcept { return m_modelEdges; }
    /// Per mark (index into project().edges): its residual after the last solve; nullopt when the
    /// last solve did not include it (or there was none).
    const std::vector<std::optional<double>>& residuals_px() const noexcept { return m_residual_px; }
    /// What the last action did (a link, a solve's summary, the solver's one-line error).
    const std::string& message() const noexcept { return m_message; }

    /// The overlay to draw: model edges, marks coloured by residual, the pending segment.
    std::vector<render::OverlayPolyline> overlay() const;
    /// One line: the last solve's RMS, what the pointer is on, the keys.
    std::string status() const;

private:
    struct Marks {
        std::vector<photomodel::EdgeObservation> edges;
        std::vector<std::optional<double>> residual_px;
        std::vector<bool> distrusted;
        std::optional<std::array<glm::dvec2, 2>> pending_px;
        int selected = -1;
    };

    MarkOutcome key(int code);
    void press(int button, glm::dvec2 cursor_px);
    void release(glm::dvec2 cursor_px);
    void move(glm::dvec2 cursor_px);
    void click(glm::dvec2 cursor_px);
    void solve();
    void removeSelected();
    void remember();
    Marks marks() const;
    int nearestModelEdge(glm::dvec2 cursor_px) const;
    int nearestMark(glm::dvec2 cursor_px) const;
    glm::dvec2 clamped(glm::dvec2 image_px) const;

    photomodel::Project m_project;
    std::vector<photomodel::EdgeObservation> m_startEdges;
    int m_photo;
    glm::ivec2 m_photo_px, m_window_px;
    PhotoViewTransform m_view;
    std::vector<double> m_params;
    photomodel::PhotoPose m_pose;
    std::vector<photomodel::ProjectedEdge> m_modelEdges;
    std::vector<std::optional<double>> m_residual_px;
    std::vector<bool> m_distrusted;
    std::optional<std::array<glm::dvec2, 2>> m_pending_px;
    std::vector<Marks> m_undo;
    std::optional<double> m_solvedRms_px, m_solvedPhotoRms_px;
    int m_hover = -1, m_selected = -1;
    bool m_pressed = false, m_drawing = false, m_panning = false;
    glm::dvec2 m_pressAt_px{0.0}, m_lastCursor_px{0.0};
    std::string m_message;
};

}  // namespace cw::app
