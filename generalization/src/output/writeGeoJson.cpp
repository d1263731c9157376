// GeoJSON export, one FeatureCollection per LOA.
//
// Coordinates are RFC 7946 WGS84 longitude/latitude with 7 decimals (about 1 cm): city frame + frame
// origin gives the frame CRS, which PROJ takes to EPSG:4326. A city whose frame is not georeferenced
// (crs empty or "LOCAL") has no way to lon/lat; its files carry the city frame metres (3 decimals,
// origin not added) unchanged, since RFC 7946 dropped the "crs" member that could have said so.
//
// The text is assembled in one reserved string with std::to_chars: nlohmann::json would build a DOM
// of every coordinate first, several times slower and larger for a 62k-building city.

#include <cw/core/AtomicFile.h>
#include <cw/generalization/export.h>
#include <cw/materials/Category.h>
#include <cw/materials/FacadeDraw.h>
#include <cw/materials/MaterialLibrary.h>

#include "CrsTransform.h"
#include "ClipperConvert.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_set>
#include <vector>

namespace cw::generalization {
namespace {

constexpr int kDegreeDecimals = 7;
constexpr int kMetreDecimals = 3;

bool isGeoreferenced(const GeoFrame& frame) {
    std::string crs = frame.crs;
    std::transform(crs.begin(), crs.end(), crs.begin(), [](unsigned char c) { return std::toupper(c); });
    return !crs.empty() && crs != "LOCAL";
}

class JsonText {
public:
    JsonText() { m_text.reserve(1 << 20); }

    std::string& text() { return m_text; }
    void raw(std::string_view text) { m_text += text; }
    void raw(char c) { m_text += c; }

    void fixed(double value, int decimals) {
        if (!std::isfinite(value)) {
            m_text += "null";
            return;
        }
        char buffer[64];
        const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
        m_text.append(buffer, result.ptr);
    }
    void number(double value) {
        if (!std::isfinite(value)) {
            m_text += "null";
            return;
        }
        char buffer[64];
        const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
        m_text.append(buffer, result.ptr);
    }
    void integer(std::int64_t value) {
        char buffer[24];
        const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
        m_text.append(buffer, result.ptr);
    }
    void id(FeatureId value) {
        if (value == kNoFeature) {
            m_text += "null";
        } else {
            integer(value);
        }
    }
    void string(std::string_view value) {
        m_text += '"';
        for (const char c : value) {
            switch (c) {
            case '"': m_text += "\\\""; break;
            case '\\': m_text += "\\\\"; break;
            case '\n': m_text += "\\n"; break;
            case '\r': m_text += "\\r"; break;
            case '\t': m_text += "\\t"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    static constexpr char kHex[] = "0123456789abcdef";
                    m_text += "\\u00";
                    m_text += kHex[(c >> 4) & 0xf];
                    m_text += kHex[c & 0xf];
                } else {
                    m_text += c;  // UTF-8 passes through
                }
            }
        }
        m_text += '"';
    }
    /// `,"key":` (or without the comma for the first member of an object).
    void key(std::string_view name, bool first = false) {
        if (!first) m_text += ',';
        m_text += '"';
        m_text += name;
        m_text += "\":";
    }

private:
    std::string m_text;
};

class GeoJsonWriter {
public:
    /// Without a transformation the city frame is written as it is, origin not added.
    GeoJsonWriter(const CityModel& city, std::optional<CrsTransform> toWgs84)
        : m_origin(toWgs84 ? city.frame.origin : Point2(0.0)), m_toWgs84(std::move(toWgs84)),
          m_decimals(m_toWgs84 ? kDegreeDecimals : kMetreDecimals) {}

    std::string& text() { return m_json.text(); }

    void begin() {
        m_json.text().clear();
        m_json.raw(R"({"type":"FeatureCollection","features":[)");
        m_firstFeature = true;
    }
    void end() { m_json.raw("]}\n"); }

