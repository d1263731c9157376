// The salience weights: the defaults of generalization/README.md and the weights file.

#include <cw/generalization/import.h>
#include <cw/generalization/salience.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

namespace cw::generalization {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& message) {
    throw InputError(file.string(), message);
}

TagWeight tag(std::string key, std::string value, std::string group, double weight_m, std::string reason = {}) {
    return TagWeight{std::move(key), std::move(value), std::move(group), weight_m, std::move(reason)};
}

// The default tags. Well known (an encyclopedia entry) weighs most: it is what people recognise.
// A church or a town hall is a landmark by its function even when nobody outside knows it; a
// listed building or a museum by its history. Values are metres of height, comparable with a
// building's own: a known church of 20 m scores like an unknown tower of 100 m.
std::vector<TagWeight> defaultTags() {
    return {
        tag("wikidata", "*", "known", 40.0, "wikidata"),
        tag("wikipedia", "*", "known", 40.0, "wikipedia"),
        tag("tourism", "attraction", "visited", 25.0),
        tag("tourism", "museum", "visited", 20.0),
        tag("tourism", "gallery", "visited", 10.0),
        tag("historic", "*", "history", 20.0),
        tag("heritage", "*", "history", 15.0, "heritage"),
        tag("building", "cathedral", "function", 35.0),
        tag("building", "basilica", "function", 30.0),
        tag("building", "castle", "function", 25.0),
        tag("building", "palace", "function", 25.0),
        tag("building", "church", "function", 20.0),
        tag("building", "mosque", "function", 20.0),
        tag("building", "synagogue", "function", 20.0),
        tag("building", "temple", "function", 20.0),
        tag("building", "chapel", "function", 10.0),
        tag("building", "train_station", "function", 15.0, "station"),
        tag("man_made", "tower", "function", 20.0, "tower"),
        tag("amenity", "place_of_worship", "function", 15.0),
        tag("amenity", "townhall", "function", 20.0),
        tag("amenity", "theatre", "function", 15.0),
        tag("amenity", "arts_centre", "function", 8.0),
        tag("amenity", "library", "function", 8.0),
        // CityGML building functions, AdV (ALKIS) codes, with or without their "31001_" list prefix.
        tag("function", "3011", "function", 25.0, "parliament"),
        tag("function", "3012", "function", 20.0, "townhall"),
        tag("function", "3031", "function", 25.0, "castle"),
        tag("function", "3032", "function", 15.0, "theatre"),
        tag("function", "3034", "function", 20.0, "museum"),
        tag("function", "3041", "function", 20.0, "church"),
        tag("function", "3042", "function", 20.0, "synagogue"),
        tag("function", "3043", "function", 10.0, "chapel"),
        tag("function", "3046", "function", 20.0, "mosque"),
        tag("function", "3047", "function", 20.0, "temple"),
        tag("function", "3048", "function", 15.0, "monastery"),
        // Roof shapes seen from afar (visual): OSM roof:shape and the AdV roofType codes.
        tag("roof:shape", "dome", "roof", 10.0, "dome"),
        tag("roof:shape", "onion", "roof", 10.0, "onion dome"),
        tag("roof:shape", "cone", "roof", 5.0, "spire"),
        tag("roofType", "3700", "roof", 10.0, "dome"),
        tag("roofType", "4000", "roof", 10.0, "tower roof"),
        tag("roofType", "3600", "roof", 5.0, "spire"),
        // A name alone says someone cared to give one; it weighs little.
        tag("name", "*", "name", 3.0, "name"),
    };
}

double weightAt(const json& value, const std::filesystem::path& file, const std::string& where) {
    if (!value.is_number()) fail(file, where + " must be a number");
    const double number = value.get<double>();
    if (!std::isfinite(number) || number < 0.0) fail(file, where + " must be a finite number >= 0");
    return number;
}

std::string textAt(const json& value, const std::filesystem::path& file, const std::string& where) {
    if (!value.is_string() || value.get<std::string>().empty()) fail(file, where + " must be a non-empty string");
    return value.get<std::string>();
}

// One object section: every key a number, each known.
template <std::size_t N>
void readSection(const json& section, const std::filesystem::path& file, const std::string& name,
                 const std::pair<const char*, double*> (&fields)[N]) {
    if (!section.is_object()) fail(file, "\"" + name + "\" must be an object");
    for (const auto& [key, value] : section.items()) {
        const auto* field = std::find_if(std::begin(fields), std::end(fields), [&](const auto& f) { return key == f.first; });
        if (field == std::end(fields)) fail(file, name + ": unknown key \"" + key + "\"");
        *field->second = weightAt(value, file, name + "." + key);
    }
}

