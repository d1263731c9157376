#include "ViewSession.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace cw::app {

render::CameraPose overviewPose(const glm::dvec3& centre_m, double radius_m) {
    const double radius = std::max(radius_m, 50.0);
    render::CameraPose pose;
    pose.position_city_m = centre_m + glm::dvec3(0.0, -1.1 * radius, 0.55 * radius);
    pose.yaw_rad = 0.0;                       // looking north
    pose.pitch_rad = -std::atan2(0.55, 1.1);  // at the centre's ground
    return pose;
}

namespace {

/// The screen's width over the head's distance to its plane: what comfort stereo's disparity
/// fractions refer to.
double widthPerDistance(const render::Screen& screen, const render::HeadPose& head) {
    const render::ScreenBasis basis = render::screenBasis(screen);
    const double distance_m = glm::dot(head.position_wall_m - screen.pa_m, basis.normal);
    return basis.width_m / std::max(distance_m, render::kMinEyeToScreen_m);
}

}  // namespace

ViewSession::ViewSession(const scene::SceneFile& scene, const ViewSettings& settings, render::GroundHeight ground)
    : m_settings(settings), m_ground(std::move(ground)), m_landmarks(scene.dynamicLandmarks()),
      m_landmarkTable(scene.dynamicLandmarks()),
      m_comfort(settings.disparityBudget, widthPerDistance(render::desktopScreen(16, 9), render::desktopHead())) {
    for (const scene::SceneDynamicLandmark& landmark : m_landmarkTable) m_landmarkLabels.push_back(scene.label(landmark));
    for (const scene::SceneLoa& loa : scene.loas()) m_levels.push_back(loa.level);
    std::sort(m_levels.begin(), m_levels.end());
    if (m_levels.empty()) m_levels.push_back(1);
    if (m_settings.fixedLoa) m_settings.fixedLoa = std::clamp(*m_settings.fixedLoa, m_levels.front(), m_levels.back());
    m_loaBlend = render::LoaBlend(m_settings.fixedLoa.value_or(m_levels.front()));
    m_navigator.setMode(m_settings.mode, m_ground);
}

void ViewSession::setWall(std::vector<render::Screen> screens, const render::HeadPose& origin) {
    if (!screens.empty()) m_screens = std::move(screens);
    m_origin = origin;
    m_head = origin;
    m_comfort.setWidthPerDistance(widthPerDistance(m_screens.front(), m_origin));
}

void ViewSession::setComfort(bool on) {
    if (on && !m_settings.comfort) {
        m_comfort.reset();
        guessComfort();
    }
    m_settings.comfort = on;
}

void ViewSession::measureDepth(const render::DepthImage& depth) {
    const std::optional<render::DepthSpan> span_wall = render::measureDepthSpan(depth);
    m_measuredSpan_city = span_wall ? std::optional(render::scaledSpan(*span_wall, m_navigator.worldScale())) : std::nullopt;
}

void ViewSession::guessComfort() {
    // Until a frame's depth arrives: the ground straight ahead, or far off when looking level,
    // and the nearest geometry as near as the ground under the eye.
    const double height_m = std::max(m_navigator.heightAboveGround_m(m_ground), 1.0);
    const double down = -std::sin(m_navigator.pose().pitch_rad);
    const double focus_m = down > 0.05 ? height_m / down : 20.0 * height_m;
    m_comfort.guess(focus_m, std::min(height_m, focus_m));
}

glm::dvec3 ViewSession::eye_city_m() const {
    const glm::dmat4 T_city_wall = glm::inverse(m_navigator.T_wall_city(m_origin));
    return glm::dvec3(T_city_wall * glm::dvec4(m_head.position_wall_m, 1.0));
}

std::optional<std::size_t> ViewSession::landmarkAt(glm::dvec2 onScreen01) const {
    const render::Screen& screen = m_screens.front();
    const glm::dvec3 onScreen_wall = screen.pa_m + onScreen01.x * (screen.pb_m - screen.pa_m) + onScreen01.y * (screen.pc_m - screen.pa_m);
    const glm::dmat4 T_city_wall = glm::inverse(m_navigator.T_wall_city(m_origin));
    const glm::dvec3 eye_city = glm::dvec3(T_city_wall * glm::dvec4(m_head.position_wall_m, 1.0));
    const glm::dvec3 direction_city = glm::dvec3(T_city_wall * glm::dvec4(onScreen_wall - m_head.position_wall_m, 0.0));
    // At LOA 0 nothing is enlarged or displaced: the table's own sizes.
    const bool cityAsItIs = m_loaBlend.from() == 0 && m_loaBlend.to() == 0;
    return render::landmarkOnRay(eye_city, direction_city, m_landmarkTable,
                                 cityAsItIs ? std::span<const render::LandmarkInstance>{} : m_landmarks.instances());
}

