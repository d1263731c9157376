// OpenStreetMap (.osm.pbf, .osm, .osm.bz2) through libosmium: buildings, water areas, roads and the
// sea behind natural=coastline (Coastline.h).
//
// The file is decoded once into memory and its objects are sorted and de-duplicated there, so
// unsorted extracts (nyc_west_village) work like sorted ones. Then three passes run over the
// sorted objects: relations into osmium's MultipolygonManager, nodes into a location index, and
// ways through the location handler, our road/way checks and the manager, which assembles closed
// ways and multipolygon relations alike with osmium::area::Assembler.

#include "Coastline.h"
#include "SourceData.h"

#include <cw/generalization/import.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

// GCC 12 reports a false -Wstringop-overread inside osmium's AreaBuilder (it cannot see that a
// user name is always NUL-terminated in the buffer); the pragma is location-based, so it covers
// only these headers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-overread"
#include <osmium/area/assembler.hpp>
#include <osmium/area/multipolygon_manager.hpp>
#include <osmium/handler/node_locations_for_ways.hpp>
#include <osmium/index/map/flex_mem.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/memory/buffer.hpp>
#include <osmium/osm/area.hpp>
#include <osmium/osm/object_comparisons.hpp>
#include <osmium/osm/way.hpp>
#include <osmium/tags/tags_filter.hpp>
#include <osmium/thread/pool.hpp>
#pragma GCC diagnostic pop

namespace cw::generalization::detail {

namespace {

constexpr double kMetresPerFoot = 0.3048;
constexpr double kMetresPerInch = 0.0254;

// Parses a leading decimal number, accepting a comma as the decimal separator ("12,5").
bool parseNumber(const std::string& text, std::size_t& position, double& value) {
    std::string digits;
    std::size_t i = position;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const std::size_t start = i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) digits += text[i++];
    bool any = false;
    while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.' || text[i] == ',')) {
        digits += text[i] == ',' ? '.' : text[i];
        any = any || std::isdigit(static_cast<unsigned char>(text[i]));
        ++i;
    }
    if (!any || i == start) return false;
    char* end = nullptr;
    value = std::strtod(digits.c_str(), &end);
    if (end != digits.c_str() + digits.size()) return false;
    position = i;
    return true;
}

std::string lowerTrimmed(std::string_view text) {
    std::string result;
    for (const char c : text) {
        if (!std::isspace(static_cast<unsigned char>(c))) result += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return result;
}

}  // namespace

double parseLength_m(const std::string& text) {
    std::size_t position = 0;
    double value = 0.0;
    if (!parseNumber(text, position, value) || !std::isfinite(value)) return -1.0;
    const std::string unit = lowerTrimmed(std::string_view(text).substr(position));
    if (unit.empty() || unit == "m" || unit == "meter" || unit == "meters" || unit == "metre" || unit == "metres") return value;
    if (unit == "ft" || unit == "feet" || unit == "foot") return value * kMetresPerFoot;
    if (unit == "km") return value * 1000.0;
    if (unit == "cm") return value * 0.01;
    if (unit.front() == '\'') {
        // Feet, optionally followed by inches: 40' or 10'6" .
        double inches = 0.0;
        const std::string rest = unit.substr(1);
        if (!rest.empty()) {
            std::size_t inchPosition = 0;
            if (!parseNumber(rest, inchPosition, inches) || rest.substr(inchPosition) != "\"") return -1.0;
        }
        return value * kMetresPerFoot + inches * kMetresPerInch;
    }
    return -1.0;
}

namespace {

using LocationIndex = osmium::index::map::FlexMem<osmium::unsigned_object_id_type, osmium::Location>;
using LocationHandler = osmium::handler::NodeLocationsForWays<LocationIndex>;

enum class AreaKind { None, Building, Water, Square };

AreaKind areaKindOf(const osmium::TagList& tags) {
    if (const char* building = tags.get_value_by_key("building"); building && std::strcmp(building, "no") != 0) {
        return AreaKind::Building;
    }
    if (tags.has_tag("natural", "water") || tags.has_tag("waterway", "riverbank") || tags.has_tag("landuse", "reservoir")) {
        return AreaKind::Water;
    }
    if (tags.has_tag("place", "square") || (tags.has_tag("highway", "pedestrian") && tags.has_tag("area", "yes"))) {
        return AreaKind::Square;
    }
    return AreaKind::None;
}

std::string osmId(char type, osmium::object_id_type id) { return std::string("osm:") + type + std::to_string(id); }

Ring ringOf(const osmium::NodeRefList& nodes) {
    Ring ring;
    ring.reserve(nodes.size());
    for (const osmium::NodeRef& node : nodes) {
        ring.emplace_back(node.location().lon_without_check(), node.location().lat_without_check());
    }
    if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    return ring;
}

// osmium decodes PBF blobs on a thread pool. Its default pool has hardware_concurrency - 2
// threads, which is one on a 2-core machine; one more keeps both cores decoding while the main
// thread collects buffers. One pool for the process: creating threads per file would cost more
// than decoding a small extract.
osmium::thread::Pool& decoderPool() {
    static osmium::thread::Pool pool(
        static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u)));
    return pool;
}

