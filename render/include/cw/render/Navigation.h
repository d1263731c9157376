#pragma once
/// \file
/// CPU-side navigation: fly, walk and giant mode, turned into the one navigation transform
/// `T_wall_city` (DESIGN.md "Frames and units"). Screens, heads, eyes and the eye separation stay
/// physical; only T_wall_city moves, turns and (in giant mode) scales the city.
///
/// Conventions (city frame: x east, y north, z up, metres):
///  - yaw is a compass heading: yaw 0 looks north (+y), positive yaw turns clockwise seen from
///    above, toward east: yaw +90 degrees looks east (+x), -90 west, 180 south.
///  - pitch is the elevation of the view direction: 0 level, positive looks up, negative down,
///    clamped to [-kMaxPitch_rad, kMaxPitch_rad] (89 degrees).
///  - the view direction is viewDirection_city(): (sin yaw cos pitch, cos yaw cos pitch, sin pitch).
///  - the camera's right axis is horizontal, (cos yaw, -sin yaw, 0); its up axis is right x forward.
/// Angles are radians in code and degrees only in text (the `--camera` option, camera path files).
///
/// CPU only, no GL; plain values, not thread-safe (one Navigator per render thread).
///
///     Navigator navigator;
///     navigator.setPose(*parseCameraPose("0,-500,120,0,-15", error));
///     while (running) {
///         navigator.update(inputFromDevices(), frameDt_s, ground);  // ground: x, y -> z (0 if flat)
///         const glm::dmat4 T_wall_city = navigator.T_wall_city(desktopHead());
///         for (const EyeView& eye : stereoViews(screen, desktopHead(), ipd_m, mode, near_m, far_m))
///             draw(eye.projection * viewOfCity(eye, T_wall_city));
///     }

#include <functional>
#include <numbers>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include <cw/core/Angles.h>
#include <cw/render/StereoViews.h>

