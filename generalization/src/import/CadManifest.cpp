// The JSON of a CAD landmark manifest; what the keys mean is in CadManifestReader.cpp.

#include "CadManifest.h"

#include "SourceData.h"

#include <cmath>

#include <nlohmann/json.hpp>

namespace cw::generalization::detail {

namespace {

using nlohmann::json;

double numberAt(const json& value, const std::string& path, const std::string& what) {
    if (!value.is_number()) throwInputError(path, what + " must be a number");
    return value.get<double>();
}

glm::dvec3 vectorAt(const json& value, const std::string& path, const std::string& what) {
    if (!value.is_array() || value.size() != 3) throwInputError(path, what + " must be an array of three numbers");
    return {numberAt(value[0], path, what), numberAt(value[1], path, what), numberAt(value[2], path, what)};
}

CadManifestEntry parseModel(const json& model, std::size_t index, const std::string& path,
                            const std::filesystem::path& directory) {
    const std::string where = "model " + std::to_string(index);
    if (!model.is_object()) throwInputError(path, where + " is not an object");
    CadManifestEntry entry;
    bool haveFile = false;
    for (const auto& [key, value] : model.items()) {
        if (key == "file") {
            if (!value.is_string()) throwInputError(path, where + ": \"file\" must be a string");
            entry.file = value.get<std::string>();
            if (entry.file.is_relative()) entry.file = directory / entry.file;
            entry.file = entry.file.lexically_normal();
            haveFile = true;
        } else if (key == "position") {
            entry.position = vectorAt(value, path, where + ": \"position\"");
        } else if (key == "rotation_deg") {
            entry.rotation_deg = value.is_number() ? glm::dvec3(0.0, 0.0, value.get<double>())
                                                   : vectorAt(value, path, where + ": \"rotation_deg\"");
        } else if (key == "scale") {
            entry.scale = numberAt(value, path, where + ": \"scale\"");
            if (!(entry.scale > 0.0) || !std::isfinite(entry.scale)) throwInputError(path, where + ": \"scale\" must be positive");
        } else if (key == "up") {
            const std::string up = value.is_string() ? value.get<std::string>() : std::string();
            if (up != "y" && up != "z") throwInputError(path, where + ": \"up\" must be \"y\" or \"z\"");
            entry.yUp = up == "y";
        } else if (key == "texture") {
            if (!value.is_string()) throwInputError(path, where + ": \"texture\" must be a string");
            std::filesystem::path texture = value.get<std::string>();
            if (texture.is_relative()) texture = directory / texture;
            entry.texture = texture.lexically_normal();
        } else if (key == "name") {
            if (!value.is_string()) throwInputError(path, where + ": \"name\" must be a string");
            entry.name = value.get<std::string>();
        } else {
            throwInputError(path, where + ": unknown key \"" + key + "\"");
        }
    }
    if (!haveFile) throwInputError(path, where + ": missing \"file\"");
    return entry;
}

}  // namespace

CadManifest parseCadManifest(std::string_view text, const std::string& path, const std::filesystem::path& directory) {
    json manifest;
    try {
        manifest = json::parse(text);
    } catch (const json::exception& error) {
        throwInputError(path, std::string("malformed JSON: ") + error.what());
    }
    if (!manifest.is_object()) throwInputError(path, "a CAD manifest must be a JSON object");
    CadManifest result;
    const json* models = nullptr;
    for (const auto& [key, value] : manifest.items()) {
        if (key == "crs") {
            if (!value.is_string()) throwInputError(path, "\"crs\" must be a string");
            result.crs = value.get<std::string>();
        } else if (key == "models") {
            if (!value.is_array()) throwInputError(path, "\"models\" must be an array");
            models = &value;
        } else {
            throwInputError(path, "unknown key \"" + key + "\"");
        }
    }
    if (!models) throwInputError(path, "missing \"models\"");
    for (std::size_t i = 0; i < models->size(); ++i) result.models.push_back(parseModel((*models)[i], i, path, directory));
    return result;
}

}  // namespace cw::generalization::detail
