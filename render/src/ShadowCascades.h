#pragma once
/// \file
/// The CPU side of cascaded shadow maps for a directional sun: where the view depth range is
/// split (the practical split scheme of Zhang et al. 2006, "Parallel-split shadow maps") and the
/// orthographic light volume of each slice, fitted to a bounding sphere of the slice (so its size
/// does not change when the view turns) and snapped to whole shadow-map texels (so edges do not
/// shimmer when the view moves). Plain doubles, no GL: tested in tests/render.

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include <cw/render/StereoViews.h>

namespace cw::render::detail {

/// One eye whose view a cascade must cover: T_eye_city = viewOfCity() (city frame into the eye
/// frame; may scale by uniformScale(T_wall_city)) and its off-axis frustum (eye frame, wall metres).
struct CascadeEye {
    glm::dmat4 T_eye_city{1.0};
    Frustum frustum;
};

struct CascadeSettings {
    int cascades = 2;                             ///< >= 1
    double lambda = 0.7;                          ///< 0: uniform splits, 1: logarithmic
    int mapSize_px = 2048;                        ///< texels along each cascade's edge
    glm::dvec3 towardSun_city{0.0, 0.0, 1.0};     ///< normalised inside; must not be zero
    double near_m = 1.0;                          ///< first view depth shadowed, city metres, > 0
    double far_m = 1000.0;                        ///< last view depth shadowed, city metres, > near_m
    /// Everything that may cast a shadow into the view (city frame): the light volumes reach
    /// back to it along the sun direction.
    glm::dvec3 casterMin_m{0.0};
    glm::dvec3 casterMax_m{0.0};
};

/// One cascade: a slice [near_m, far_m] of view depth (city metres along the eyes' viewing axis)
/// and the light volume that covers it.
struct ShadowCascade {
    double near_m = 0.0;
    double far_m = 0.0;
    glm::dmat4 T_light_city{1.0};   ///< rotation only: light frame (looking down -z toward -sun)
    /// City frame to light clip space: orthographic with depth 0 at the sun side and 1 at the far
    /// side (glClipControl(..., GL_ZERO_TO_ONE), GL_LESS); x, y in [-1, 1] cover the map.
    glm::dmat4 clip_city{1.0};
    double texel_m = 0.0;           ///< edge of one shadow-map texel, city metres
    glm::dvec3 centre_city_m{0.0};  ///< the bounding sphere of the slice (after snapping)
    double radius_m = 0.0;
};

/// The count + 1 split depths from near_m to far_m (first and last exactly those):
/// d_i = lambda * n (f/n)^(i/N) + (1 - lambda) (n + (f - n) i / N).
std::vector<double> practicalSplits(double near_m, double far_m, int count, double lambda);

/// The light frame for a sun direction: x, y span the map, -z points from the sun into the scene.
glm::dmat4 lightFrame(const glm::dvec3& towardSun_city) noexcept;

/// The cascades covering the slices of every eye's frustum (all eyes share the split depths,
/// measured along each eye's own -z axis in city metres: eye depth / uniform scale).
std::vector<ShadowCascade> fitCascades(std::span<const CascadeEye> eyes, const CascadeSettings& settings);
/// The same into `cascades` (cleared first; its storage is kept, so a warm renderer allocates nothing).
void fitCascades(std::span<const CascadeEye> eyes, const CascadeSettings& settings, std::vector<ShadowCascade>& cascades);

/// The shadowed view distance for a camera `height_m` above the ground: three times the
/// height, within [minDistance_m, maxDistance_m].
double shadowDistance_m(double height_m, double minDistance_m = 150.0, double maxDistance_m = 6000.0) noexcept;

}  // namespace cw::render::detail
