// importInputs(): picks a reader per input, then merges all readers' features into one city frame
// with one set of repairs, so every format is cleaned the same way.

#include "ClipperConvert.h"
#include "CrsTransform.h"
#include "SourceData.h"
#include "geometry/predicates.h"

#include <cw/generalization/import.h>
#include <cw/generalization/synthetic.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cw::generalization {

namespace {

using detail::SourceData;
using detail::throwInputError;

constexpr std::string_view kSyntheticPrefix = "synthetic:";
constexpr std::array<std::string_view, 4> kSyntheticNames{"tiny", "small", "berlin", "superblocks"};
// Rings smaller than this are slivers of digitizing noise, not buildings (a 10 x 10 cm square).
constexpr double kMinRingArea_m2 = 0.01;

enum class Format { Osm, Gdal, CityGml, CadManifest };

std::string lowercase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

bool endsWith(const std::string& text, std::string_view suffix) {
    return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string head(const std::string& path, std::size_t bytes) {
    std::ifstream stream(path, std::ios::binary);
    std::string text(bytes, '\0');
    stream.read(text.data(), static_cast<std::streamsize>(bytes));
    text.resize(static_cast<std::size_t>(stream.gcount()));
    return text;
}

// By extension first; .xml and .json are shared by several formats and are told apart by content.
Format detectFormat(const std::string& path) {
    std::error_code error;
    if (!std::filesystem::exists(path, error)) throwInputError(path, "file not found");
    if (std::filesystem::is_directory(path, error)) return Format::Gdal;  // a shapefile folder, a FileGDB
    const std::string name = lowercase(std::filesystem::path(path).filename().string());
    for (std::string_view suffix : {".osm.pbf", ".pbf", ".osm", ".osm.bz2", ".osm.gz", ".osc"}) {
        if (endsWith(name, suffix)) return Format::Osm;
    }
    if (endsWith(name, ".gml") || endsWith(name, ".citygml")) return Format::CityGml;
    if (endsWith(name, ".xml")) {
        const std::string text = head(path, 4096);
        if (text.find("<osm") != std::string::npos) return Format::Osm;
        if (text.find("CityModel") != std::string::npos) return Format::CityGml;
        throwInputError(path, "unknown XML format (neither OSM nor CityGML)");
    }
    if (endsWith(name, ".json")) {
        const std::string text = head(path, 4096);
        if (text.find("\"FeatureCollection\"") != std::string::npos || text.find("\"Feature\"") != std::string::npos) {
            return Format::Gdal;
        }
        return Format::CadManifest;
    }
    // .shp, .gpkg, .geojson and whatever else OGR opens; readGdal() reports what it cannot.
    return Format::Gdal;
}

std::string knownSyntheticNames() {
    std::string names;
    for (std::string_view name : kSyntheticNames) {
        if (!syntheticCityPreset(name)) continue;
        if (!names.empty()) names += ", ";
        names += name;
    }
    return names;
}

// A generated city as reader output: back to absolute frame coordinates, CAD footprints
// relative to their models, so it merges like any other projected source.
SourceData sourceFromCity(CityModel city, const std::string& input) {
    SourceData data;
    data.source = input;
    data.crs = city.frame.crs;
    const Point2 origin = city.frame.origin;
    auto shift = [](Ring& ring, Point2 offset) {
        for (Point2& point : ring) point += offset;
    };
    for (CadModel& model : city.cadModels) {
        model.position_m.x += origin.x;
        model.position_m.y += origin.y;
    }
    for (Building& building : city.buildings) {
        Point2 offset = origin;
        if (building.cadModel >= 0 && static_cast<std::size_t>(building.cadModel) < city.cadModels.size()) {
            const glm::dvec3& position = city.cadModels[static_cast<std::size_t>(building.cadModel)].position_m;
            offset = origin - Point2(position.x, position.y);
        }
        shift(building.footprint.outer, offset);
        for (Ring& hole : building.footprint.holes) shift(hole, offset);
    }
    for (Road& road : city.roads) shift(road.line, origin);
    for (WaterArea& water : city.water) {
        shift(water.area.outer, origin);
        for (Ring& hole : water.area.holes) shift(hole, origin);
    }
    for (Square& square : city.squares) {
        shift(square.area.outer, origin);
        for (Ring& hole : square.area.holes) shift(hole, origin);
    }
    data.buildings = std::move(city.buildings);
    data.roads = std::move(city.roads);
    data.water = std::move(city.water);
    data.squares = std::move(city.squares);
    data.cadModels = std::move(city.cadModels);
    data.warnings = std::move(city.warnings);
    return data;
}

CityModel generateSynthetic(const std::string& input) {
    const std::string name = input.substr(kSyntheticPrefix.size());
    const std::optional<SyntheticCitySpec> spec = syntheticCityPreset(name);
    if (!spec) throwInputError(input, "unknown synthetic city '" + name + "' (known: " + knownSyntheticNames() + ")");
    return generateSyntheticCity(*spec);
}

void readInput(const std::string& input, const ImportOptions& options, std::vector<SourceData>& sources) {
    if (input.rfind(kSyntheticPrefix, 0) == 0) {
        sources.push_back(sourceFromCity(generateSynthetic(input), input));
        return;
    }
    switch (detectFormat(input)) {
        case Format::Osm: sources.push_back(detail::readOsm(input, options)); break;
        case Format::CityGml: sources.push_back(detail::readCityGml(input, options)); break;
        case Format::CadManifest: sources.push_back(detail::readCadManifest(input, options)); break;
        case Format::Gdal: {
            std::vector<SourceData> layers = detail::readGdal(input, options);
            if (layers.empty()) throwInputError(input, "no layers");
            for (SourceData& layer : layers) sources.push_back(std::move(layer));
            break;
        }
    }
}

bool isGeoreferenced(const SourceData& source) {
    return source.crs != detail::kLocalCrs && source.crs != detail::kCityFrameCrs;
}

// ---- geometry clean-up ------------------------------------------------------------------------

// Drops repeated consecutive vertices (equal to the millimetre, Clipper's resolution) and the
// repeated closing vertex.
void dropRepeatedVertices(std::vector<Point2>& points, bool closed) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (kept > 0 && toClipper(points[i]) == toClipper(points[kept - 1])) continue;
        points[kept++] = points[i];
    }
    points.resize(kept);
    if (closed) {
        while (points.size() > 1 && toClipper(points.front()) == toClipper(points.back())) points.pop_back();
    }
}

