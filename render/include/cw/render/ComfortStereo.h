#pragma once
/// \file
/// Comfort stereo for displays without head tracking (issue 17): each frame the zero-parallax
/// plane goes to the focus (the median depth of the centre of the previous frame's depth image)
/// and the eye separation is chosen so that the screen disparity of everything visible stays
/// within a budget of the eye's image width, both eased so that neither ever jumps. Flying from
/// street level to an overview then keeps depth visible at every height (the separation grows with
/// the focus, as Vrui's desktop mode scales it with the navigation), where the physical 64 mm put
/// everything beyond a few metres at nearly the full separation (11 % of a desktop eye's width).
///
/// The disparity of a point at distance z (along the view axis, from the eyes) with eye separation
/// e and the zero-parallax plane at F, on a screen W wide seen from D (convergedStereoViews()):
///
///     disparity / image width = e / (F w) * (1 - F / z),  w = W / D (comfortDisparity())
///
/// negative in front of F (crossed), positive behind it (uncrossed), e / (F w) at infinity. The
/// separation is the largest that keeps the nearest and the farthest geometry within the budget.
///
/// CPU only: plain values, any thread. Distances are in whatever one unit the caller keeps (the
/// viewer uses city metres).
///
///     ComfortStereo comfort(budget, 0.6 / 0.7);
///     // each frame, from the previous frame's depth (wall metres; city metres = wall / scale):
///     const std::optional<DepthSpan> span_wall = measureDepthSpan(renderer.probedDepth());
///     comfort.update(span_wall ? std::optional(scaledSpan(*span_wall, scale)) : std::nullopt, dt_s);
///     views = convergedStereoViews(screen, head, comfort.rig().eyeSeparation * scale,
///                                  comfort.rig().focus * scale, mode, near_m, far_m);

#include <optional>
#include <string_view>

#include <cw/render/DepthImage.h>

namespace cw::render {

/// The screen disparity comfort stereo keeps visible geometry within, as fractions of the eye's
/// image width: `crossed` <= 0 in front of the zero-parallax plane, `uncrossed` >= 0 behind it.
/// The default, -1 % to +2 %, is the usual comfort zone of stereo guidelines (crossed disparity
/// tires more than uncrossed).
struct DisparityBudget {
    double crossed = -0.01;
    double uncrossed = 0.02;

    friend bool operator==(const DisparityBudget&, const DisparityBudget&) = default;
};

/// "MIN,MAX" in percent of the eye's image width ("-1,2"): -10 <= MIN <= 0 <= MAX <= 10, MIN < MAX.
/// \throws cw::Error "disparity budget 'TEXT': ..." otherwise.
DisparityBudget parseDisparityBudget(std::string_view text);

/// What a depth image shows, as distances along the eye's view axis (DepthImage::distanceAt_m()).
struct DepthSpan {
    double focus = 0.0;     ///< the median over the geometry in the central third of width and height
    double nearest = 0.0;   ///< the nearest geometry anywhere in the image
    double farthest = 0.0;  ///< the farthest geometry (not the sky)
};

/// The span of `image` in wall metres. Where less than a tenth of the central region is geometry
/// (the sky above a horizon), the focus is the median of all geometry. std::nullopt for an empty
/// image or one of sky alone.
std::optional<DepthSpan> measureDepthSpan(const DepthImage& image);

/// `span` with every distance divided by `unitsPerDistance` (wall metres to city metres: the
/// navigation's uniform scale).
DepthSpan scaledSpan(const DepthSpan& span, double unitsPerDistance) noexcept;

/// The disparity of a point at `distance`, a fraction of the image width (see the file comment).
/// `widthPerDistance` is w = W / D; infinity gives the limit e / (F w).
double comfortDisparity(double eyeSeparation, double focus, double widthPerDistance, double distance) noexcept;

/// The largest eye separation that keeps every distance from `nearest` to `farthest` within
/// `budget` scaled by kComfortMargin, with zero parallax at `focus` (all > 0; `farthest` may be
/// infinity), and infinity within kComfortMaxInfinityShare of the uncrossed budget. The sky counts
/// as nothing: its gradient changes only with height and carries no horizontal disparity.
double comfortEyeSeparation(const DisparityBudget& budget, double focus, double nearest, double farthest,
                            double widthPerDistance) noexcept;

/// The share of the budget comfort stereo aims at: the depth it measured is the previous frame's
/// and one eye's, and the easing lags behind a fast approach.
inline constexpr double kComfortMargin = 0.85;

/// However shallow the view (a facade seen square on), infinity gets at most this many uncrossed
/// budgets: a turn toward the horizon then needs at most ln 3 / ln kComfortMaxStep = 28 frames to
/// bring the far city back into the budget.
inline constexpr double kComfortMaxInfinityShare = 3.0;

/// Per frame, the eye separation and the focus never change by more than this factor ...
inline constexpr double kComfortMaxStep = 1.04;
/// ... except while catching up with a view that left the rig far behind: the measured focus more
/// than twice as near or as far as the rig's and the rig's disparity beyond twice the budget (a
/// drop from the overview to walking height in a second). Eased still, by at most this factor a
/// frame: 1,000 times less separation in 17 frames instead of 176 of double images.
inline constexpr double kComfortCatchUpStep = 1.5;

/// What the two eyes are this frame: zero parallax at `focus`, the eyes `eyeSeparation` apart.
struct ComfortRig {
    double eyeSeparation = 0.0;
    double focus = 1.0;
};

/// The eased rig from the depth the frames show; see the file comment.
class ComfortStereo {
public:
    /// `widthPerDistance`: the screen's width over the head's distance to it (> 0).
    ComfortStereo(const DisparityBudget& budget, double widthPerDistance) noexcept;

    /// A new screen (a resized window keeps its width; a wall its own).
    void setWidthPerDistance(double widthPerDistance) noexcept { m_widthPerDistance = widthPerDistance; }
    double widthPerDistance() const noexcept { return m_widthPerDistance; }
    const DisparityBudget& budget() const noexcept { return m_budget; }

    /// Forgets the past (a teleport, the first frame): the next measured span is taken as it is.
    void reset() noexcept { m_measured = false; }
    /// Whether a span was measured since reset().
    bool measured() const noexcept { return m_measured; }

    /// Before the first measured span: the rig for a guessed span (from the camera height), taken
    /// as it is. Ignored once a span was measured.
    void guess(double focus, double nearest) noexcept;

    /// One frame of dt_s: eases the focus toward `measured.focus` and the eye separation toward
    /// comfortEyeSeparation() of the eased focus and the measured extremes, in log space (time
    /// constants of 0.3 s for the focus, 0.1 s shrinking and 0.5 s growing the separation, each
    /// step at most kComfortMaxStep, or kComfortCatchUpStep while catching up). The first span
    /// after reset() is taken at once; without a span the rig holds.
    void update(const std::optional<DepthSpan>& measured, double dt_s) noexcept;

    const ComfortRig& rig() const noexcept { return m_rig; }

private:
    DisparityBudget m_budget;
    double m_widthPerDistance = 1.0;
    bool m_measured = false;
    ComfortRig m_rig;
};

}  // namespace cw::render
