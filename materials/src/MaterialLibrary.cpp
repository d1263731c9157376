#include <cw/materials/MaterialLibrary.h>

#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include <cw/core/Error.h>

#include "detail/Patterns.h"

namespace cw::materials {
namespace {

using Json = nlohmann::ordered_json;   // ordered: a category's weights keep the order they were written in

/// The entry an error names: "materials[2] 'brick'" (or "materials[2]" before the name is known).
std::string entryLabel(std::string_view array, std::size_t index, std::string_view name) {
    std::string label = std::string(array) + "[" + std::to_string(index) + "]";
    if (!name.empty()) label += " '" + std::string(name) + "'";
    return label;
}

/// Reads and parses one library; every failure is thrown as cw::Error(file, "<entry>: <what>").
class LibraryReader {
public:
    LibraryReader(std::filesystem::path folder, std::string file) : m_folder(std::move(folder)), m_file(std::move(file)) {}

    MaterialLibrary read() {
        std::ifstream in(m_folder / "library.json", std::ios::binary);
        if (!in) fail("cannot open");
        std::stringstream text;
        text << in.rdbuf();
        return read(text.str());
    }

    MaterialLibrary read(std::string_view text) {
        const Json root = parse(text);
        MaterialLibrary library;
        library.source = m_file;
        const auto materials = root.find("materials");
        if (materials == root.end() || !materials->is_array()) fail("missing \"materials\" array");
        for (std::size_t i = 0; i < materials->size(); ++i) library.materials.push_back(readMaterial((*materials)[i], i));
        for (std::size_t i = 0; i < library.materials.size(); ++i) {
            if (!m_materialIndex.emplace(library.materials[i].name, i).second)
                fail(entryLabel("materials", i, library.materials[i].name) + ": duplicate name (also materials[" +
                     std::to_string(m_materialIndex[library.materials[i].name]) + "])");
        }
        const auto styles = root.find("styles");
        if (styles != root.end() && !styles->is_array()) fail("\"styles\" must be an array");
        if (styles == root.end() || styles->empty()) fail("no styles");
        std::map<std::string, std::size_t, std::less<>> styleIndex;
        double totalProbability = 0.0;
        for (std::size_t i = 0; i < styles->size(); ++i) {
            Style style = readStyle((*styles)[i], i, library);
            if (const auto [it, inserted] = styleIndex.emplace(style.name, i); !inserted)
                fail(entryLabel("styles", i, style.name) + ": duplicate name (also styles[" + std::to_string(it->second) + "])");
            totalProbability += style.probability;
            library.styles.push_back(std::move(style));
        }
        if (!(totalProbability > 0.0)) fail("no style has a probability > 0");
        for (const auto& [key, value] : root.items()) {
            if (key != "materials" && key != "styles") fail("unknown key '" + key + "'");
        }
        return library;
    }

private:
    [[noreturn]] void fail(const std::string& what) const { throw Error(m_file, what); }

    Json parse(std::string_view text) const {
        try {
            Json root = Json::parse(text);
            if (!root.is_object()) fail("not a JSON object");
            return root;
        } catch (const nlohmann::json::parse_error& error) {
            fail("not JSON (syntax error at byte " + std::to_string(error.byte) + ")");
        }
    }

    Material readMaterial(const Json& json, std::size_t index) const {
        if (!json.is_object()) fail(entryLabel("materials", index, "") + ": not an object");
        const auto name = json.find("name");
        if (name == json.end() || !name->is_string() || name->get<std::string>().empty())
            fail(entryLabel("materials", index, "") + ": missing name");
        Material material;
        material.name = name->get<std::string>();
        const std::string label = entryLabel("materials", index, material.name);
        const auto entryFail = [&](const std::string& what) { fail(label + ": " + what); };
        for (const auto& [key, value] : json.items()) {
            if (key != "name" && key != "category" && key != "albedo" && key != "normal" && key != "orm" &&
                key != "size_m" && key != "tint")
                entryFail("unknown key '" + key + "'");
        }
        const auto category = json.find("category");
        if (category == json.end() || !category->is_string()) entryFail("missing category");
        const auto parsed = categoryFromName(category->get<std::string>());
        if (!parsed) entryFail("unknown category '" + category->get<std::string>() + "'");
        material.category = *parsed;
        material.albedo = readMap(json, "albedo", true, entryFail);
        material.normal = readMap(json, "normal", false, entryFail);
        material.orm = readMap(json, "orm", false, entryFail);
        if (const auto size = json.find("size_m"); size != json.end()) {
            if (!size->is_array() || size->size() != 2 || !(*size)[0].is_number() || !(*size)[1].is_number() ||
                !((*size)[0].get<double>() > 0.0) || !((*size)[1].get<double>() > 0.0))
                entryFail("size_m must be two positive numbers");
            material.size_m = {(*size)[0].get<float>(), (*size)[1].get<float>()};
        }
        if (const auto tint = json.find("tint"); tint != json.end()) {
            bool valid = tint->is_array() && tint->size() == 3;
            for (std::size_t c = 0; valid && c < 3; ++c) valid = (*tint)[c].is_number() && (*tint)[c].get<double>() >= 0.0;
            if (!valid) entryFail("tint must be three numbers >= 0");
            material.tint = {(*tint)[0].get<float>(), (*tint)[1].get<float>(), (*tint)[2].get<float>()};
        }
        return material;
    }