bool isUsableRing(const Ring& ring) { return ring.size() >= 3 && std::abs(signedArea_m2(ring)) >= kMinRingArea_m2; }

// True when any two edges of the polygon's rings meet other than at the vertex that joins
// neighbours in one ring; a spike (an edge folding back onto its neighbour) counts too. A sweep over
// x keeps it near linear for the usual building of a few dozen vertices and for big rings. The
// predicates are the kernel's exact ones: a ring that touches itself within rounding is invalid too.
bool selfIntersects(const Polygon& polygon) {
    struct Edge {
        Point2 a, b;
        double minX, maxX;
        std::uint32_t ring, index, ringSize;
    };
    std::vector<Edge> edges;
    auto addRing = [&](const Ring& ring, std::uint32_t ringIndex) {
        const auto n = static_cast<std::uint32_t>(ring.size());
        for (std::uint32_t i = 0; i < n; ++i) {
            const Point2 a = ring[i], b = ring[(i + 1) % n];
            edges.push_back({a, b, std::min(a.x, b.x), std::max(a.x, b.x), ringIndex, i, n});
        }
    };
    addRing(polygon.outer, 0);
    for (std::size_t h = 0; h < polygon.holes.size(); ++h) addRing(polygon.holes[h], static_cast<std::uint32_t>(h + 1));
    std::sort(edges.begin(), edges.end(), [](const Edge& l, const Edge& r) { return l.minX < r.minX; });
    for (std::size_t i = 0; i < edges.size(); ++i) {
        const Edge& e = edges[i];
        for (std::size_t j = i + 1; j < edges.size() && edges[j].minX <= e.maxX; ++j) {
            const Edge& f = edges[j];
            if (std::max(std::min(e.a.y, e.b.y), std::min(f.a.y, f.b.y)) > std::min(std::max(e.a.y, e.b.y), std::max(f.a.y, f.b.y))) {
                continue;
            }
            if (e.ring == f.ring) {
                const std::uint32_t n = e.ringSize;
                const bool fFollowsE = (e.index + 1) % n == f.index;
                const bool eFollowsF = (f.index + 1) % n == e.index;
                if (fFollowsE || eFollowsF) {
                    // Neighbours share a vertex; they only conflict when one folds back onto the other.
                    const Edge& first = fFollowsE ? e : f;
                    const Edge& second = fFollowsE ? f : e;
                    const Point2 u = first.b - first.a, v = second.b - second.a;
                    if (geometry::orientationSign(first.a, first.b, second.b) == 0 && (u.x * v.x + u.y * v.y) < 0.0) return true;
                    continue;
                }
            }
            if (geometry::segmentsIntersect(e.a, e.b, f.a, f.b)) return true;
        }
    }
    return false;
}