class OsmImport {
public:
    OsmImport(const std::string& path, const ImportOptions& options) : m_options(options) {
        m_data.source = path;
        m_data.crs = "EPSG:4326";
    }

    SourceData run() {
        readAll();
        sortObjects();

        osmium::TagsFilter filter(false);
        filter.add_rule(true, osmium::TagMatcher("building"));
        filter.add_rule(true, osmium::TagMatcher("natural", "water"));
        filter.add_rule(true, osmium::TagMatcher("waterway", "riverbank"));
        filter.add_rule(true, osmium::TagMatcher("landuse", "reservoir"));
        filter.add_rule(true, osmium::TagMatcher("place", "square"));
        filter.add_rule(true, osmium::TagMatcher("highway", "pedestrian"));  // areaKindOf() wants area=yes too
        osmium::area::Assembler::config_type config;
        config.create_empty_areas = true;  // an empty area marks an invalid geometry, which we report
        osmium::area::MultipolygonManager<osmium::area::Assembler> manager(config, filter);

        // Pass 1: the relations, so the manager knows which ways to keep.
        for (osmium::OSMObject* object : m_objects) {
            if (object->type() != osmium::item_type::relation) continue;
            const auto& relation = static_cast<const osmium::Relation&>(*object);
            manager.relation(relation);
            if (manager.new_relation(relation) && areaKindOf(relation.tags()) != AreaKind::None) {
                m_candidateRelations.insert(relation.id());
            }
        }
        manager.prepare_for_lookup();

        // Passes 2 and 3: node locations, then ways (the objects are sorted, nodes first).
        LocationIndex index;
        LocationHandler locations(index);
        locations.ignore_errors();  // clipped extracts miss nodes: checked per way below
        auto& secondPass = manager.handler([this](osmium::memory::Buffer&& buffer) { handleAreas(buffer); });
        for (osmium::OSMObject* object : m_objects) {
            if (object->type() == osmium::item_type::node) {
                const auto& node = static_cast<const osmium::Node&>(*object);
                locations.node(node);
                if (node.location().valid()) m_nodeBounds_deg.add(Point2(node.location().lon(), node.location().lat()));
            } else if (object->type() == osmium::item_type::way) {
                auto& way = static_cast<osmium::Way&>(*object);
                locations.way(way);
                handleWay(way);
                secondPass.way(way);
            }
        }
        secondPass.flush();
        appendSea(m_coastline, extractBounds_deg(), m_data);

        manager.for_each_incomplete_relation([this](const osmium::relations::RelationHandle& handle) {
            if (m_candidateRelations.count(handle->id())) {
                m_data.warn(osmId('r', handle->id()), "missing relation members");
                m_candidateRelations.erase(handle->id());
            }
        });
        // A complete relation whose member ways miss node locations makes osmium's assembler throw
        // invalid_location, which the manager swallows: these are the candidates still unanswered.
        std::vector<osmium::object_id_type> unanswered(m_candidateRelations.begin(), m_candidateRelations.end());
        std::sort(unanswered.begin(), unanswered.end());
        for (const osmium::object_id_type id : unanswered) m_data.warn(osmId('r', id), "missing node locations");
        for (const auto& [id, way] : m_candidateWays) m_failedWays.push_back(way);
        std::sort(m_failedWays.begin(), m_failedWays.end(), [](const osmium::Way* a, const osmium::Way* b) { return a->id() < b->id(); });
        // Closed ways that osmium could not assemble (self-intersections, for one) are kept as
        // their raw ring: the merge step repairs or rejects them with its own warnings.
        for (const osmium::Way* way : m_failedWays) addPolygons(*way, osmId('w', way->id()), {Polygon{ringOf(way->nodes()), {}}});
        return std::move(m_data);
    }

private:
    void readAll() {
        try {
            osmium::io::File file(m_data.source);
            // .xml and other suffixes osmium does not know: importInputs() sniffed them as OSM XML.
            if (file.format() == osmium::io::file_format::unknown) file.set_format(osmium::io::file_format::xml);
            osmium::io::Reader reader(file, osmium::io::read_meta::no, decoderPool());
            const osmium::io::Header header = reader.header();  // a copy: boxes() refers into it
            for (const osmium::Box& box : header.boxes()) {
                if (!box.valid()) continue;
                m_headerBounds_deg.add(Point2(box.bottom_left().lon(), box.bottom_left().lat()));
                m_headerBounds_deg.add(Point2(box.top_right().lon(), box.top_right().lat()));
            }
            while (osmium::memory::Buffer buffer = reader.read()) m_buffers.push_back(std::move(buffer));
            reader.close();
        } catch (const std::exception& error) {
            throwInputError(m_data.source, std::string("malformed OSM data: ") + error.what());
        }
    }

