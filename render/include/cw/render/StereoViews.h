#pragma once
/// \file
/// Per-eye view and projection for physical screens: Kooima's generalized perspective projection
/// ("Generalized Perspective Projection", Robert Kooima, 2008), eye positions from a head pose, the
/// stereo modes with their viewport layout, and the Dubois red-cyan anaglyph matrices.
///
/// Frames (DESIGN.md): `T_A_B` maps B coordinates into A. Screens, heads and eyes live in the
/// physical *wall* frame, in metres, and never scale; navigation is the single transform
/// `T_wall_city` (rotation, translation, uniform scale) applied after the view, so head-tracked
/// stereo stays right in fly, walk and giant mode alike. The wall frame's axes are whatever the wall
/// file says; the desktop default (desktopScreen()) uses x right, y up, z toward the viewer.
///
/// CPU only: nothing here needs a GL context. Everything is plain values and is safe to call from
/// any thread.
///
///     const Screen screen = desktopScreen(1920, 1080);
///     for (const EyeView& eye : stereoViews(screen, desktopHead(), kDefaultIpd_m, StereoMode::SideBySide,
///                                           0.05, 5000.0)) {
///         const Viewport vp = eyeViewport(StereoMode::SideBySide, eye.eye, 1920, 1080);
///         draw(vp, eye.projection * viewOfCity(eye, T_wall_city));
///     }

#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cw/core/Angles.h>