namespace cw::render {

/// The eye height of walk mode above the ground, metres: an adult standing.
inline constexpr double kWalkEyeHeight_m = 1.7;

/// Pitch limit (89 degrees): at +-90 the view direction would be parallel to up and yaw undefined.
inline constexpr double kMaxPitch_rad = radiansFromDegrees(89.0);

/// The range of the giant factor G (how many times the user is enlarged in giant mode).
inline constexpr double kMinGiantFactor = 1.0;
inline constexpr double kMaxGiantFactor = 10000.0;

/// Where the user is in the city: the city-frame position that the head-tracking origin (on the
/// desktop: the fixed desktopHead()) is mapped to, and where it looks.
struct CameraPose {
    glm::dvec3 position_city_m{0.0};  ///< city frame, metres
    double yaw_rad = 0.0;    ///< compass heading: 0 north (+y), +pi/2 east (+x); see the file comment
    double pitch_rad = 0.0;  ///< elevation: 0 level, positive up, within [-kMaxPitch_rad, kMaxPitch_rad]
};

/// The unit view direction of a yaw and pitch in the city frame:
/// (sin yaw cos pitch, cos yaw cos pitch, sin pitch).
glm::dvec3 viewDirection_city(double yaw_rad, double pitch_rad) noexcept;

/// Parses the `--camera` text "x,y,z,yaw,pitch": position in city metres, yaw and pitch in
/// DEGREES (converted to radians; yaw wrapped to (-180, 180]). Spaces around values are allowed.
/// Throws cw::Error with a one-line message naming the offending value (e.g. "camera pose '...': yaw
/// 'abc' is not a finite number ...") when there are not exactly five values, one is not a finite
/// number, or |pitch| exceeds 89 degrees.
CameraPose parseCameraPose(std::string_view text);

/// How input moves the user.
enum class NavigationMode {
    Fly,    ///< free flight along the view direction, speed growing with the height above ground
    Walk,   ///< horizontal, eye exactly kWalkEyeHeight_m above the ground, walking/jogging speed
    Giant,  ///< the user enlarged G times over a table-top city (T_wall_city scaled by 1 / G)
};

/// "fly", "walk", "giant"; throws cw::Error naming the value and the accepted ones otherwise.
NavigationMode parseNavigationMode(std::string_view text);

/// The name parseNavigationMode() reads back.
std::string_view toString(NavigationMode mode) noexcept;

/// One frame's device-neutral navigation input; the app maps keys, mouse and SpaceMouse to it.
/// Axes are relative to the camera: forward along the view direction (horizontal in walk and
/// giant mode), right along the camera's horizontal right axis, up along city +z.
struct NavigationInput {
    double forward = 0.0;  ///< [-1, 1]: +1 full speed forward, -1 backward
    double right = 0.0;    ///< [-1, 1]: +1 strafe right, -1 left
    double up = 0.0;       ///< [-1, 1]: fly: climb (+) / sink (-); giant: grow (+) / shrink (-); walk: ignored
    /// Turns applied once this frame, whatever dt (mouse motion), radians: yaw + turns right
    /// (clockwise from above), pitch + looks up.
    double yawDelta_rad = 0.0;
    double pitchDelta_rad = 0.0;
    /// Turn rates, multiplied by dt (keys, SpaceMouse twist/tilt), radians per second; same signs.
    double yawRate_radps = 0.0;
    double pitchRate_radps = 0.0;
    /// Fly and giant: NavigationSettings::boostFactor times faster; walk: jog instead of walk.
    bool boost = false;
    /// Giant mode zoom, in scroll-wheel steps: each +1 zooms in (G divided by
    /// NavigationSettings::zoomStepFactor, the city looks bigger), each -1 zooms out. Fractional
    /// steps (smooth scrolling) are fine. Ignored in fly and walk.
    double zoomInSteps = 0.0;
};

/// Tuning of Navigator. Speeds are city metres per second unless named physical.
struct NavigationSettings {
    /// Fly speed = max(flyMinSpeed_mps, flySpeedPerHeight_per_s * height above ground): 5 m/s
    /// near the ground, 500 m/s at 1 km, so a city is crossed in seconds from high up.
    double flyMinSpeed_mps = 5.0;
    double flySpeedPerHeight_per_s = 0.5;
    /// Fly mode never goes lower than this above the ground, metres.
    double flyMinClearance_m = 0.5;
    /// Walk mode speed, and with boost the jogging speed.
    double walkSpeed_mps = 1.4;
    double jogSpeed_mps = 4.0;
    /// Fly and giant mode speed factor while NavigationInput::boost is held.
    double boostFactor = 4.0;
    /// Time constant of the velocity filter: after the input changes, the velocity is 63 % of the
    /// way to its new target after one time constant, 98 % after four. 0: no smoothing.
    double velocityTimeConstant_s = 0.2;
    /// G when giant mode is first entered (later entries keep the last G), in
    /// [kMinGiantFactor, kMaxGiantFactor].
    double giantFactor = 100.0;
    /// The giant's physical eye height over the table-top city, metres: the eye is
    /// G * giantEyeHeight_m city metres above the ground under it. With the head-tracking origin at
    /// this height above the physical floor and giantPitch_rad = 0, the city ground lies on the floor.
    double giantEyeHeight_m = kWalkEyeHeight_m;
    /// The pitch set when giant mode is entered: looking down onto the table. About -45 degrees
    /// suits a desktop monitor; 0 suits a head-tracked wall where the user looks down physically.
    double giantPitch_rad = radiansFromDegrees(-45.0);
    /// The giant's walking speed, physical metres per second: G * this in city metres.
    double giantWalkSpeed_mps = 1.4;
    /// G factor per zoom step (NavigationInput::zoomInSteps).
    double zoomStepFactor = 1.25;
    /// Growth rate of G at full NavigationInput::up in giant mode: d ln G / dt, per second.
    double giantGrowRate_per_s = 1.0;
    /// Time constant with which G follows its zoom target (the zoom is smooth, not stepped), seconds.
    double zoomTimeConstant_s = 0.15;
};

/// Height of the ground (city z, metres) at city (x, y); `[](double, double) { return 0.0; }` for
/// a flat scene. Called a few times per update(); it must not be empty.
using GroundHeight = std::function<double(double x_m, double y_m)>;

/// The user's navigation state: mode, camera pose in the city, giant factor and the smoothed
/// velocity. update() once per frame, then T_wall_city() for the view.
///
/// Smoothing is frame-rate independent: the velocity follows its target (from the input) through
/// a first-order exponential filter that is integrated exactly over dt, position included, so one
/// update of 1/30 s gives the same pose as two of 1/60 s (exactly while the target velocity is
/// constant, e.g. level flight; to rounding plus a tiny term when the fly speed changes with
/// height within the frame). The giant factor follows its target the same way in log space.
class Navigator {
public:
    /// Fly mode at the default pose (city origin, looking north, level). Settings out of range
    /// (non-finite, negative speeds, ...) are replaced by their defaults.
    explicit Navigator(const NavigationSettings& settings = {});