    void sortObjects() {
        for (osmium::memory::Buffer& buffer : m_buffers) {
            for (osmium::OSMObject& object : buffer.select<osmium::OSMObject>()) {
                const osmium::item_type type = object.type();
                if (type == osmium::item_type::node || type == osmium::item_type::way || type == osmium::item_type::relation) {
                    m_objects.push_back(&object);
                }
            }
        }
        std::stable_sort(m_objects.begin(), m_objects.end(), osmium::object_order_type_id_version{});
        // Keep the last (newest) version of an object that occurs twice: osmium's relation
        // manager requires unique ids, and a merged extract can repeat objects.
        std::vector<osmium::OSMObject*> unique;
        unique.reserve(m_objects.size());
        for (osmium::OSMObject* object : m_objects) {
            if (!unique.empty() && unique.back()->type() == object->type() && unique.back()->id() == object->id()) {
                unique.back() = object;
            } else {
                unique.push_back(object);
            }
        }
        m_objects = std::move(unique);
    }

    static bool allLocationsValid(const osmium::WayNodeList& nodes) {
        return std::all_of(nodes.begin(), nodes.end(), [](const osmium::NodeRef& node) { return node.location().valid(); });
    }

    void handleWay(const osmium::Way& way) {
        const osmium::TagList& tags = way.tags();
        if (const char* highway = tags.get_value_by_key("highway")) addRoad(way, highway);
        if (tags.has_tag("natural", "coastline")) addCoastline(way);

        const osmium::WayNodeList& nodes = way.nodes();
        if (nodes.size() < 4 || nodes.front().ref() != nodes.back().ref()) return;
        if (tags.has_tag("area", "no") || areaKindOf(tags) == AreaKind::None) return;
        if (!allLocationsValid(nodes)) {
            m_data.warn(osmId('w', way.id()), "missing node locations");
        } else {
            m_candidateWays.emplace(way.id(), &way);
        }
    }

    void addRoad(const osmium::Way& way, const char* highway) {
        const int weight = roadWeightForHighway(highway, m_options.includeMinorWays);
        if (weight <= 0 || way.tags().has_tag("area", "yes")) return;
        Road road;
        road.sourceId = osmId('w', way.id());
        if (const char* name = way.tags().get_value_by_key("name")) road.name = name;
        else if (const char* ref = way.tags().get_value_by_key("ref")) road.name = ref;
        road.weight = weight;
        // A way cut by the extract's edge keeps its pieces that have locations.
        bool cut = false;
        auto finishPiece = [&] {
            if (road.line.size() >= 2) m_data.roads.push_back(road);
            road.line.clear();
        };
        for (const osmium::NodeRef& node : way.nodes()) {
            if (!node.location().valid()) {
                cut = true;
                finishPiece();
                continue;
            }
            road.line.emplace_back(node.location().lon_without_check(), node.location().lat_without_check());
        }
        finishPiece();
        if (cut) m_data.warn(road.sourceId, "missing node locations (road cut at the gap)");
    }

    // A way cut by the extract's edge gives its pieces with locations: their ends that match no
    // other coastline way lie near the edge, where appendSea() carries them on to the bounds.
    void addCoastline(const osmium::Way& way) {
        CoastlineWay piece;
        piece.wayId = way.id();
        auto finishPiece = [&] {
            if (piece.nodeIds.size() >= 2) m_coastline.push_back(piece);
            piece.nodeIds.clear();
            piece.lonLat_deg.clear();
        };
        for (const osmium::NodeRef& node : way.nodes()) {
            if (!node.location().valid()) {
                finishPiece();
                continue;
            }
            piece.nodeIds.push_back(node.ref());
            piece.lonLat_deg.emplace_back(node.location().lon_without_check(), node.location().lat_without_check());
        }
        finishPiece();
    }

    // The file header's bounds where it has them (the extract's cut), else the box of the nodes read.
    geometry::Box2 extractBounds_deg() const { return m_headerBounds_deg.empty() ? m_nodeBounds_deg : m_headerBounds_deg; }