    /// A map path made absolute under the folder, or a "builtin:" name; "" when optional and absent.
    template <typename Fail>
    std::string readMap(const Json& json, const char* key, bool required, const Fail& entryFail) const {
        const auto map = json.find(key);
        if (map == json.end()) {
            if (required) entryFail(std::string("missing ") + key);
            return {};
        }
        if (!map->is_string() || map->get<std::string>().empty()) entryFail(std::string(key) + " must be a file name");
        const std::string text = map->get<std::string>();
        if (text.starts_with("builtin:")) {
            if (!detail::parseBuiltInMap(text)) entryFail(std::string(key) + " '" + text + "' is no built-in map");
            return text;
        }
        const std::filesystem::path path = std::filesystem::absolute(m_folder / text).lexically_normal();
        std::error_code ignored;
        if (!std::filesystem::is_regular_file(path, ignored)) entryFail(std::string(key) + " '" + text + "' not found");
        return path.string();
    }

    Style readStyle(const Json& json, std::size_t index, const MaterialLibrary& library) const {
        if (!json.is_object()) fail(entryLabel("styles", index, "") + ": not an object");
        const auto name = json.find("name");
        if (name == json.end() || !name->is_string() || name->get<std::string>().empty())
            fail(entryLabel("styles", index, "") + ": missing name");
        Style style;
        style.name = name->get<std::string>();
        const std::string label = entryLabel("styles", index, style.name);
        const auto entryFail = [&](const std::string& what) { fail(label + ": " + what); };
        for (const auto& [key, value] : json.items()) {
            if (key != "name" && key != "probability" && key != "categories") entryFail("unknown key '" + key + "'");
        }
        if (const auto probability = json.find("probability"); probability != json.end()) {
            if (!probability->is_number() || !(probability->get<double>() >= 0.0))
                entryFail("probability must be a number >= 0");
            style.probability = probability->get<double>();
        }
        const auto categories = json.find("categories");
        if (categories == json.end() || !categories->is_object()) entryFail("missing \"categories\" object");
        for (const auto& [key, value] : categories->items()) {
            const auto category = categoryFromName(key);
            if (!category) entryFail("unknown category '" + key + "'");
            style.categories[static_cast<std::size_t>(*category)] = readChoices(value, *category, library, label + ": " + key);
        }
        return style;
    }

    /// One category of a style: [{"material": "name", "probability": weight}, ...]; a bare "name"
    /// stands for weight 1, a missing probability too.
    std::vector<WeightedMaterial> readChoices(const Json& json, Category category, const MaterialLibrary& library,
                                              const std::string& label) const {
        const auto choiceFail = [&](const std::string& what) { fail(label + ": " + what); };
        std::vector<std::pair<std::string, double>> named;
        if (!json.is_array()) choiceFail("must be an array of {\"material\", \"probability\"}");
        for (const auto& item : json) {
            if (item.is_string()) {
                named.emplace_back(item.get<std::string>(), 1.0);
                continue;
            }
            const auto material = item.is_object() ? item.find("material") : item.end();
            if (!item.is_object() || material == item.end() || !material->is_string())
                choiceFail("each entry needs a \"material\" name");
            for (const auto& [key, value] : item.items()) {
                if (key != "material" && key != "probability") choiceFail("unknown key '" + key + "'");
            }
            const std::string materialName = material->get<std::string>();
            double weight = 1.0;
            if (const auto probability = item.find("probability"); probability != item.end()) {
                if (!probability->is_number() || !(probability->get<double>() >= 0.0))
                    choiceFail("probability of '" + materialName + "' must be a number >= 0");
                weight = probability->get<double>();
            }
            named.emplace_back(materialName, weight);
        }
        std::vector<WeightedMaterial> choices;
        double total = 0.0;
        for (const auto& [materialName, weight] : named) {
            const auto found = m_materialIndex.find(materialName);
            if (found == m_materialIndex.end()) choiceFail("unknown material '" + materialName + "'");
            const Material& material = library.materials[found->second];
            if (material.category != category)
                choiceFail("material '" + materialName + "' is a " + std::string(categoryName(material.category)) + ", not a " +
                           std::string(categoryName(category)));
            choices.push_back({static_cast<std::uint32_t>(found->second), weight});
            total += weight;
        }
        if (!choices.empty() && !(total > 0.0)) choiceFail("no material has a weight > 0");
        return choices;
    }

    std::filesystem::path m_folder;
    std::string m_file;
    std::map<std::string, std::size_t, std::less<>> m_materialIndex;
};

template <typename Items>
std::optional<std::uint32_t> findByName(const Items& items, std::string_view name) noexcept {
    for (std::size_t i = 0; i < items.size(); ++i) {
        if (items[i].name == name) return static_cast<std::uint32_t>(i);
    }
    return std::nullopt;
}

}  // namespace

std::optional<std::uint32_t> MaterialLibrary::findMaterial(std::string_view name) const noexcept {
    return findByName(materials, name);
}

std::optional<std::uint32_t> MaterialLibrary::findStyle(std::string_view name) const noexcept {
    return findByName(styles, name);
}

MaterialLibrary loadMaterialLibrary(const std::filesystem::path& folder) {
    return LibraryReader(folder, (folder / "library.json").string()).read();
}

MaterialLibrary parseMaterialLibrary(std::string_view text, const std::filesystem::path& folder) {
    return LibraryReader(folder, (folder / "library.json").string()).read(text);
}

}  // namespace cw::materials
