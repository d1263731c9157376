#include "LibraryEntry.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include <cw/core/Error.h>
#include <cw/materials/MaterialLibrary.h>

namespace cw::textures::detail {

std::filesystem::path mapFileOf(const LibraryEntry& entry, std::string_view role) {
    if (role == "input") return entry.name + ".png";
    return entry.name + "_" + std::string(role) + ".png";
}

std::string updatedLibraryJson(const std::filesystem::path& library, const std::vector<LibraryEntry>& entries) {
    const std::filesystem::path file = library / "library.json";
    nlohmann::json root;
    const bool exists = std::filesystem::exists(file);
    if (exists) {
        // Checked as the preprocessor will read it; a library it would refuse is not ours to change.
        materials::loadMaterialLibrary(library);
        std::ifstream in(file, std::ios::binary);
        std::stringstream text;
        text << in.rdbuf();
        root = nlohmann::json::parse(text.str());
    } else {
        root = {{"materials", nlohmann::json::array()}, {"styles", nlohmann::json::array()}};
    }
    nlohmann::json& materialsArray = root["materials"];
    for (const LibraryEntry& entry : entries) {
        nlohmann::json object = {{"name", entry.name},
                                 {"category", std::string(materials::categoryName(entry.category))},
                                 {"albedo", mapFileOf(entry, "input").string()},
                                 {"size_m", entry.size_m}};
        if (entry.hasNormal) object["normal"] = mapFileOf(entry, "normal").string();
        if (entry.hasOrm) object["orm"] = mapFileOf(entry, "orm").string();
        if (entry.tint != std::array<double, 3>{1.0, 1.0, 1.0}) object["tint"] = entry.tint;
        bool replaced = false;
        for (nlohmann::json& existing : materialsArray) {
            if (existing.value("name", "") != entry.name) continue;
            // Keep what the graph does not give (normal and ORM maps someone added by hand).
            for (const char* key : {"normal", "orm"})
                if (existing.contains(key) && !object.contains(key)) object[key] = existing[key];
            existing = object;
            replaced = true;
        }
        if (!replaced) materialsArray.push_back(object);
    }
    if (!exists) {
        nlohmann::json categories = nlohmann::json::object();
        for (const LibraryEntry& entry : entries) {
            const std::string category(materials::categoryName(entry.category));
            if (!categories.contains(category)) categories[category] = nlohmann::json::array({entry.name});
        }
        root["styles"].push_back({{"name", entries.front().name}, {"probability", 1.0}, {"categories", categories}});
    }
    return root.dump(2) + "\n";
}

}  // namespace cw::textures::detail
