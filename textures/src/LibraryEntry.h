#pragma once
// The `material` op's output: an entry of a material library (materials/MaterialLibrary.h) with
// the node's image as its albedo.

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <cw/materials/Category.h>

namespace cw::textures::detail {

struct LibraryEntry {
    std::filesystem::path library;  ///< the library's folder
    std::string name;
    materials::Category category = materials::Category::Wall;
    std::array<double, 2> size_m{1.0, 1.0};
    std::array<double, 3> tint{1.0, 1.0, 1.0};
    bool hasNormal = false, hasOrm = false;  ///< maps the graph gives beside the albedo
};

/// The file name of one of the entry's maps inside its library, by the input's role: `<name>.png`
/// (the albedo, role "input"), `<name>_normal.png`, `<name>_orm.png`.
std::filesystem::path mapFileOf(const LibraryEntry& entry, std::string_view role);

/// `<library>/library.json` with `entries` added or replacing those of the same name (maps and
/// styles of other materials kept as they are). A new library gets one style of its entries, one
/// choice per category, so it can be used at once. The existing library is read with
/// materials::loadMaterialLibrary first, so a broken one is reported rather than overwritten.
/// \throws cw::Error naming the file.
std::string updatedLibraryJson(const std::filesystem::path& library, const std::vector<LibraryEntry>& entries);

}  // namespace cw::textures::detail