namespace cw::render {

/// A planar rectangular screen given by three corners, as in Kooima's paper and Equalizer's `wall`.
/// The screen's right axis is pb - pa, its up axis pc - pa, and it is seen from the side its normal
/// (right x up) points to.
struct Screen {
    std::string name;  ///< for error messages and the wall file
    glm::dvec3 pa_m{0.0};  ///< lower-left corner, wall frame, metres
    glm::dvec3 pb_m{0.0};  ///< lower-right corner, wall frame, metres
    glm::dvec3 pc_m{0.0};  ///< upper-left corner, wall frame, metres
};

/// How far pb - pa and pc - pa may be from a right angle: 0.5 degrees. Hand-measured corners of a
/// real wall are good to a few millimetres over metres (about 0.1 degrees); a larger error means a
/// swapped or mistyped corner, which would silently shear every frame.
inline constexpr double kScreenRightAngleTolerance_rad = radiansFromDegrees(0.5);

/// Shorter screen edges than this (1 mm) are degenerate.
inline constexpr double kMinScreenEdge_m = 1e-3;

/// A typical adult interpupillary distance (Dodgson 2004: mean about 63 mm), used when neither the wall file
/// nor the user gives one.
inline constexpr double kDefaultIpd_m = 0.064;

/// std::nullopt for a usable screen, otherwise a message that names the screen and says what is
/// wrong (a corner not finite, an edge shorter than kMinScreenEdge_m, edges not at a right angle
/// within `rightAngleTolerance_rad`).
std::optional<std::string> validateScreen(const Screen& screen,
                                          double rightAngleTolerance_rad = kScreenRightAngleTolerance_rad);

/// The screen's orthonormal basis in the wall frame and its size.
struct ScreenBasis {
    glm::dvec3 right{1.0, 0.0, 0.0};   ///< unit, along pb - pa
    glm::dvec3 up{0.0, 1.0, 0.0};      ///< unit, along pc - pa
    glm::dvec3 normal{0.0, 0.0, 1.0};  ///< unit, right x up: toward the viewer
    double width_m = 0.0;              ///< |pb - pa|
    double height_m = 0.0;             ///< |pc - pa|
};

/// The basis of a screen that passed validateScreen().
ScreenBasis screenBasis(const Screen& screen) noexcept;

/// An off-axis frustum: the screen's extent seen from the eye, scaled onto the near plane, in the
/// eye frame (x along the screen's right, y along its up, looking down -z), metres.
struct Frustum {
    double left_m = 0.0;
    double right_m = 0.0;
    double bottom_m = 0.0;
    double top_m = 0.0;
    double near_m = 0.0;
    double far_m = 0.0;
    /// Distance from the eye to the screen plane, positive when the eye is on the side the screen
    /// faces. At or below zero the eye is on or behind the screen plane and the frustum is
    /// meaningless: offAxisFrustum() then clamps it to kMinEyeToScreen_m so the matrices stay finite.
    double eyeToScreen_m = 0.0;
};

/// The smallest eye-to-screen distance the projection uses (0.1 mm); see Frustum::eyeToScreen_m.
inline constexpr double kMinEyeToScreen_m = 1e-4;

/// Which eye a view is for.
enum class Eye { Mono, Left, Right };

/// One eye's view of one screen.
struct EyeView {
    /// Eye frame to clip space, OpenGL conventions (glm::frustum: NDC x, y, z in [-1, 1]).
    glm::dmat4 projection{1.0};
    /// The view matrix: wall frame to eye frame (rotation onto the screen basis, then the eye at
    /// the origin). The eye frame's axes are the screen's right, up and normal, not the head's:
    /// that is what makes the frustum off-axis instead of tilted.
    glm::dmat4 T_eye_wall{1.0};
    glm::dvec3 eye_wall_m{0.0};  ///< the eye position, wall frame, metres
    Eye eye = Eye::Mono;
    Frustum frustum;             ///< what `projection` was made from (reversedZProjection() takes it)
};

/// Kooima's off-axis frustum for `screen` seen from `eye_wall_m`; near_m and far_m are positive
/// distances along the screen normal (0 < near_m < far_m).
Frustum offAxisFrustum(const Screen& screen, const glm::dvec3& eye_wall_m, double near_m, double far_m) noexcept;

/// Kooima's generalized perspective projection: projection = glm::frustum(offAxisFrustum(...)),
/// T_eye_wall = rotation into the screen basis * translation(-eye_wall_m).
EyeView offAxisView(const Screen& screen, const glm::dvec3& eye_wall_m, double near_m, double far_m,
                    Eye eye = Eye::Mono) noexcept;

/// The projection the renderer draws with: the same off-axis frustum with reversed Z for
/// glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE): depth n / -z_eye, 1 at the near plane falling to 0
/// at infinity (no far plane). Floating-point depth then keeps its precision from a giant's
/// table-top view to the horizon of a city, where a [-1, 1] depth range loses it all near the far plane.
glm::dmat4 reversedZProjection(const Frustum& frustum) noexcept;

/// The view of the city: T_eye_city = T_eye_wall * T_wall_city, where T_wall_city is the
/// navigation transform (rotation, translation, uniform scale). Clip = projection * T_eye_city * p_city.
glm::dmat4 viewOfCity(const EyeView& view, const glm::dmat4& T_wall_city) noexcept;

/// `T_wall_city` scaled by `factor` about the wall-frame point `pivot_wall_m` (giant mode: 1/100
/// makes the city a table-top model around the point under the user). The pivot stays where it
/// is, screens and eyes are untouched, and city distances shrink by `factor` in wall metres.
glm::dmat4 scaledAbout(const glm::dmat4& T_wall_city, const glm::dvec3& pivot_wall_m, double factor) noexcept;

/// The uniform scale of a rotation * uniform scale + translation transform (wall metres per city
/// metre): the length of its first column.
double uniformScale(const glm::dmat4& T_wall_city) noexcept;

/// A head pose in the wall frame. The head's axes are x right, y up, z back (looking down -z), as
/// OpenGL's and OpenXR's are; the eyes lie on its x axis.
struct HeadPose {
    glm::dvec3 position_wall_m{0.0};  ///< between the eyes, wall frame, metres
    glm::dquat R_wall_head{1.0, 0.0, 0.0, 0.0};  ///< unit quaternion (w, x, y, z): head axes in the wall frame
};

/// The eye position in the wall frame: left = head - ipd_m / 2 * head right axis, right = head +
/// ipd_m / 2 * head right axis, mono = the head position. ipd_m is physical and >= 0.
glm::dvec3 eyePosition(const HeadPose& head, Eye eye, double ipd_m) noexcept;

/// How the two eyes reach the user.
enum class StereoMode {
    Mono,        ///< one view from the head position
    SideBySide,  ///< left eye in the left half of the window, right eye in the right half
    TopBottom,   ///< left eye in the top half, right eye in the bottom half
    Anaglyph,    ///< both eyes full size, composed with dubois*Matrix() for red-cyan glasses
    QuadBuffer,  ///< both eyes full size into GL_BACK_LEFT / GL_BACK_RIGHT (GL_STEREO)
};

/// "mono", "side-by-side", "top-bottom", "anaglyph", "quad-buffer"; throws cw::Error naming the value
/// and the accepted ones otherwise.
StereoMode parseStereoMode(std::string_view text);

/// The name parseStereoMode() reads back.
std::string_view toString(StereoMode mode) noexcept;

/// A GL viewport: origin at the lower left of the window, pixels (as glViewport takes it).
struct Viewport {
    int x_px = 0;
    int y_px = 0;
    int width_px = 0;
    int height_px = 0;

