#pragma once
// What the viewer shows, frame by frame, independent of where the frames go (a window, PNG files,
// a benchmark): navigation, the LOA shown (fixed or from the camera height, blended), and the
// dynamic landmark layout, turned into the renderer's FrameView for each physical screen of the
// wall as seen from the (fixed or tracked) head, with the physical eyes or comfort stereo's
// (render/ComfortStereo.h), which it eases from the depth the frames show.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <cw/render/ComfortStereo.h>
#include <cw/render/DynamicLandmarks.h>
#include <cw/render/LoaSelection.h>
#include <cw/render/Navigation.h>
#include <cw/render/Renderer.h>
#include <cw/scene/SceneFile.h>
#include <cw/render/StereoViews.h>

#include "FrameState.h"

namespace cw::app {

struct ViewSettings {
    render::StereoMode stereo = render::StereoMode::Mono;
    render::NavigationMode mode = render::NavigationMode::Fly;
    std::optional<std::uint32_t> fixedLoa;     ///< std::nullopt: chosen from the camera height
    double ipd_m = render::kDefaultIpd_m;      ///< physical eye separation
    /// Physical near plane: 5 cm in front of the eye, so a head close to the wall still sees it;
    /// the far plane is at infinity (reversed Z).
    double near_wall_m = 0.05;
    /// Comfort stereo (render/ComfortStereo.h) instead of the physical eyes. `citywall view` turns
    /// it on without a wall file; a wall opts in with "comfort": true. Off, the projection and
    /// eye separation are exactly the physical ones.
    bool comfort = false;
    render::DisparityBudget disparityBudget;  ///< what comfort stereo keeps the disparity within
};

/// Where the viewer looks first when no --camera is given: from the south, above the scene's
/// edge, down toward its centre, so the whole city and its tallest landmarks are in view.
render::CameraPose overviewPose(const glm::dvec3& centre_m, double radius_m);

class ViewSession {
public:
    /// scene must outlive the session (its landmark table and labels are read from it, the LOA list once).
    ViewSession(const scene::SceneFile& scene, const ViewSettings& settings, render::GroundHeight ground);

    /// The physical screens (wall frame) and the tracking origin: the head pose that navigation
    /// maps the camera onto (the wall's default head). A tracked head moves physically from there,
    /// 1:1 in every mode. Also makes the origin the current head.
    void setWall(std::vector<render::Screen> screens, const render::HeadPose& origin);
    /// One screen seen from a fixed head (the desktop): setWall({screen}, head).
    void setScreen(const render::Screen& screen, const render::HeadPose& head) { setWall({screen}, head); }
    /// The head this frame (tracked, filtered), wall frame.
    void setHead(const render::HeadPose& head) { m_head = head; }
    const render::HeadPose& head() const noexcept { return m_head; }
    std::size_t screenCount() const noexcept { return m_screens.size(); }

    /// Jumps to `pose`: no easing of navigation, LOA or landmark displacement (first frame, teleports).
    void jumpTo(const render::CameraPose& pose);

    /// Advances one frame of dt_s from device-neutral input and returns what to draw on screen 0.
    render::FrameView advance(const render::NavigationInput& input, double dt_s);

    /// Advances one frame of dt_s with the camera placed at `pose` (camera paths); screen 0's view.
    render::FrameView advanceTo(const render::CameraPose& pose, double dt_s);

    /// What screen `screen` (< screenCount()) shows this frame, from the current head:
    /// frameViewOf(frameState(...), ...), pointing into the session.
    render::FrameView frameView(std::size_t screen) const;

    /// This frame as data (FrameState.h), what every screen is drawn from; `effects` and `status`
    /// are the caller's (the renderer's effects, the trackers' status line).
    FrameState frameState(std::uint64_t frame, double time_s, std::uint32_t effects = 0, std::string status = {}) const;
    /// The screens of the wall, wall frame.
    std::span<const render::Screen> screens() const noexcept { return m_screens; }
    /// The scene's labels of its dynamic landmarks (frameViewOf()'s `labels`).
    std::span<const std::string_view> landmarkLabels() const noexcept { return m_landmarkLabels; }

    /// Comfort stereo on or off from the next frame; turned on, it starts from the next measured depth.
    void setComfort(bool on);
    bool comfort() const noexcept { return m_settings.comfort; }
    /// The depth a frame showed on screen 0 (Renderer::probedDepth()), for the next advance(): the
    /// focus and nearest geometry comfort stereo eases toward. Without one the rig holds (or
    /// follows a guess from the camera height until the first).
    void measureDepth(const render::DepthImage& depth);
    /// The comfort rig (city metres) and its budget; meaningful while comfort() is on.
    const render::ComfortStereo& comfortStereo() const noexcept { return m_comfort; }

    void setFixedLoa(std::optional<std::uint32_t> level);
    std::optional<std::uint32_t> fixedLoa() const noexcept { return m_settings.fixedLoa; }
    void setMode(render::NavigationMode mode);

    render::Navigator& navigator() noexcept { return m_navigator; }
    const render::Navigator& navigator() const noexcept { return m_navigator; }
    const render::LoaBlend& loaBlend() const noexcept { return m_loaBlend; }
    std::span<const std::uint32_t> loaLevels() const noexcept { return m_levels; }
    const ViewSettings& settings() const noexcept { return m_settings; }
    /// The eye (between the eyes) in the city frame, metres.
    glm::dvec3 eye_city_m() const;

    /// Where a pointer (the mouse) is on screen 0, in 0..1 from its lower-left corner, or nullopt:
    /// screen 0's frame view then names the dynamic landmark under it (FrameView::pointedLandmark).
    void setPointer(std::optional<glm::dvec2> onScreen01) noexcept { m_pointer = onScreen01; }
    /// The dynamic landmark (index into the scene's table) seen at `onScreen01` of screen 0 from
    /// the current head, as drawn this frame, or nullopt.
    std::optional<std::size_t> landmarkAt(glm::dvec2 onScreen01) const;

private:
    std::uint32_t wantedLoa() const;
    void guessComfort();

    ViewSettings m_settings;
    render::GroundHeight m_ground;
    render::Navigator m_navigator;
    render::LandmarkLayout m_landmarks;
    std::span<const scene::SceneDynamicLandmark> m_landmarkTable;  ///< the scene's, which outlives the session
    std::vector<std::string_view> m_landmarkLabels;                ///< parallel to it, into the scene's strings
    std::optional<glm::dvec2> m_pointer;
    render::LoaBlend m_loaBlend;
    std::vector<std::uint32_t> m_levels;
    std::vector<render::Screen> m_screens{render::desktopScreen(16, 9)};
    render::HeadPose m_origin = render::desktopHead();
    render::HeadPose m_head = render::desktopHead();
    render::ComfortStereo m_comfort;
    std::optional<render::DepthSpan> m_measuredSpan_city;  ///< for the next advance()
};

}  // namespace cw::app