// The polygon made valid: the outer ring resolved with the non-zero rule (a bow-tie keeps both
// lobes), minus the holes. May give several polygons or none.
std::vector<Polygon> repair(const Polygon& polygon) {
    ClipperLib::Clipper clipper;
    clipper.AddPath(toClipperPath(polygon.outer), ClipperLib::ptSubject, true);
    ClipperLib::Paths holes;
    for (const Ring& hole : polygon.holes) holes.push_back(toClipperPath(hole));
    clipper.AddPaths(holes, ClipperLib::ptClip, true);
    ClipperLib::PolyTree tree;
    clipper.Execute(ClipperLib::ctDifference, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    std::vector<Polygon> result;
    for (Polygon& piece : polygonsFromTree(tree)) {
        if (std::abs(signedArea_m2(piece.outer)) >= kMinRingArea_m2) result.push_back(std::move(piece));
    }
    return result;
}

// ---- the merge --------------------------------------------------------------------------------

class Merge {
public:
    Merge(std::vector<SourceData>& sources, std::span<const std::string> inputs) : m_sources(sources), m_inputs(inputs) {}

    CityModel run() {
        chooseFrameCrs();
        for (SourceData& source : m_sources) project(source);
        chooseOrigin();
        for (SourceData& source : m_sources) append(source);
        if (m_city.buildings.empty() && m_city.roads.empty()) {
            std::string names;
            for (const std::string& input : m_inputs) names += (names.empty() ? "" : ", ") + input;
            throw InputError(names + ": no buildings or roads in the input");
        }
        return std::move(m_city);
    }

private:
    template <typename Function>
    static void forEachPoint(SourceData& source, Function&& function) {
        auto ring = [&](Ring& points) {
            for (Point2& point : points) function(point);
        };
        for (Building& building : source.buildings) {
            if (building.cadModel >= 0) continue;  // relative to its model, see SourceData
            ring(building.footprint.outer);
            for (Ring& hole : building.footprint.holes) ring(hole);
            for (BuildingSurface& surface : building.surfaces) ring(surface.xy);
        }
        for (Road& road : source.roads) ring(road.line);
        for (WaterArea& water : source.water) {
            ring(water.area.outer);
            for (Ring& hole : water.area.holes) ring(hole);
        }
        for (Square& square : source.squares) {
            ring(square.area.outer);
            for (Ring& hole : square.area.holes) ring(hole);
        }
        for (CadModel& model : source.cadModels) {
            Point2 position(model.position_m.x, model.position_m.y);
            function(position);
            model.position_m.x = position.x;
            model.position_m.y = position.y;
        }
    }

    // The first georeferenced input's CRS if projected; a geographic one is replaced by the UTM
    // zone of its data's centre, so the city frame is always metric.
    void chooseFrameCrs() {
        for (SourceData& source : m_sources) {
            if (!isGeoreferenced(source)) continue;
            Point2 low(std::numeric_limits<double>::infinity()), high(-std::numeric_limits<double>::infinity());
            forEachPoint(source, [&](Point2& point) {
                if (!std::isfinite(point.x) || !std::isfinite(point.y)) return;
                low = glm::min(low, point);
                high = glm::max(high, point);
            });
            if (!(low.x <= high.x)) continue;  // no data to place
            if (isGeographicCrs(source.crs)) {
                const Point2 centre = 0.5 * (low + high);
                m_city.frame.crs = utmCrsFor(centre.x, centre.y);
            } else {
                m_city.frame.crs = source.crs;
            }
            return;
        }
        // Nothing georeferenced: local metres, as the data gives them.
        m_city.frame.crs = detail::kLocalCrs;
    }

    void project(SourceData& source) {
        if (!isGeoreferenced(source) || source.crs == m_city.frame.crs || m_city.frame.crs == detail::kLocalCrs) return;
        std::optional<CrsTransform> transform;
        try {
            transform.emplace(source.crs, m_city.frame.crs);
        } catch (const std::exception& error) {
            throwInputError(source.source, error.what());
        }
        // One batched PROJ call per source: per-point calls would dominate the import time.
        std::vector<Point2> points;
        forEachPoint(source, [&](Point2& point) { points.push_back(point); });
        transform->transform(points);
        std::size_t next = 0;
        forEachPoint(source, [&](Point2& point) { point = points[next++]; });
    }

    void chooseOrigin() {
        Point2 low(std::numeric_limits<double>::infinity()), high(-std::numeric_limits<double>::infinity());
        for (SourceData& source : m_sources) {
            if (source.crs == detail::kCityFrameCrs) continue;  // already relative to the origin
            forEachPoint(source, [&](Point2& point) {
                if (!std::isfinite(point.x) || !std::isfinite(point.y)) return;
                low = glm::min(low, point);
                high = glm::max(high, point);
            });
        }
        if (low.x <= high.x) {
            const Point2 centre = 0.5 * (low + high);
            m_city.frame.origin = Point2(std::round(centre.x), std::round(centre.y));
        }
    }

    static bool allFinite(const Ring& ring) {
        return std::all_of(ring.begin(), ring.end(), [](Point2 p) { return std::isfinite(p.x) && std::isfinite(p.y); });
    }

    // Moves a polygon into the city frame and makes it valid: repeated vertices go, outer rings
    // turn counter-clockwise and holes clockwise, slivers are dropped, self-intersections repaired.
    std::vector<Polygon> cleanPolygon(Polygon polygon, Point2 offset, SourceData& source, const std::string& id) {
        if (!allFinite(polygon.outer) ||
            !std::all_of(polygon.holes.begin(), polygon.holes.end(), [](const Ring& hole) { return allFinite(hole); })) {
            source.warn(id, "coordinates failed to project");
            return {};
        }
        auto prepare = [&](Ring& ring) {
            for (Point2& point : ring) point -= offset;
            dropRepeatedVertices(ring, true);
        };
        prepare(polygon.outer);
        if (polygon.outer.size() < 3) {
            source.warn(id, "degenerate footprint");
            return {};
        }
        std::vector<Ring> holes;
        for (Ring& hole : polygon.holes) {
            prepare(hole);
            if (!isUsableRing(hole)) continue;  // a sliver hole changes nothing at city scale
            if (signedArea_m2(hole) > 0.0) std::reverse(hole.begin(), hole.end());
            holes.push_back(std::move(hole));
        }
        polygon.holes = std::move(holes);
        // Self-intersection first: a bow tie's signed area is near zero, yet it has two good lobes.
        const bool usable = isUsableRing(polygon.outer);
        if (!selfIntersects(polygon)) {
            if (!usable) {
                source.warn(id, "degenerate footprint");
                return {};
            }
            if (signedArea_m2(polygon.outer) < 0.0) std::reverse(polygon.outer.begin(), polygon.outer.end());
            return {std::move(polygon)};
        }
        std::vector<Polygon> pieces = repair(polygon);
        if (pieces.empty()) {
            // A ring folded flat onto itself is a sliver, not a crossing outline.
            source.warn(id, usable ? "self-intersecting footprint skipped" : "degenerate footprint");
        } else {
            source.warn(id, "self-intersecting footprint repaired");
        }
        return pieces;
    }

    void append(SourceData& source) {
        const bool cityFrame = source.crs == detail::kCityFrameCrs;
        const Point2 origin = cityFrame ? Point2(0.0) : m_city.frame.origin;
        const std::size_t firstCad = m_city.cadModels.size();
        const std::size_t buildingsBefore = m_city.buildings.size(), roadsBefore = m_city.roads.size();

        for (CadModel& model : source.cadModels) {
            model.position_m.x -= origin.x;
            model.position_m.y -= origin.y;
            model.building = -1;  // set again below from the merged building
            m_city.cadModels.push_back(model);
        }
        for (Building& building : source.buildings) {
            Point2 offset = origin;
            if (building.cadModel >= 0) {
                const CadModel& model = m_city.cadModels[firstCad + static_cast<std::size_t>(building.cadModel)];
                if (!std::isfinite(model.position_m.x) || !std::isfinite(model.position_m.y)) {
                    source.warn(building.sourceId, "coordinates failed to project");
                    continue;
                }
                offset = -Point2(model.position_m.x, model.position_m.y);  // footprint is relative to the model
                building.cadModel = static_cast<std::int32_t>(firstCad) + building.cadModel;
            }
            checkHeight(building, source);
            for (BuildingSurface& surface : building.surfaces) {
                for (Point2& point : surface.xy) point -= offset;
            }
            std::vector<Polygon> pieces = cleanPolygon(std::move(building.footprint), offset, source, building.sourceId);
            // Split into pieces, the surfaces would belong to none of them alone: prisms then.
            if (pieces.size() != 1) building.surfaces.clear();
            for (std::size_t i = 0; i < pieces.size(); ++i) {
                Building piece = building;
                piece.footprint = std::move(pieces[i]);
                if (i > 0) {
                    piece.sourceId += "#" + std::to_string(i + 1);
                    piece.cadModel = -1;  // the model's building is its first piece
                    if (building.heightSource == HeightSource::CadModel) piece.heightSource = HeightSource::Measured;
                }
                if (piece.cadModel >= 0) {
                    m_city.cadModels[static_cast<std::size_t>(piece.cadModel)].building =
                        static_cast<std::int32_t>(m_city.buildings.size());
                }
                m_city.buildings.push_back(std::move(piece));
            }
        }
        for (Road& road : source.roads) {
            if (!allFinite(road.line)) {
                source.warn(road.sourceId, "coordinates failed to project");
                continue;
            }
            for (Point2& point : road.line) point -= origin;
            dropRepeatedVertices(road.line, false);
            if (road.line.size() < 2) {
                source.warn(road.sourceId, "degenerate road");
                continue;
            }
            m_city.roads.push_back(std::move(road));
        }
        for (WaterArea& water : source.water) {
            for (Polygon& piece : cleanPolygon(std::move(water.area), origin, source, water.sourceId)) {
                m_city.water.push_back(WaterArea{water.sourceId, std::move(piece)});
            }
        }
        for (Square& square : source.squares) {
            for (Polygon& piece : cleanPolygon(std::move(square.area), origin, source, square.sourceId)) {
                m_city.squares.push_back(Square{square.sourceId, std::move(piece)});
            }
        }
        if (m_city.buildings.size() == buildingsBefore && m_city.roads.size() == roadsBefore && m_sources.size() > 1) {
            source.warn({}, "no buildings or roads");
        }
        for (Warning& warning : source.warnings) m_city.warnings.push_back(std::move(warning));
    }

    // NaN, negative or zero heights are data errors: the building falls back to the rule.
    static void checkHeight(Building& building, SourceData& source) {
        if (building.heightSource == HeightSource::Rule) {
            if (!std::isfinite(building.height_m) || building.height_m < 0.0) building.height_m = 0.0;
            return;
        }
        if (std::isfinite(building.height_m) && building.height_m > 0.0) return;
        source.warn(building.sourceId, "invalid height treated as missing");
        building.height_m = 0.0;
        building.heightSource = HeightSource::Rule;
    }

    std::vector<SourceData>& m_sources;
    std::span<const std::string> m_inputs;
    CityModel m_city;
};

}  // namespace