    friend bool operator==(const Viewport&, const Viewport&) = default;
};

/// Where `eye` is drawn in a window of width_px x height_px for `mode`. Side-by-side splits the
/// width (an odd pixel goes to the right eye), top-bottom the height (an odd pixel goes to the
/// bottom, right eye); the others use the whole window. The projection does not change with the
/// viewport: it comes from the physical screen, and a side-by-side or top-bottom display stretches
/// each half back over the whole screen.
Viewport eyeViewport(StereoMode mode, Eye eye, int width_px, int height_px) noexcept;

/// The eyes a mode renders: {Mono} for StereoMode::Mono, {Left, Right} for the others (constant
/// tables: nothing is allocated per frame).
std::span<const Eye> eyesOf(StereoMode mode) noexcept;

/// Dubois' least-squares red-cyan anaglyph matrix for the left eye: out_rgb = duboisLeftMatrix() *
/// left_rgb + duboisRightMatrix() * right_rgb, on linear (not sRGB-encoded) colour, then clamped
/// to [0, 1].
glm::mat3 duboisLeftMatrix() noexcept;

/// The right-eye half of the Dubois red-cyan anaglyph; see duboisLeftMatrix().
glm::mat3 duboisRightMatrix() noexcept;

/// The desktop default wall when there is no wall file: a virtual screen 0.6 m wide (a 27-inch
/// monitor) with the window's aspect, its centre at kDesktopEyeHeight_m in a wall frame with x
/// right, y up, z toward the viewer and the origin on the floor below the screen centre. Seen from
/// desktopHead() at 0.7 m (arm's length), the horizontal field of view is 2 atan(0.3 / 0.7) = 46
/// degrees, close to what the monitor really covers, so on-screen disparities match a real desk and
/// stay comfortable. width_px and height_px are the whole window (both eyes' halves together in
/// side-by-side), both > 0.
Screen desktopScreen(int width_px, int height_px);

inline constexpr double kDesktopScreenWidth_m = 0.6;    ///< desktopScreen() width
inline constexpr double kDesktopViewDistance_m = 0.7;   ///< desktopHead() to desktopScreen()
inline constexpr double kDesktopEyeHeight_m = 1.2;      ///< seated eye height, wall frame y

/// The fixed head of the desktop default: kDesktopViewDistance_m in front of the centre of
/// desktopScreen(), at the same height, looking straight at it (head axes = wall axes).
HeadPose desktopHead() noexcept;

/// `screen` scaled by `factor` about the wall-frame point `centre_wall_m`: seen from there it covers
/// the same field of view, its plane `factor` times as far away.
Screen scaledScreen(const Screen& screen, const glm::dvec3& centre_wall_m, double factor);

/// The views `mode` needs of `screen` from `head`: one (Eye::Mono, from the head position) for
/// StereoMode::Mono, otherwise left then right, ipd_m apart along the head's right axis.
/// ipd_m, near_m and far_m are physical wall-frame metres and do not change with navigation.
std::vector<EyeView> stereoViews(const Screen& screen, const HeadPose& head, double ipd_m, StereoMode mode,
                                 double near_m, double far_m);

/// Comfort stereo (ComfortStereo.h) without head tracking: the views of stereoViews() with the
/// eyes `eyeSeparation_m` apart and `screen` scaled about the head (scaledScreen()) so that its
/// plane, where the two eyes' images coincide, lies `zeroParallax_m` in front of the head along
/// the screen's normal. The field of view stays the screen's; a point at depth z (along the
/// normal, from the head) then shows a disparity of eyeSeparation_m * (1 - zeroParallax_m / z)
/// metres on the scaled screen's plane (positive: uncrossed, behind the zero-parallax plane).
/// Wall-frame metres, eyeSeparation_m >= 0, zeroParallax_m > 0; a head on or behind the screen
/// plane gets stereoViews()' views.
std::vector<EyeView> convergedStereoViews(const Screen& screen, const HeadPose& head, double eyeSeparation_m, double zeroParallax_m,
                                          StereoMode mode, double near_m, double far_m);

}  // namespace cw::render
