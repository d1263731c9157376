#pragma once
// The `tile` op: a texture that repeats without a visible seam.

#include "ImageOps.h"

namespace cw::textures::detail {

/// `image` made periodic in both directions: the last `overlap_px` columns and rows are laid over
/// the first ones and each pixel of the overlap taken from one of the two along the seam of least
/// difference (image quilting's minimum-error boundary cut, Efros and Freeman 2001), feathered over
/// a few pixels. A seam rather than a cross-fade: bricks, joints and windows stay sharp instead of
/// showing twice. The seam is itself cyclic, so the result repeats in x after the pass in y too.
/// The result is `overlap_px` smaller in each direction and keeps the input's px_per_m.
/// \throws cw::Error (no prefix) when the overlap leaves no more than itself of the image.
Raster makeTileable(const Raster& image, int overlap_px);

}  // namespace cw::textures::detail