    /// Starts a feature: writes its geometry and opens its properties after kind, id,
    /// generalizes_to and height. The caller adds further properties and calls endFeature().
    void beginFeature(const Polygon& polygon, std::string_view kind, FeatureId id, FeatureId generalizesTo,
                      std::optional<double> height_m) {
        m_json.raw(m_firstFeature ? "\n" : ",\n");
        m_firstFeature = false;
        m_json.raw(R"({"type":"Feature",)");
        if (id != kNoFeature) {  // RFC 7946 3.2: a string or number, so no null
            m_json.key("id", true);
            m_json.integer(id);
            m_json.raw(',');
        }
        m_json.raw(R"("geometry":)");
        geometry(polygon);
        m_json.raw(R"(,"properties":{)");
        m_json.key("kind", true);
        m_json.string(kind);
        m_json.key("id");
        m_json.id(id);
        m_json.key("generalizes_to");
        m_json.id(generalizesTo);
        m_json.key("height");
        if (height_m) {
            m_json.number(*height_m);
        } else {
            m_json.raw("null");
        }
    }
    JsonText& json() { return m_json; }
    void endFeature() { m_json.raw("}}"); }

private:
    // Transforms a ring to output coordinates and orients it; false when nothing usable remains.
    bool prepareRing(const Ring& ring, bool counterClockwise) {
        m_ring.clear();
        for (const Point2& point : ring) m_ring.push_back(point + m_origin);
        if (m_toWgs84) m_toWgs84->transform(m_ring);
        std::erase_if(m_ring, [](const Point2& p) { return !std::isfinite(p.x) || !std::isfinite(p.y); });
        if (m_ring.size() < 3) return false;
        const double area = signedArea_m2(m_ring);
        if (area == 0.0) return false;
        // The right-hand rule of RFC 7946 section 3.1.6; the transformation could mirror, and the
        // input's orientation is a convention, not a guarantee.
        if ((area > 0.0) != counterClockwise) std::reverse(m_ring.begin(), m_ring.end());
        return true;
    }

    void writeRing() {
        m_json.raw('[');
        for (std::size_t i = 0; i <= m_ring.size(); ++i) {
            const Point2& point = m_ring[i % m_ring.size()];  // the first position repeated at the end
            if (i > 0) m_json.raw(',');
            m_json.raw('[');
            m_json.fixed(point.x, m_decimals);
            m_json.raw(',');
            m_json.fixed(point.y, m_decimals);
            m_json.raw(']');
        }
        m_json.raw(']');
    }

    void geometry(const Polygon& polygon) {
        if (!prepareRing(polygon.outer, true)) {
            m_json.raw("null");  // RFC 7946 3.2: an unlocated feature
            return;
        }
        m_json.raw(R"({"type":"Polygon","coordinates":[)");
        writeRing();
        for (const Ring& hole : polygon.holes) {
            if (!prepareRing(hole, false)) continue;
            m_json.raw(',');
            writeRing();
        }
        m_json.raw("]}");
    }

    Point2 m_origin;
    std::optional<CrsTransform> m_toWgs84;
    int m_decimals;
    JsonText m_json;
    std::vector<Point2> m_ring;
    bool m_firstFeature = true;
};

std::filesystem::path loaFile(const std::filesystem::path& directory, int level, std::string_view extension) {
    return directory / ("loa" + std::to_string(level) + std::string(extension));
}

// `,"style":"brick","materials":{"wall":"brick_red",...}` for building `index`, if it has a look.
void writeLook(JsonText& json, const BuildingLooks& looks, std::size_t index) {
    if (!looks.library || !looks.perBuilding || index >= looks.perBuilding->size()) return;
    const materials::BuildingMaterials& drawn = (*looks.perBuilding)[index];
    const materials::MaterialLibrary& library = *looks.library;
    json.key("style");
    if (drawn.style < library.styles.size()) {
        json.string(library.styles[drawn.style].name);
    } else {
        json.raw("null");
    }
    json.key("materials");
    json.raw('{');
    bool first = true;
    for (std::size_t c = 0; c < materials::kCategoryCount; ++c) {
        const std::int32_t material = drawn.material[c];
        if (material < 0 || static_cast<std::size_t>(material) >= library.materials.size()) continue;
        json.key(materials::categoryName(static_cast<materials::Category>(c)), first);
        json.string(library.materials[static_cast<std::size_t>(material)].name);
        first = false;
    }
    json.raw('}');
}

void writeSalience(JsonText& json, const SalienceNotes& salience, const Building& building, std::size_t index) {
    if (!salience.perBuilding || !salience.weights || index >= salience.perBuilding->size()) return;
    const BuildingSalience& notes = (*salience.perBuilding)[index];
    json.key("salience");
    json.number(notes.score);
    json.key("reasons");
    json.raw('[');
    bool first = true;
    for (const std::string& reason : reasonsOf(notes, building, *salience.weights)) {
        if (!first) json.raw(',');
        first = false;
        json.string(reason);
    }
    json.raw(']');
}

void writeName(JsonText& json, const Building& building) {
    json.key("name");
    if (building.name.empty()) {
        json.raw("null");
    } else {
        json.string(building.name);
    }
}

// loa0.geojson: every source building as it is, with its look.
void writeCityAsItIs(GeoJsonWriter& writer, const std::filesystem::path& file, const CityModel& city,
                     const BuildingLooks& looks) {
    writer.begin();
    JsonText& json = writer.json();
    for (std::size_t index = 0; index < city.buildings.size(); ++index) {
        const Building& building = city.buildings[index];
        writer.beginFeature(building.footprint, "building", static_cast<FeatureId>(index), kNoFeature, building.height_m);
        writeName(json, building);
        json.key("source_id");
        json.string(building.sourceId);
        writeLook(json, looks, index);
        writer.endFeature();
    }
    writer.end();
    writeFileAtomically(file, std::string_view(writer.text()));
}

}  // namespace

