#pragma once
/// \file
/// `--material-overrides FILE.json`: fixed styles or materials for named buildings.
///
///     { "buildings": [ { "id": "osm:w123", "style": "brick" },
///                      { "name": "Frauenkirche", "materials": { "wall": "brick_wall", "roof": "roof_tiles" } } ] }
///
///     const auto overrides = MaterialOverrides::load(path, library);
///     const BuildingMaterials drawn = overrides.materialsFor(library, building.id, building.name);

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <cw/materials/FacadeDraw.h>
#include <cw/materials/MaterialLibrary.h>

namespace cw::materials {

/// Overrides by building id or name. An entry with an "id" matches the building with that id (exact); one
/// with only a "name" matches every building of that name (exact); one with both matches only a building
/// with both. An id entry wins over a name entry. "style" replaces the drawn style (the materials are then
/// drawn from it with the building's seed), "materials" then replaces single categories.
class MaterialOverrides {
public:
    MaterialOverrides() = default;

    /// Reads `file`, resolving names against `library` (which materialsFor must then be given).
    /// \throws cw::Error, one line naming the file and the entry: not JSON, no "buildings" array, an entry
    /// with neither id nor name, a duplicate id or name, an unknown key, style, category or material, a
    /// material of another category.
    static MaterialOverrides load(const std::filesystem::path& file, const MaterialLibrary& library);

    /// The drawn materials of a building (drawBuildingMaterials with buildingSeed(buildingId)) with the
    /// overrides that match it applied.
    BuildingMaterials materialsFor(const MaterialLibrary& library, std::string_view buildingId,
                                   std::string_view name) const;

    /// How many entries were read.
    std::size_t size() const noexcept;

private:
    struct Entry {
        std::string id, name;
        std::optional<std::uint32_t> style;
        std::array<std::int32_t, kCategoryCount> material{-1, -1, -1, -1, -1, -1};   // -1: keep the drawn one
    };
    const Entry* matching(std::string_view buildingId, std::string_view name) const noexcept;

    std::vector<Entry> m_entries;
    std::map<std::string, std::size_t, std::less<>> m_byId;     // entries with an id
    std::map<std::string, std::size_t, std::less<>> m_byName;   // entries with a name and no id
};

}  // namespace cw::materials
