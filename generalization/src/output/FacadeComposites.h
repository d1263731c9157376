#pragma once
// Wall + opening textures for formats that cannot compose layers per pixel (glTF): one floor tile of
// a wall material with a window or door over it, as facades.glsl composes them, baked once per
// (wall, opening, tile size) a city uses.

#include <cw/materials/Image.h>
#include <cw/materials/MaterialLibrary.h>

#include <cstdint>
#include <map>
#include <string>

namespace cw::generalization {

/// Every map of a library loaded once at one size (materials::loadMap), on demand.
class MapCache {
public:
    MapCache(const materials::MaterialLibrary& library, std::uint32_t size_px) : m_library(library), m_size_px(size_px) {}

    /// The map `map` (a Material's albedo, normal or orm); nullptr for an empty name.
    /// \throws cw::Error naming the map when it cannot be read.
    const materials::Image* find(const std::string& map);
    const materials::MaterialLibrary& library() const noexcept { return m_library; }
    std::uint32_t size_px() const noexcept { return m_size_px; }

private:
    const materials::MaterialLibrary& m_library;
    std::uint32_t m_size_px;
    std::map<std::string, materials::Image, std::less<>> m_maps;
};

/// One floor tile, image top = top of the floor. Only what shows in the image is kept, so buildings
/// whose floors differ a little share a composite: how often the wall repeats across and up the tile
/// (its real size against the tile's, rounded, at least 1, so neighbouring tiles meet without a seam
/// and bricks keep about their scale) and, for a door, its width (a fraction of the column, centred;
/// the tile is as high as the door).
struct CompositeTile {
    std::uint32_t wall = 0, opening = 0;   ///< MaterialLibrary::materials indices
    bool door = false;
    std::uint32_t wallRepeatsU = 1, wallRepeatsV = 1;
    float doorWidth = 0.5f;

    auto operator<=>(const CompositeTile&) const = default;
};

/// The composite's maps (size_px square): albedo with both tints applied (sRGB, alpha 255), normal
/// (flat where neither has one; hasNormal false when neither does) and ORM (defaults where a
/// material has none: occlusion 1, roughness 0.8, metalness 0).
struct CompositeMaps {
    materials::Image albedo, normal, orm;
    bool hasNormal = false;
};

/// Composes `tile` at maps.size_px().
CompositeMaps composeTile(MapCache& maps, const CompositeTile& tile);

}  // namespace cw::generalization