void writeGeoJson(const std::filesystem::path& directory, const CityModel& city, const GeneralizedCity& generalized,
                  const BuildingLooks& looks, const SalienceNotes& salience) {
    const bool cityAsItIs = looks.library != nullptr && looks.perBuilding != nullptr;
    if (generalized.loas.empty() && !cityAsItIs) return;
    const std::filesystem::path firstFile =
        loaFile(directory, cityAsItIs ? 0 : generalized.loas.front().level, ".geojson");
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error) {
        throw std::runtime_error("cannot write " + firstFile.string() + ": cannot create the directory: " +
                                 error.message());
    }

    std::optional<CrsTransform> toWgs84;
    if (isGeoreferenced(city.frame)) {
        try {
            toWgs84.emplace(city.frame.crs, "EPSG:4326");
        } catch (const std::exception& exception) {
            throw std::runtime_error("cannot write " + firstFile.string() + ": " + exception.what());
        }
    }
    GeoJsonWriter writer(city, std::move(toWgs84));
    if (cityAsItIs) writeCityAsItIs(writer, firstFile, city, looks);

    // The highest hierarchy level each building reaches.
    std::vector<int> hierarchyLevel(city.buildings.size(), -1);
    for (std::size_t level = 0; level < generalized.hierarchy.levels.size(); ++level) {
        for (const std::uint32_t building : generalized.hierarchy.levels[level]) {
            if (building < hierarchyLevel.size()) hierarchyLevel[building] = static_cast<int>(level);
        }
    }
    std::vector<bool> dynamic(city.buildings.size(), false);
    for (const DynamicLandmark& landmark : generalized.dynamicLandmarks) {
        if (landmark.building < dynamic.size()) dynamic[landmark.building] = true;
    }

    for (std::size_t loaIndex = 0; loaIndex < generalized.loas.size(); ++loaIndex) {
        const Loa& loa = generalized.loas[loaIndex];
        const Loa* next = loaIndex + 1 < generalized.loas.size() ? &generalized.loas[loaIndex + 1] : nullptr;
        const std::filesystem::path file = loaFile(directory, loa.level, ".geojson");
        writer.begin();
        JsonText& json = writer.json();

        for (const Cell& cell : loa.cells) {
            writer.beginFeature(cell.polygon, "cell", cell.id, cell.generalizesTo, std::nullopt);
            json.key("building_count");
            json.integer(cell.stats.buildingCount);
            json.key("footprint_area_m2");
            json.number(cell.stats.footprintArea_m2);
            json.key("mean_height_m");
            json.number(cell.stats.meanHeight_m);
            json.key("height_variance_m2");
            json.number(cell.stats.heightVariance_m2);
            writer.endFeature();
        }
        for (const Block& block : loa.blocks) {
            writer.beginFeature(block.polygon, "block", block.id, block.generalizesTo, block.height_m);
            json.key("coverage");
            json.number(block.coverage);
            json.key("building_count");
            json.integer(block.buildingCount);
            json.key("cell");
            json.id(block.cell);
            writer.endFeature();
        }

        std::unordered_set<std::uint32_t> nextLandmarks;
        if (next) nextLandmarks.insert(next->landmarks.begin(), next->landmarks.end());
        for (const std::uint32_t index : loa.landmarks) {
            if (index >= city.buildings.size()) continue;
            const Building& building = city.buildings[index];
            // At the next LOA a landmark stays itself or is absorbed by the block it falls into.
            FeatureId generalizesTo = kNoFeature;
            if (next && nextLandmarks.contains(index)) {
                generalizesTo = index;
            } else if (next && index < next->buildingGeneralizesTo.size()) {
                generalizesTo = next->buildingGeneralizesTo[index];
            }
            writer.beginFeature(building.footprint, "landmark", index, generalizesTo, building.height_m);
            writeName(json, building);
            json.key("hierarchy_level");
            if (hierarchyLevel[index] >= 0) {
                json.integer(hierarchyLevel[index]);
            } else {
                json.raw("null");
            }
            json.key("dynamic");
            json.raw(dynamic[index] ? "true" : "false");
            json.key("source_id");
            json.string(building.sourceId);
            writeLook(json, looks, index);
            writeSalience(json, salience, building, index);
            writer.endFeature();
        }
        for (const Area& road : loa.roads) {
            writer.beginFeature(road.polygon, "road", road.id, kNoFeature, std::nullopt);
            json.key("weight");
            json.integer(road.weight);
            writer.endFeature();
        }
        for (const Area& water : loa.water) {
            writer.beginFeature(water.polygon, "water", water.id, kNoFeature, std::nullopt);
            writer.endFeature();
        }
        writer.end();
        writeFileAtomically(file, std::string_view(writer.text()));
    }
}

}  // namespace cw::generalization