    void handleAreas(osmium::memory::Buffer& buffer) {
        for (const osmium::Area& area : buffer.select<osmium::Area>()) {
            const char type = area.from_way() ? 'w' : 'r';
            const osmium::object_id_type id = area.orig_id();
            if (area.from_way()) {
                const auto candidate = m_candidateWays.find(id);
                if (candidate == m_candidateWays.end()) continue;
                if (area.outer_rings().empty()) {
                    m_failedWays.push_back(candidate->second);
                    m_candidateWays.erase(candidate);
                    continue;
                }
                m_candidateWays.erase(candidate);
            } else {
                if (!m_candidateRelations.erase(id)) continue;
                if (area.outer_rings().empty()) {
                    m_data.warn(osmId(type, id), "invalid multipolygon geometry");
                    continue;
                }
            }
            std::vector<Polygon> polygons;
            for (const osmium::OuterRing& outer : area.outer_rings()) {
                Polygon polygon{ringOf(outer), {}};
                for (const osmium::InnerRing& inner : area.inner_rings(outer)) polygon.holes.push_back(ringOf(inner));
                polygons.push_back(std::move(polygon));
            }
            addPolygons(area, osmId(type, id), std::move(polygons));
        }
    }

    // Height from the tags, in order: `height`, then `building:levels` (+ half a level per
    // `roof:levels`, since a pitched roof storey is about half the volume of a full one),
    // otherwise left to assignMissingHeights().
    void assignHeight(const osmium::TagList& tags, const std::string& id, Building& building) {
        if (const char* height = tags.get_value_by_key("height")) {
            const double height_m = parseLength_m(height);
            if (height_m > 0.0) {
                building.height_m = height_m;
                building.heightSource = HeightSource::Measured;
                return;
            }
            m_data.warn(id, "invalid height tag");
        }
        if (const char* levels = tags.get_value_by_key("building:levels")) {
            const double levelCount = parseLength_m(levels);  // a plain number; units would be wrong here
            double roofLevelCount = 0.0;
            if (const char* roofLevels = tags.get_value_by_key("roof:levels")) roofLevelCount = std::max(0.0, parseLength_m(roofLevels));
            const double height_m = (levelCount + 0.5 * roofLevelCount) * m_options.metresPerLevel;
            if (levelCount >= 0.0 && height_m > 0.0) {
                building.height_m = height_m;
                building.heightSource = HeightSource::Levels;
                return;
            }
            m_data.warn(id, "invalid building:levels tag");
        }
        building.height_m = 0.0;
        building.heightSource = HeightSource::Rule;
    }

    void addPolygons(const osmium::OSMObject& object, const std::string& id, std::vector<Polygon> polygons) {
        const osmium::TagList& tags = object.tags();
        const AreaKind kind = areaKindOf(tags);
        for (std::size_t i = 0; i < polygons.size(); ++i) {
            // A multipolygon with several outer rings becomes one feature per ring: "osm:r45", "osm:r45#2", ...
            const std::string partId = i == 0 ? id : id + "#" + std::to_string(i + 1);
            if (kind == AreaKind::Water) {
                m_data.water.push_back(WaterArea{partId, std::move(polygons[i])});
                continue;
            }
            if (kind == AreaKind::Square) {
                m_data.squares.push_back(Square{partId, std::move(polygons[i])});
                continue;
            }
            Building building;
            building.sourceId = partId;
            if (const char* name = tags.get_value_by_key("name")) building.name = name;
            for (const osmium::Tag& tag : tags) {
                const auto& kept = m_options.keptTags;
                if (std::find(kept.begin(), kept.end(), tag.key()) != kept.end()) building.tags.push_back(Tag{tag.key(), tag.value()});
            }
            building.footprint = std::move(polygons[i]);
            assignHeight(tags, partId, building);
            m_data.buildings.push_back(std::move(building));
        }
    }

    const ImportOptions& m_options;
    SourceData m_data;
    std::vector<osmium::memory::Buffer> m_buffers;
    std::vector<osmium::OSMObject*> m_objects;
    std::unordered_set<osmium::object_id_type> m_candidateRelations;
    std::unordered_map<osmium::object_id_type, const osmium::Way*> m_candidateWays;
    std::vector<const osmium::Way*> m_failedWays;
    std::vector<CoastlineWay> m_coastline;
    geometry::Box2 m_headerBounds_deg, m_nodeBounds_deg;
};

}  // namespace

SourceData readOsm(const std::string& path, const ImportOptions& options) {
    return OsmImport(path, options).run();
}

}  // namespace cw::generalization::detail