TagWeight readTag(const json& entry, const std::filesystem::path& file, std::size_t index) {
    const std::string where = "tags[" + std::to_string(index) + "]";
    if (!entry.is_object()) fail(file, where + " must be an object");
    TagWeight weight;
    bool haveTag = false, haveWeight = false;
    for (const auto& [key, value] : entry.items()) {
        if (key == "tag") {
            const std::string text = textAt(value, file, where + ".tag");
            const std::size_t equals = text.find('=');
            weight.key = text.substr(0, equals);
            weight.value = equals == std::string::npos ? "*" : text.substr(equals + 1);
            if (weight.key.empty() || weight.value.empty()) fail(file, where + ".tag must be \"key\" or \"key=value\"");
            haveTag = true;
        } else if (key == "weight") {
            weight.weight_m = weightAt(value, file, where + ".weight");
            haveWeight = true;
        } else if (key == "group") {
            weight.group = textAt(value, file, where + ".group");
        } else if (key == "reason") {
            weight.reason = textAt(value, file, where + ".reason");
        } else {
            fail(file, where + ": unknown key \"" + key + "\"");
        }
    }
    if (!haveTag) fail(file, where + ": missing \"tag\"");
    if (!haveWeight) fail(file, where + ": missing \"weight\"");
    if (weight.group.empty()) weight.group = weight.key;  // a tag of its own group counts once
    return weight;
}

}  // namespace

double heightConfidence(HeightSource source) noexcept {
    switch (source) {
    case HeightSource::Measured:
    case HeightSource::CityGml:
    case HeightSource::CadModel: return 1.0;
    case HeightSource::Levels: return 0.8;
    case HeightSource::Rule: return 0.2;
    }
    return 0.2;
}

std::vector<std::string> SalienceWeights::tagKeys() const {
    std::set<std::string> keys;
    for (const TagWeight& weight : tags)
        if (weight.key != "name") keys.insert(weight.key);
    return {keys.begin(), keys.end()};
}

SalienceWeights defaultSalienceWeights() {
    SalienceWeights weights;
    weights.tags = defaultTags();
    return weights;
}

SalienceWeights heightSalienceWeights() {
    SalienceWeights weights;
    weights.criterion = SalienceWeights::Criterion::Height;
    weights.source = "height";
    weights.size = weights.detailedModel_m = weights.localMargin_m = weights.square = weights.junction = weights.vista = 0.0;
    return weights;
}

SalienceWeights loadSalienceWeights(const std::filesystem::path& file) {
    std::ifstream stream(file);
    if (!stream) fail(file, "cannot read the salience weights");
    json document;
    try {
        document = json::parse(stream);
    } catch (const json::exception& error) {
        fail(file, std::string("malformed JSON: ") + error.what());
    }
    if (!document.is_object()) fail(file, "salience weights must be a JSON object");
    SalienceWeights weights = defaultSalienceWeights();
    weights.source = file.string();
    for (const auto& [key, value] : document.items()) {
        if (key == "visual") {
            readSection(value, file, key, {std::pair{"height", &weights.height}, {"size", &weights.size},
                                           {"detailed_model", &weights.detailedModel_m}});
        } else if (key == "local_margin") {
            weights.localMargin_m = weightAt(value, file, key);
        } else if (key == "structural") {
            double majorRoadWeight = weights.majorRoadWeight;
            readSection(value, file, key,
                        {std::pair{"square", &weights.square}, {"square_distance", &weights.squareDistance_m},
                         {"major_junction", &weights.junction}, {"junction_distance", &weights.junctionDistance_m},
                         {"major_road_weight", &majorRoadWeight}, {"vista", &weights.vista},
                         {"vista_min_length", &weights.vistaMinLength_m}, {"vista_full_length", &weights.vistaFullLength_m},
                         {"vista_reach", &weights.vistaReach_m}, {"vista_tolerance_deg", &weights.vistaTolerance_deg}});
            if (majorRoadWeight != std::floor(majorRoadWeight) || majorRoadWeight > 64.0)
                fail(file, "structural.major_road_weight must be a whole number up to 64");
            weights.majorRoadWeight = static_cast<int>(majorRoadWeight);
            if (!(weights.vistaFullLength_m > 0.0)) fail(file, "structural.vista_full_length must be positive");
            if (weights.vistaTolerance_deg >= 90.0) fail(file, "structural.vista_tolerance_deg must be below 90");
        } else if (key == "tags") {
            if (!value.is_array()) fail(file, "\"tags\" must be an array");
            if (value.size() > 65535) fail(file, "\"tags\" has more than 65535 entries");
            weights.tags.clear();
            for (std::size_t i = 0; i < value.size(); ++i) weights.tags.push_back(readTag(value[i], file, i));
        } else {
            fail(file, "unknown key \"" + key + "\" (expected visual, tags, structural, local_margin)");
        }
    }
    return weights;
}

SalienceWeights salienceWeightsFor(const std::string& criterion) {
    if (criterion == "height") return heightSalienceWeights();
    if (criterion == "default") return defaultSalienceWeights();
    return loadSalienceWeights(criterion);
}

}  // namespace cw::generalization
