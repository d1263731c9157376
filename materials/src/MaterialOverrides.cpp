#include <cw/materials/MaterialOverrides.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include <cw/core/Error.h>

#include "detail/Draw.h"

namespace cw::materials {
namespace {

using Json = nlohmann::json;

Json parseFile(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string(), "cannot open");
    std::stringstream text;
    text << in.rdbuf();
    try {
        return Json::parse(text.str());
    } catch (const nlohmann::json::parse_error& error) {
        throw Error(file.string(), "not JSON (syntax error at byte " + std::to_string(error.byte) + ")");
    }
}

std::string stringField(const Json& entry, const char* key, const std::string& label, const std::string& file) {
    const auto field = entry.find(key);
    if (field == entry.end()) return {};
    if (!field->is_string() || field->get<std::string>().empty())
        throw Error(file, label + ": " + key + " must be a non-empty string");
    return field->get<std::string>();
}

}  // namespace

MaterialOverrides MaterialOverrides::load(const std::filesystem::path& file, const MaterialLibrary& library) {
    const std::string where = file.string();
    const Json root = parseFile(file);
    const auto buildings = root.is_object() ? root.find("buildings") : root.end();
    if (!root.is_object() || buildings == root.end() || !buildings->is_array()) throw Error(where, "missing \"buildings\" array");
    MaterialOverrides overrides;
    for (std::size_t i = 0; i < buildings->size(); ++i) {
        const Json& json = (*buildings)[i];
        std::string label = "buildings[" + std::to_string(i) + "]";
        if (!json.is_object()) throw Error(where, label + ": not an object");
        Entry entry;
        entry.id = stringField(json, "id", label, where);
        entry.name = stringField(json, "name", label, where);
        if (entry.id.empty() && entry.name.empty()) throw Error(where, label + ": neither id nor name");
        label += " '" + (entry.id.empty() ? entry.name : entry.id) + "'";
        const auto fail = [&](const std::string& what) { throw Error(where, label + ": " + what); };
        for (const auto& [key, value] : json.items()) {
            if (key != "id" && key != "name" && key != "style" && key != "materials") fail("unknown key '" + key + "'");
        }
        if (const std::string style = stringField(json, "style", label, where); !style.empty()) {
            entry.style = library.findStyle(style);
            if (!entry.style) fail("unknown style '" + style + "'");
        }
        if (const auto materials = json.find("materials"); materials != json.end()) {
            if (!materials->is_object()) fail("materials must be an object of category: material");
            for (const auto& [key, value] : materials->items()) {
                const auto category = categoryFromName(key);
                if (!category) fail("unknown category '" + key + "'");
                if (!value.is_string()) fail(key + ": must be a material name");
                const auto material = library.findMaterial(value.get<std::string>());
                if (!material) fail(key + ": unknown material '" + value.get<std::string>() + "'");
                const Category own = library.materials[*material].category;
                if (own != *category)
                    fail(key + ": material '" + value.get<std::string>() + "' is a " + std::string(categoryName(own)) +
                         ", not a " + std::string(categoryName(*category)));
                entry.material[static_cast<std::size_t>(*category)] = static_cast<std::int32_t>(*material);
            }
        }
        const std::size_t index = overrides.m_entries.size();
        auto& byKey = entry.id.empty() ? overrides.m_byName : overrides.m_byId;
        const std::string& key = entry.id.empty() ? entry.name : entry.id;
        if (const auto [it, inserted] = byKey.emplace(key, index); !inserted)
            fail(std::string("duplicate ") + (entry.id.empty() ? "name" : "id") + " (also buildings[" + std::to_string(it->second) + "])");
        overrides.m_entries.push_back(std::move(entry));
    }
    return overrides;
}

const MaterialOverrides::Entry* MaterialOverrides::matching(std::string_view buildingId, std::string_view name) const noexcept {
    if (const auto found = m_byId.find(buildingId); found != m_byId.end()) {
        const Entry& entry = m_entries[found->second];
        if (entry.name.empty() || entry.name == name) return &entry;
    }
    if (const auto found = m_byName.find(name); found != m_byName.end() && !name.empty()) return &m_entries[found->second];
    return nullptr;
}

BuildingMaterials MaterialOverrides::materialsFor(const MaterialLibrary& library, std::string_view buildingId,
                                                  std::string_view name) const {
    const std::uint64_t seed = buildingSeed(buildingId);
    const Entry* entry = matching(buildingId, name);
    if (!entry) return drawBuildingMaterials(library, seed);
    BuildingMaterials drawn = entry->style ? detail::drawWithStyle(library, *entry->style, seed) : drawBuildingMaterials(library, seed);
    for (std::size_t category = 0; category < kCategoryCount; ++category) {
        if (entry->material[category] >= 0) drawn.material[category] = entry->material[category];
    }
    return drawn;
}

std::size_t MaterialOverrides::size() const noexcept { return m_entries.size(); }

}  // namespace cw::materials
