#pragma once
// The `derive` op: a normal map and an occlusion/roughness/metalness map from an albedo, for
// photos that come with nothing better (seed 001 §3's "material parameters").

#include <array>

#include "ImageOps.h"

namespace cw::textures::detail {

struct DeriveSettings {
    /// Depth between the albedo's darkest and brightest relief at the feature scale, metres:
    /// mortar joints and window reveals are dark because they are recessed and shaded.
    double relief_m = 0.01;
    /// The largest relief feature (a brick, a stone), metres: brightness varying over longer
    /// distances is lighting or colour, not shape.
    double feature_m = 0.25;
    /// Roughness of the smoothest and of the most textured parts (local contrast at the feature scale).
    std::array<double, 2> roughness{0.55, 0.95};
};

/// Tangent-space normals, OpenGL convention (+X right, +Y up = green), encoded n * 0.5 + 0.5 in
/// RGB, alpha 1, from the height field "brighter is higher" at `px_per_m` (the input's, or the
/// node's for an image that is not rectified). Filters wrap around the edges, so a tiled albedo
/// gives a tiled normal map. Where the albedo is transparent the surface is flat.
Raster deriveNormalMap(const Raster& albedo, double px_per_m, const DeriveSettings& settings);

/// glTF's ORM: R occlusion (recessed parts darker), G roughness, B metalness (0), alpha 1.
Raster deriveOrmMap(const Raster& albedo, double px_per_m, const DeriveSettings& settings);

}  // namespace cw::textures::detail
