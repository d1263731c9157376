#pragma once
// `citywall materials set`: one change to a library.json (a material's size or tint, a style's
// probability, a style category's choice weight), checked as loadMaterialLibrary would check the
// result before anything is written, every other key kept as it was.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cw::app {

/// What to change. Either `material` with `size_m` and/or `tint`, or `style` with `probability`
/// and/or (`category`, `choice`, `weight`). A choice not yet in the category (or a category not yet
/// in the style) is added; the loader's checks then decide whether that is allowed.
struct MaterialEdit {
    std::optional<std::string> material;
    std::optional<std::array<double, 2>> size_m;
    std::optional<std::array<double, 3>> tint;
    std::optional<std::string> style;
    std::optional<double> probability;
    std::optional<std::string> category;
    std::optional<std::string> choice;
    std::optional<double> weight;
};

/// The edited library.json text (`file` names it in errors) and one line per change made.
struct EditedLibrary {
    std::string text;
    std::vector<std::string> changes;
};

/// Applies `edit` to the library.json `text`: only the keys it names change (key order kept; the
/// text is re-indented by two spaces). Does not check the result against the loader's rules.
/// \throws cw::Error naming `file` and the entry: not JSON, no such material or style, an edit that
/// names no change or mixes a material with a style.
EditedLibrary applyMaterialEdit(std::string_view text, const std::string& file, const MaterialEdit& edit);

/// FOLDER/library.json read, edited, checked with materials::parseMaterialLibrary (so a change that
/// makes the library invalid is refused with the loader's message) and written atomically. Returns
/// the changes. \throws cw::Error, one line naming the file and the entry; the file is then untouched.
std::vector<std::string> editMaterialLibrary(const std::filesystem::path& folder, const MaterialEdit& edit);

}  // namespace cw::app
