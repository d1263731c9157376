#pragma once
/// \file
/// textureModel(): the solved model textured from its own photos (seed 001 §4, issue 15 §3), into
/// one atlas. Every surface gets a chart (a planar face its own rectangle, a cylinder's or cone's
/// side one unrolled strip); every texel of a chart is the world point it stands for, seen in
/// every photo that sees it:
///
/// - visible: in front of the camera, inside the image, facing it, and not hidden by the model
///   itself (a depth map of the model per photo);
/// - weighted by the resolution the photo has there (pixels per metre on the surface: focal
///   length x cos(angle) / distance), raised to the 4th power so that the best view dominates each
///   face and two views blend only where they are nearly as good; and feathered towards the
///   image's border and towards occluding parts of the model, so seams between photos blend
///   instead of stepping;
/// - sampled at the photo's pyramid level that matches the texel (no aliasing from a close photo),
///   in linear light, times the photo's exposure gain: per photo and channel, levelled so that
///   overlapping views agree (median ratios over the overlaps, least squares in log gain, the
///   geometric mean of the gains kept at 1).
///
/// Texels no photo sees (a base on the ground, a face turned away from every photo) are filled from
/// their chart's seen texels (pull-push), or grey where a chart has none; `seen` tells which.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <cw/photomodel/Mesh.h>
#include <cw/photomodel/Project.h>
#include <cw/photomodel/Solver.h>
#include <cw/textures/PhotoPixels.h>

namespace cw::photomodel {

struct TexturingOptions {
    /// The atlas's texel on the model; 0: the resolution the photos give (each surface's best
    /// view, the area-weighted median over the surfaces), coarsened until the atlas fits.
    double texelSize_m = 0.0;
    int maxAtlas_px = 4096;  ///< neither side of the atlas exceeds it
    int roundSegments = 32;  ///< facets around a cylinder or cone (as meshModel())
};

struct PhotoTexturing {
    std::string id;
    glm::dvec3 gain{1.0};  ///< the linear exposure gain applied to its pixels, per channel
    double share = 0.0;    ///< its share of the seen texels' weight: how much of the atlas it gave
};

struct TexturedModel {
    std::vector<ModelMesh> meshes;      ///< one per block, as meshModel(), with `uvs` into the atlas
    int atlasWidth_px = 0, atlasHeight_px = 0;
    std::vector<std::uint8_t> atlasRgba;  ///< sRGB, rows top first, alpha 255
    std::vector<std::uint8_t> seen;       ///< per atlas texel: 255 where a photo saw it, 0 where filled
    double texelSize_m = 0.0;
    std::vector<PhotoTexturing> photos;   ///< in Project::photos order
    /// Per block: the fraction of its surface's texels a photo saw (a child's base, standing on its
    /// parent inside the model, left out; it is filled like every unseen texel).
    std::vector<double> blockSeen;
};

/// Textures `project` at `solution`'s parameters and poses from `photos` (Project::photos order,
/// decoded as textures::loadPhoto does).
/// \throws cw::Error, one line naming the photo, where a photo's size is not its camera's.
TexturedModel textureModel(const Project& project, const ModelSolution& solution, std::span<const textures::PhotoPixels> photos,
                           const TexturingOptions& options = {});

}  // namespace cw::photomodel