namespace {

// Map data with real elevations (CityGML) would float above the flat blocks and roads at z = 0.
// Until a terrain model places them (base at the terrain under the footprint), every map building
// stands on one ground plane at z = 0, and the frame keeps the median ground elevation so absolute
// heights can be recovered. CAD placements keep their z: the manifest gives it in the city frame.
void placeOnCommonGround(CityModel& city) {
    std::vector<double> bases;
    for (const Building& building : city.buildings) {
        if (building.cadModel < 0 && building.baseZ_m != 0.0) bases.push_back(building.baseZ_m);
    }
    if (bases.empty()) return;
    std::nth_element(bases.begin(), bases.begin() + static_cast<std::ptrdiff_t>(bases.size() / 2), bases.end());
    city.frame.originZ_m = bases[bases.size() / 2];
    for (Building& building : city.buildings) {
        if (building.cadModel < 0) building.baseZ_m = 0.0;
    }
}

}  // namespace

CityModel importInputs(std::span<const std::string> inputs, const ImportOptions& options) {
    if (inputs.empty()) throw InputError("no inputs given");
    // A lone synthetic city is already a clean model in its own frame; passing it through keeps
    // it identical to generateSyntheticCity() and costs nothing for the 62k-building preset.
    if (inputs.size() == 1 && inputs[0].rfind(kSyntheticPrefix, 0) == 0) {
        CityModel city = generateSynthetic(inputs[0]);
        assignMissingHeights(city, options.heightRules);
        return city;
    }
    std::vector<SourceData> sources;
    for (const std::string& input : inputs) readInput(input, options, sources);
    CityModel city = Merge(sources, inputs).run();
    placeOnCommonGround(city);
    assignMissingHeights(city, options.heightRules);
    return city;
}

}  // namespace cw::generalization
