#pragma once
// The contact sheet of a material library: every material's albedo, tinted as the renderer tints
// it, one repeat per tile, captioned with its name, category and real size.

#include <cstdint>
#include <string>
#include <vector>

#include <cw/materials/MaterialLibrary.h>

#include "CaptionedGrid.h"

namespace cw::app {

struct ContactSheetOptions {
    std::uint32_t tile_px = 192;   ///< each albedo is loaded at tile_px x tile_px (materials::loadMap)
    int columns = 0;               ///< 0: about as many columns as rows
};

/// The captions of a material's tile: "brick_red", "wall  2 x 2 m".
std::vector<std::string> materialCaption(const materials::Material& material);

/// A material's albedo at `size_px`, RGBA, RGB multiplied by its tint in linear light (the
/// renderer's rule), alpha as loaded. \throws cw::Error naming the map when it cannot be read.
render::Image tintedAlbedo(const materials::Material& material, std::uint32_t size_px);

/// One tile per material, in library order. \throws cw::Error naming a map that cannot be read.
CaptionedGrid contactSheet(const materials::MaterialLibrary& library, const ContactSheetOptions& options);

}  // namespace cw::app
