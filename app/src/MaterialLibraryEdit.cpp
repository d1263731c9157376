#include "MaterialLibraryEdit.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>
#include <cw/materials/MaterialLibrary.h>

namespace cw::app {
namespace {

// Ordered: the file keeps the key order its author (or `texture run`) wrote.
using Json = nlohmann::ordered_json;

/// A JSON value as the change line shows it ("[2, 2]", "0.4", "(none)").
std::string shown(const Json* value) {
    return value ? value->dump() : "(none)";
}

/// The entry of `array` called `name`, with the label errors use ("styles[1] 'modern'").
struct Entry {
    Json* json = nullptr;
    std::string label;
};

Entry findEntry(Json& root, const char* arrayKey, const std::string& name, const std::string& file) {
    const auto array = root.find(arrayKey);
    if (array == root.end() || !array->is_array()) throw Error(file, std::string("missing \"") + arrayKey + "\" array");
    std::string names;
    for (std::size_t i = 0; i < array->size(); ++i) {
        Json& item = (*array)[i];
        const auto itemName = item.is_object() ? item.find("name") : item.end();
        if (itemName == item.end() || !itemName->is_string()) continue;
        if (itemName->get<std::string>() == name)
            return {&item, std::string(arrayKey) + "[" + std::to_string(i) + "] '" + name + "'"};
        names += (names.empty() ? "" : ", ") + itemName->get<std::string>();
    }
    const std::string singular = std::string(arrayKey).substr(0, std::string(arrayKey).size() - 1);
    throw Error(file, "no " + singular + " '" + name + "' (" + std::string(arrayKey) + ": " + names + ")");
}

/// Sets `key` of `object` to `value`; returns the change line.
std::string setKey(Json& object, const std::string& label, const char* key, Json value) {
    const auto old = object.find(key);
    const std::string before = shown(old == object.end() ? nullptr : &*old);
    object[key] = std::move(value);
    return label + ": " + key + " " + before + " -> " + object[key].dump();
}

void editMaterial(Json& root, const std::string& file, const MaterialEdit& edit, EditedLibrary& edited) {
    const Entry entry = findEntry(root, "materials", *edit.material, file);
    if (edit.size_m) edited.changes.push_back(setKey(*entry.json, entry.label, "size_m", Json::array({(*edit.size_m)[0], (*edit.size_m)[1]})));
    if (edit.tint)
        edited.changes.push_back(setKey(*entry.json, entry.label, "tint", Json::array({(*edit.tint)[0], (*edit.tint)[1], (*edit.tint)[2]})));
}

/// The weight of `choice` in the style's `category` list: changed in place (a bare name becomes an
/// object), or appended when the material is not listed yet.
std::string setChoiceWeight(Json& style, const std::string& label, const std::string& category, const std::string& choice,
                            double weight, const std::string& file) {
    Json& categories = style["categories"];
    if (!categories.is_object()) throw Error(file, label + ": \"categories\" is not an object");
    Json& choices = categories[category];
    if (choices.is_null()) choices = Json::array();
    if (!choices.is_array()) throw Error(file, label + ": " + category + ": not an array");
    const std::string where = label + ": " + category + ": " + choice;
    for (Json& item : choices) {
        if (item.is_string() && item.get<std::string>() == choice) {
            item = Json{{"material", choice}, {"probability", weight}};
            return where + " weight 1 -> " + Json(weight).dump();
        }
        if (item.is_object() && item.value("material", std::string()) == choice) {
            const auto old = item.find("probability");
            const std::string before = old == item.end() ? "1" : old->dump();
            item["probability"] = weight;
            return where + " weight " + before + " -> " + Json(weight).dump();
        }
    }
    choices.push_back(Json{{"material", choice}, {"probability", weight}});
    return where + " added with weight " + Json(weight).dump();
}

void editStyle(Json& root, const std::string& file, const MaterialEdit& edit, EditedLibrary& edited) {
    const Entry entry = findEntry(root, "styles", *edit.style, file);
    if (edit.probability) edited.changes.push_back(setKey(*entry.json, entry.label, "probability", *edit.probability));
    if (edit.category || edit.choice || edit.weight) {
        if (!edit.category || !edit.choice || !edit.weight)
            throw Error(file, entry.label + ": a choice weight needs --category, --choice and --weight together");
        edited.changes.push_back(setChoiceWeight(*entry.json, entry.label, *edit.category, *edit.choice, *edit.weight, file));
    }
}

std::string readText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string(), "cannot open");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace

EditedLibrary applyMaterialEdit(std::string_view text, const std::string& file, const MaterialEdit& edit) {
    const bool materialEdit = edit.size_m || edit.tint;
    const bool styleEdit = edit.probability || edit.category || edit.choice || edit.weight;
    if (edit.material && edit.style) throw Error(file, "change a material or a style, not both at once");
    if (edit.material && !materialEdit) throw Error(file, "materials '" + *edit.material + "': nothing to change (--size-m, --tint)");
    if (edit.style && !styleEdit)
        throw Error(file, "styles '" + *edit.style + "': nothing to change (--probability, or --category --choice --weight)");
    if ((materialEdit && !edit.material) || (styleEdit && !edit.style) || (!edit.material && !edit.style))
        throw Error(file, "name what to change: --material NAME (--size-m, --tint) or --style NAME (--probability, --category)");
    Json root;
    try {
        root = Json::parse(text);
    } catch (const nlohmann::json::parse_error& error) {
        throw Error(file, "not JSON (syntax error at byte " + std::to_string(error.byte) + ")");
    }
    if (!root.is_object()) throw Error(file, "not a JSON object");
    EditedLibrary edited;
    if (edit.material) editMaterial(root, file, edit, edited);
    else editStyle(root, file, edit, edited);
    edited.text = root.dump(2) + "\n";
    return edited;
}

std::vector<std::string> editMaterialLibrary(const std::filesystem::path& folder, const MaterialEdit& edit) {
    const std::filesystem::path path = folder / "library.json";
    EditedLibrary edited = applyMaterialEdit(readText(path), path.string(), edit);
    // The loader's own judgement of the new text, maps included, before a byte is written.
    materials::parseMaterialLibrary(edited.text, folder);
    writeFileAtomically(path, edited.text);
    return std::move(edited.changes);
}

}  // namespace cw::app