    /// Advances one frame of dt_s seconds (frame time, > 0; a non-finite or non-positive dt applies
    /// the *Delta turns only). Turns first, then moves with the filtered velocity, then applies the
    /// mode's height rule: walk puts the eye exactly kWalkEyeHeight_m above ground(x, y), giant
    /// exactly G * giantEyeHeight_m, fly keeps at least flyMinClearance_m. Non-finite input
    /// values count as 0; axes are clamped to [-1, 1].
    void update(const NavigationInput& input, double dt_s, const GroundHeight& ground);

    /// Maps the city so that the camera pose coincides with `origin` (the head-tracking origin,
    /// or desktopHead() on the desktop), wall frame:
    ///  - the camera position goes to origin.position_wall_m,
    ///  - the view direction to origin's -z axis, the camera's horizontal right axis to origin's +x,
    ///    so city up (+z) goes to origin's +y at zero pitch,
    ///  - city lengths are scaled by worldScale() (1 in fly and walk, 1 / G in giant) about the camera.
    /// T_wall_city = T(origin) * R_wall_origin * S(worldScale()) * R_camera_city * T(-camera position),
    /// with R_camera_city rows (right, up, -forward). Use a fixed origin, not the live tracked head:
    /// head motion then stays 1:1 physical in every mode.
    glm::dmat4 T_wall_city(const HeadPose& origin) const noexcept;

    /// Wall metres per city metre: 1 in fly and walk, 1 / G in giant mode (= uniformScale() of T_wall_city()).
    double worldScale() const noexcept;

    /// G in giant mode (the smoothed, displayed value), 1 in fly and walk.
    double giantFactor() const noexcept;

    /// The eye separation in city metres: ipd_m (physical) / worldScale(). For LOA, culling and
    /// comfort heuristics that work in the city; the views themselves keep ipd_m physical.
    double eyeSeparation_city_m(double ipd_m) const noexcept { return ipd_m / worldScale(); }

    /// A near plane chosen in physical wall metres, in city metres: near_wall_m / worldScale()
    /// (G times larger in giant mode). stereoViews() keeps taking near_m in wall metres; a far
    /// plane wanted in city metres is far_city_m * worldScale() in wall metres.
    double nearPlane_city_m(double near_wall_m) const noexcept { return near_wall_m / worldScale(); }

    /// Height of the camera above the ground under it, city metres (>= 0): for autoLoa().
    double heightAboveGround_m(const GroundHeight& ground) const;

    CameraPose pose() const noexcept { return m_pose; }

    /// Jumps to `pose` (pitch clamped, yaw wrapped to (-pi, pi]) and stops all motion. Walk and
    /// giant mode apply their height rule to z at the next update().
    void setPose(const CameraPose& pose) noexcept;

    NavigationMode mode() const noexcept { return m_mode; }

    /// Switches mode and stops all motion, keeping the viewed place:
    ///  - walk: same x, y, yaw and pitch; z snaps to kWalkEyeHeight_m above the ground;
    ///  - giant: same x, y and yaw, so the ground point under the user stays under the user; G is
    ///    the last giant factor (NavigationSettings::giantFactor at first), z = ground +
    ///    G * giantEyeHeight_m, pitch = giantPitch_rad;
    ///  - fly: the same pose (from giant: same eye point and direction, now at scale 1).
    void setMode(NavigationMode mode, const GroundHeight& ground);

    /// Sets the giant factor at once (no smoothing), clamped to [kMinGiantFactor, kMaxGiantFactor];
    /// used by giant mode now or when it is next entered.
    void setGiantFactor(double giantFactor) noexcept;

    /// The filtered velocity, city frame, metres per second.
    glm::dvec3 velocity_city_mps() const noexcept { return m_velocity_city_mps; }

    const NavigationSettings& settings() const noexcept { return m_settings; }

private:
    void applyHeightRule(const GroundHeight& ground);

    NavigationSettings m_settings;
    NavigationMode m_mode = NavigationMode::Fly;
    CameraPose m_pose;
    glm::dvec3 m_velocity_city_mps{0.0};
    double m_logGiant = 0.0;        // ln G, smoothed (what is shown)
    double m_logGiantTarget = 0.0;  // ln G the zoom input asks for
};

}  // namespace cw::render
