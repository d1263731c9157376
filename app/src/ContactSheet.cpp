#include "ContactSheet.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <cw/core/Error.h>
#include <cw/core/Srgb.h>
#include <cw/materials/MaterialMaps.h>

namespace cw::app {

std::vector<std::string> materialCaption(const materials::Material& material) {
    char size[64];
    std::snprintf(size, sizeof size, "%g x %g m", material.size_m[0], material.size_m[1]);
    return {material.name, std::string(materials::categoryName(material.category)) + "  " + size};
}

render::Image tintedAlbedo(const materials::Material& material, std::uint32_t size_px) {
    const materials::Image albedo = withContext("material '" + material.name + "'", [&] {
        return material.albedoImage ? materials::resizeImage(*material.albedoImage, size_px, material.albedo)
                                    : materials::loadMap(material.albedo, size_px);
    });
    render::Image image{static_cast<int>(albedo.width), static_cast<int>(albedo.height), 4, albedo.rgba};
    const bool tinted = material.tint != std::array<float, 3>{1.0f, 1.0f, 1.0f};
    if (!tinted) return image;
    // Per channel value a table: 256 conversions instead of one per texel.
    std::array<std::array<std::uint8_t, 256>, 3> table{};
    for (int c = 0; c < 3; ++c) {
        for (int v = 0; v < 256; ++v) {
            const float linear = srgbToLinear(static_cast<float>(v) / 255.0f) * material.tint[c];
            table[c][v] = static_cast<std::uint8_t>(std::lround(linearToSrgb(linear) * 255.0f));
        }
    }
    for (std::size_t i = 0; i < image.pixels.size(); i += 4) {
        for (int c = 0; c < 3; ++c) image.pixels[i + c] = table[c][image.pixels[i + c]];
    }
    return image;
}

CaptionedGrid contactSheet(const materials::MaterialLibrary& library, const ContactSheetOptions& options) {
    std::vector<CaptionedTile> tiles;
    tiles.reserve(library.materials.size());
    for (const materials::Material& material : library.materials)
        tiles.push_back({tintedAlbedo(material, options.tile_px), materialCaption(material)});
    CaptionedGridLayout layout;
    const int count = static_cast<int>(std::max<std::size_t>(1, tiles.size()));
    layout.columns = options.columns > 0 ? options.columns : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
    layout.tileWidth_px = layout.tileHeight_px = static_cast<int>(options.tile_px);
    layout.fontSize_px = std::clamp(static_cast<int>(options.tile_px) / 14, 10, 18);
    return composeCaptionedGrid(tiles, layout);
}

}  // namespace cw::app
