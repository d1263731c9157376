#pragma once
/// \file
/// Which level of abstraction (LOA as in scene::SceneFile.h: LOA 0 is the city as it is, LOA 1 the most
/// detailed abstraction) to show
/// for the camera's height above the ground, and the timed cross-fade between two LOAs.
///
/// The scene shows one LOA at a time; a change cross-fades over LoaBlend's duration. The renderer
/// draws from() with opacity 1 - t() and to() with opacity t() (screen-door dither), or only to()
/// when !blending().
///
///     LoaBlend blend(autoLoa(navigator.heightAboveGround_m(ground), levels));
///     while (running) {
///         blend.request(autoLoa(navigator.heightAboveGround_m(ground), levels, blend.to()));
///         blend.update(frameDt_s);
///         if (blend.blending()) { draw(blend.from(), 1.0 - blend.t()); draw(blend.to(), blend.t()); }
///         else draw(blend.to(), 1.0);
///     }
///
/// CPU only; plain values, not thread-safe.

#include <cstdint>
#include <optional>
#include <span>

namespace cw::render {

/// Heights at which autoLoa() switches: LOA 0 (street level, walking and low flight) below
/// loa0Ceiling_m, LOA 1 below firstSwitch_m, and each next switch `ratio` times higher. With the
/// defaults: LOA 0 below 80 m, LOA 1 from 80 m, LOA 2 from 300 m, LOA 3 from 750 m, LOA 4 from
/// 1875 m, LOA 5 from 4688 m, ...
struct LoaThresholds {
    double loa0Ceiling_m = 80.0;   ///< height of the switch from LOA 0 to LOA 1 (> 0, < firstSwitch_m)
    double firstSwitch_m = 300.0;  ///< height of the switch from LOA 1 to LOA 2, metres (> 0)
    double ratio = 2.5;            ///< each further switch is this many times higher (> 1)
    /// Relative hysteresis band: the level shown stays until the height leaves its own range
    /// widened by this factor on both sides (switch up at threshold * (1 + hysteresis), back down
    /// at threshold / (1 + hysteresis): 345 m and 261 m about the 300 m switch). >= 0.
    double hysteresis = 0.15;
};

/// The height above ground (metres) at which LOA `level` gives way to LOA `level + 1`:
/// firstSwitch_m * ratio^(level - 1), for level >= 1; loa0Ceiling_m for level 0. Invalid thresholds
/// (not finite, firstSwitch_m <= 0, ratio <= 1, hysteresis < 0, loa0Ceiling_m outside (0,
/// firstSwitch_m)) are replaced by the defaults (a ceiling by at most half of firstSwitch_m).
double loaSwitchHeight_m(std::uint32_t level, const LoaThresholds& thresholds = {}) noexcept;

/// The LOA to show at `heightAboveGround_m` among the available `levels` (any order): the ideal
/// level for the height (the number of switch heights at or below it), or the most detailed available level not coarser than that, or the most detailed
/// available level if all are coarser. When `current` is one of `levels`, it is kept while the
/// height stays within its range widened by the hysteresis, so hovering at a switch height does not
/// flip. A negative or non-finite height counts as 0 (non-finite keeps a valid `current`).
/// 0 if `levels` is empty.
std::uint32_t autoLoa(double heightAboveGround_m, std::span<const std::uint32_t> levels,
                      std::optional<std::uint32_t> current = std::nullopt,
                      const LoaThresholds& thresholds = {}) noexcept;

/// The default cross-fade time between two LOAs, seconds.
inline constexpr double kDefaultLoaBlendDuration_s = 0.6;

/// A timed cross-fade between LOAs, shown one at a time.
///
/// request(level) starts a blend from the level shown to `level` over blendDuration_s; t() eases
/// with smoothstep (zero speed at both ends). Requests during a blend never make any level's
/// opacity jump:
///  - requesting to() again changes nothing;
///  - requesting from() reverses the blend from where it is (t() continues from 1 - t());
///  - requesting a third level first finishes the fade toward the currently dominant level (the one
///    with opacity >= 0.5, reversing if that is from()), and then blends from it to the new level;
///    until then the new level is pending() (a later request replaces it).
/// Time left over when a blend ends in update() runs on into the pending blend, so the timing is
/// frame-rate independent.
class LoaBlend {
public:
    /// Showing `level` alone. blendDuration_s <= 0 (or not finite) switches at once on request().
    explicit LoaBlend(std::uint32_t level = 1, double blendDuration_s = kDefaultLoaBlendDuration_s) noexcept;

    /// Asks to show `level`; see the class comment.
    void request(std::uint32_t level) noexcept;

    /// Advances the blend by dt_s seconds (<= 0 or non-finite: no change).
    void update(double dt_s) noexcept;

    /// Shows `level` alone at once, dropping any blend and pending request (teleports, first frame).
    void jumpTo(std::uint32_t level) noexcept;

    /// The level fading out (opacity 1 - t()); equals to() when not blending.
    std::uint32_t from() const noexcept { return m_from; }
    /// The level fading in (opacity t()), or the one shown when not blending.
    std::uint32_t to() const noexcept { return m_to; }
    /// Eased blend parameter in [0, 1]: smoothstep(elapsed / duration); 1 when not blending.
    double t() const noexcept;
    /// Whether two levels are drawn (from() != to()).
    bool blending() const noexcept { return m_from != m_to; }
    /// The level requested to follow the current blend, if any.
    std::optional<std::uint32_t> pending() const noexcept { return m_pending; }
    /// How opaque `level` is drawn now: 1 - t() for from(), t() for to(), 1 for the level shown
    /// when not blending, 0 for any other.
    double opacity(std::uint32_t level) const noexcept;

    double blendDuration_s() const noexcept { return m_duration_s; }

private:
    void start(std::uint32_t level) noexcept;
    void reverse() noexcept;

    std::uint32_t m_from;
    std::uint32_t m_to;
    double m_progress = 1.0;  // linear elapsed / duration in [0, 1]
    double m_duration_s;
    std::optional<std::uint32_t> m_pending;
};

}  // namespace cw::render