std::uint32_t ViewSession::wantedLoa() const {
    if (m_settings.fixedLoa) return *m_settings.fixedLoa;
    return render::autoLoa(m_navigator.heightAboveGround_m(m_ground), m_levels, m_loaBlend.to());
}

void ViewSession::jumpTo(const render::CameraPose& pose) {
    m_navigator.setPose(pose);
    m_navigator.update({}, 0.0, m_ground);  // applies the mode's height rule
    m_loaBlend.jumpTo(wantedLoa());
    m_landmarks.settle(eye_city_m());
    m_comfort.reset();
    m_measuredSpan_city.reset();
    guessComfort();
}

render::FrameView ViewSession::advance(const render::NavigationInput& input, double dt_s) {
    m_navigator.update(input, dt_s, m_ground);
    m_loaBlend.request(wantedLoa());
    m_loaBlend.update(dt_s);
    m_landmarks.update(eye_city_m(), dt_s);
    if (!m_comfort.measured()) guessComfort();
    m_comfort.update(m_measuredSpan_city, dt_s);
    m_measuredSpan_city.reset();
    return frameView(0);
}

render::FrameView ViewSession::advanceTo(const render::CameraPose& pose, double dt_s) {
    m_navigator.setPose(pose);
    return advance({}, dt_s);
}

void ViewSession::setFixedLoa(std::optional<std::uint32_t> level) {
    if (level) level = std::clamp(*level, m_levels.front(), m_levels.back());
    m_settings.fixedLoa = level;
}

void ViewSession::setMode(render::NavigationMode mode) {
    m_settings.mode = mode;
    m_navigator.setMode(mode, m_ground);
}

FrameState ViewSession::frameState(std::uint64_t frame, double time_s, std::uint32_t effects, std::string status) const {
    FrameState state;
    state.frame = frame;
    state.time_s = time_s;
    state.T_wall_city = m_navigator.T_wall_city(m_origin);
    state.head = m_head;
    state.ipd_m = m_settings.ipd_m;
    state.near_wall_m = m_settings.near_wall_m;
    state.stereo = m_settings.stereo;
    state.loaTo = m_loaBlend.to();
    state.loaFrom = m_loaBlend.blending() ? m_loaBlend.from() : state.loaTo;
    state.loaBlend = m_loaBlend.blending() ? static_cast<float>(m_loaBlend.t()) : 0.0f;
    state.effects = effects;
    if (m_settings.comfort) {
        state.comfort = true;
        state.comfortEyeSeparation_city_m = m_comfort.rig().eyeSeparation;
        state.comfortFocus_city_m = m_comfort.rig().focus;
    }
    if (m_pointer) {
        if (const std::optional<std::size_t> pointed = landmarkAt(*m_pointer)) state.pointedLandmark = static_cast<std::int32_t>(*pointed);
    }
    status.resize(std::min(status.size(), FrameState::kStatusBytes - 1));
    state.status = std::move(status);
    // LOA 0 is the city as it is: nothing there is exaggerated, so no landmark grows and no clip
    // zone cuts its buildings open (a blend with LOA 1 shows LOA 1's landmarks growing).
    if (state.loaFrom == 0 && state.loaTo == 0) return state;
    for (const render::LandmarkInstance& l : m_landmarks.instances())
        state.landmarks.push_back({{l.offset_m[0], l.offset_m[1]}, l.scale, l.radius_m, {l.clipCentre_m[0], l.clipCentre_m[1]}, l.distance_m});
    return state;
}

render::FrameView ViewSession::frameView(std::size_t screen) const {
    // The state's landmarks are the layout's own instances: the view may point at those, which the
    // session holds, instead of at a copy that would die with the state.
    const FrameState state = frameState(0, 0.0);
    render::FrameView view = frameViewOf(state, m_screens[std::min(screen, m_screens.size() - 1)], screen,
                                         state.landmarks.empty() ? std::span<const render::LandmarkInstance>{} : m_landmarks.instances(),
                                         m_landmarkLabels);
    view.statusText = {};  // pointed into the state
    return view;
}

}  // namespace cw::app
