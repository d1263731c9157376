// CityGML (1.0/2.0, any LoD) through libcitygml: each bldg:Building, with its BuildingParts,
// becomes one building: the footprint is the union of its ground surfaces (or of all its surfaces
// seen from above when it has none), the height its measuredHeight or z extent, and (LoD2 and up)
// its roof and wall surfaces, which LOA 0 draws instead of the prism.

#include "ClipperConvert.h"
#include "SourceData.h"
#include "unionFromAbove.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include <citygml/attributesmap.h>
#include <citygml/citygml.h>
#include <citygml/citygmllogger.h>
#include <citygml/citymodel.h>
#include <citygml/cityobject.h>
#include <citygml/envelope.h>
#include <citygml/geometry.h>
#include <citygml/linearring.h>
#include <citygml/polygon.h>

namespace cw::generalization::detail {

namespace {

// libcitygml logs to stdout by default; we keep the first error for the InputError message.
class QuietLogger : public citygml::CityGMLLogger {
public:
    QuietLogger() : citygml::CityGMLLogger(LOGLEVEL::LL_ERROR) {}
    void log(LOGLEVEL level, const std::string& message, const char* /*file*/, int /*line*/) const override {
        if (level == LOGLEVEL::LL_ERROR && m_firstError.empty()) m_firstError = message;
    }
    const std::string& firstError() const { return m_firstError; }

private:
    mutable std::string m_firstError;
};

std::string upper(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return text;
}

// One roof or wall polygon's outer ring, absolute coordinates of the file's CRS.
struct RawSurface {
    BuildingSurface::Kind kind = BuildingSurface::Kind::Wall;
    std::vector<TVec3d> ring;
};

// The polygons of one building, ground surfaces apart, its roof and wall surfaces, and its z range.
struct BuildingGeometry {
    ClipperLib::Paths ground;
    ClipperLib::Paths all;
    std::vector<RawSurface> surfaces;
    double zMin_m = std::numeric_limits<double>::infinity();
    double zMax_m = -std::numeric_limits<double>::infinity();
    unsigned maxLod = 0;  // the highest LoD of its geometries
};

// Seen from above, a polygon's outer ring counts counter-clockwise and its holes clockwise,
// whichever way the surface faces: a union with the non-zero rule then keeps holes as holes
// but never lets a downward-facing ground surface cancel an upward-facing roof.
void addRingsFromAbove(const citygml::Polygon& polygon, ClipperLib::Paths& paths) {
    auto add = [&](const citygml::LinearRing& ring, bool outer) {
        ClipperLib::Path path;
        path.reserve(ring.getVertices().size());
        for (const TVec3d& vertex : ring.getVertices()) {
            const ClipperLib::IntPoint point = toClipper(Point2(vertex.x, vertex.y));
            if (path.empty() || path.back() != point) path.push_back(point);
        }
        // Vertical walls collapse to lines from above: no area, nothing to add.
        if (path.size() < 3 || std::abs(ClipperLib::Area(path)) < 1.0) return;
        if (ClipperLib::Orientation(path) != outer) ClipperLib::ReversePath(path);
        paths.push_back(std::move(path));
    };
    if (const auto exterior = polygon.exteriorRing()) {
        const std::size_t before = paths.size();
        add(*exterior, true);
        if (paths.size() == before) return;  // a hole of nothing is nothing
    }
    for (const auto& interior : polygon.interiorRings()) {
        if (interior) add(*interior, false);
    }
}

// What a geometry or object is: ground, a roof or wall (kept as a surface), or something else.
enum class SurfaceRole { Other, Ground, Roof, Wall };

SurfaceRole roleOf(citygml::Geometry::GeometryType type, SurfaceRole inherited) {
    using Type = citygml::Geometry::GeometryType;
    if (type == Type::GT_Ground) return SurfaceRole::Ground;
    if (type == Type::GT_Roof) return SurfaceRole::Roof;
    if (type == Type::GT_Wall) return SurfaceRole::Wall;
    return inherited;
}

void collectGeometry(const citygml::Geometry& geometry, SurfaceRole inherited, BuildingGeometry& out) {
    const SurfaceRole role = roleOf(geometry.getType(), inherited);
    out.maxLod = std::max(out.maxLod, geometry.getLOD());
    for (unsigned i = 0; i < geometry.getPolygonsCount(); ++i) {
        const auto polygon = geometry.getPolygon(i);
        if (!polygon) continue;
        if (const auto exterior = polygon->exteriorRing()) {
            for (const TVec3d& vertex : exterior->getVertices()) {
                out.zMin_m = std::min(out.zMin_m, vertex.z);
                out.zMax_m = std::max(out.zMax_m, vertex.z);
            }
            if (role == SurfaceRole::Roof || role == SurfaceRole::Wall) {
                RawSurface surface;
                surface.kind = role == SurfaceRole::Roof ? BuildingSurface::Kind::Roof : BuildingSurface::Kind::Wall;
                surface.ring = exterior->getVertices();
                if (surface.ring.size() > 1 && surface.ring.front() == surface.ring.back()) surface.ring.pop_back();
                if (surface.ring.size() >= 3) out.surfaces.push_back(std::move(surface));
            }
        }
        addRingsFromAbove(*polygon, out.all);
        if (role == SurfaceRole::Ground) addRingsFromAbove(*polygon, out.ground);
    }
    for (unsigned i = 0; i < geometry.getGeometriesCount(); ++i) collectGeometry(geometry.getGeometry(i), role, out);
}

void collectObject(const citygml::CityObject& object, SurfaceRole inherited, BuildingGeometry& out) {
    using Type = citygml::CityObject::CityObjectsType;
    SurfaceRole role = inherited;
    if (object.getType() == Type::COT_GroundSurface) role = SurfaceRole::Ground;
    if (object.getType() == Type::COT_RoofSurface) role = SurfaceRole::Roof;
    if (object.getType() == Type::COT_WallSurface) role = SurfaceRole::Wall;
    for (unsigned i = 0; i < object.getGeometriesCount(); ++i) collectGeometry(object.getGeometry(i), role, out);
    // Thematic surfaces and BuildingParts are child objects: one building, one footprint.
    for (unsigned i = 0; i < object.getChildCityObjectsCount(); ++i) collectObject(object.getChildCityObject(i), role, out);
}

// The roof and wall surfaces relative to the base (zMin), in the footprint's frame.
std::vector<BuildingSurface> surfacesAboveBase(const BuildingGeometry& geometry) {
    std::vector<BuildingSurface> surfaces;
    if (!std::isfinite(geometry.zMin_m)) return surfaces;
    for (const RawSurface& raw : geometry.surfaces) {
        BuildingSurface& surface = surfaces.emplace_back();
        surface.kind = raw.kind;
        for (const TVec3d& vertex : raw.ring) {
            surface.xy.emplace_back(vertex.x, vertex.y);
            surface.height_m.push_back(vertex.z - geometry.zMin_m);
        }
    }
    return surfaces;
}

// The largest polygon of the union, and how many others there were.
Polygon largestUnion(const ClipperLib::Paths& paths, std::size_t& otherParts) {
    std::vector<Polygon> polygons = unionFromAbove(paths);
    otherParts = polygons.empty() ? 0 : polygons.size() - 1;
    if (polygons.empty()) return {};
    return std::move(polygons.front());
}

// libcitygml keys attributes by their lower-cased qualified name ("bldg:measuredheight",
// "gml:name"); we match the local name case-insensitively so any prefix works.
std::string attributeOf(const citygml::Object& object, const std::string& localName) {
    const std::string wanted = upper(localName);
    for (const auto& [key, value] : object.getAttributes()) {
        const std::size_t colon = key.rfind(':');
        if (upper(colon == std::string::npos ? key : key.substr(colon + 1)) == wanted) return value.asString();
    }
    return {};
}

std::string srsNameOf(const citygml::CityModel& model, const std::string& path) {
    if (!model.getSRSName().empty()) return model.getSRSName();
    if (model.getEnvelope().srsName().size()) return model.getEnvelope().srsName();
    for (const citygml::CityObject* object : model.getRootCityObjects()) {
        if (object && !object->getEnvelope().srsName().empty()) return object->getEnvelope().srsName();
    }
    // Some files put srsName only on the geometry; the first one in the text is the file's CRS.
    std::ifstream stream(path);
    std::string line;
    static const std::regex kSrsName("srsName=\"([^\"]+)\"");
    std::smatch match;
    while (std::getline(stream, line)) {
        if (std::regex_search(line, match, kSrsName)) return match[1];
    }
    return {};
}

}  // namespace

std::string crsFromSrsName(const std::string& srsName) {
    const std::string name = upper(srsName);
    // AdV (German surveying authorities) names: Gauss-Krueger zones 2-5 on DHDN, UTM on ETRS89.
    if (name.rfind("URN:ADV:CRS:", 0) == 0) {
        static const std::pair<const char*, const char*> kAdv[] = {
            {"DE_DHDN_3GK2", "EPSG:31466"}, {"DE_DHDN_3GK3", "EPSG:31467"}, {"DE_DHDN_3GK4", "EPSG:31468"},
            {"DE_DHDN_3GK5", "EPSG:31469"}, {"ETRS89_UTM32", "EPSG:25832"}, {"ETRS89_UTM33", "EPSG:25833"},
        };
        for (const auto& [adv, epsg] : kAdv) {
            if (name.find(adv) != std::string::npos) return epsg;
        }
        return {};
    }
    // "EPSG:25833", "urn:ogc:def:crs:EPSG::25833", "urn:ogc:def:crs:EPSG:6.12:25833",
    // "http://www.opengis.net/def/crs/EPSG/0/25833", and compound
    // "urn:ogc:def:crs,crs:EPSG:6.12:25833,crs:EPSG:6.12:5783": the first code is the horizontal CRS.
    static const std::regex kEpsg("EPSG(?::[0-9.]*)?[:/](?:0/)?([0-9]+)");
    std::smatch match;
    if (std::regex_search(name, match, kEpsg)) return "EPSG:" + match[1].str();
    return {};
}

namespace {

// The attributes salience reads, where ImportOptions::keptTags asks for them. `function` and `usage`
// lose a code list prefix ("31001_3041" becomes "3041"): the AdV building function codes are the
// same with or without it, and the weights name them once.
void keepAttributes(const citygml::CityObject& object, const ImportOptions& options, Building& building) {
    for (const char* key : {"function", "usage", "roofType"}) {
        if (std::find(options.keptTags.begin(), options.keptTags.end(), key) == options.keptTags.end()) continue;
        std::string value = attributeOf(object, key);
        if (value.empty()) continue;
        if (const std::size_t underscore = value.find('_'); key != std::string_view("roofType") && underscore != std::string::npos)
            value.erase(0, underscore + 1);
        building.tags.push_back(Tag{key, std::move(value)});
    }
}

}  // namespace

SourceData readCityGml(const std::string& path, const ImportOptions& options) {
    SourceData data;
    data.source = path;
    citygml::ParserParams params;
    params.tesselate = false;    // we need the rings, not triangles
    params.keepVertices = true;  // keep the ring vertices after finish()
    params.objectsMask = citygml::CityObject::CityObjectsType::COT_All;
    auto logger = std::make_shared<QuietLogger>();
    std::shared_ptr<const citygml::CityModel> model;
    try {
        model = citygml::load(path, params, logger);
    } catch (const std::exception& error) {
        throwInputError(path, std::string("malformed CityGML: ") + error.what());
    } catch (...) {
        // Xerces throws its own exception types, which do not derive from std::exception.
        throwInputError(path, "malformed CityGML" + (logger->firstError().empty() ? std::string() : ": " + logger->firstError()));
    }
    if (!model) {
        throwInputError(path, "malformed CityGML" + (logger->firstError().empty() ? std::string() : ": " + logger->firstError()));
    }

    const std::string srsName = srsNameOf(*model, path);
    data.crs = crsFromSrsName(srsName);
    if (data.crs.empty()) {
        if (!srsName.empty()) throwInputError(path, "unsupported CityGML srsName '" + srsName + "'");
        data.crs = kLocalCrs;
        data.warn({}, "no srsName: coordinates taken as local metres");
    }

    for (const citygml::CityObject* object : model->getAllCityObjectsOfType(citygml::CityObject::CityObjectsType::COT_Building)) {
        if (!object) continue;
        const std::string id = "citygml:" + object->getId();
        BuildingGeometry geometry;
        collectObject(*object, SurfaceRole::Other, geometry);
        std::size_t otherParts = 0;
        Polygon footprint = largestUnion(geometry.ground, otherParts);
        if (footprint.outer.empty()) footprint = largestUnion(geometry.all, otherParts);
        if (footprint.outer.empty()) {
            data.warn(id, "building without surfaces");
            continue;
        }
        if (otherParts > 0) data.warn(id, "multi-part footprint: kept the largest part");

        Building building;
        building.sourceId = id;
        building.name = attributeOf(*object, "name");
        building.footprint = std::move(footprint);
        building.baseZ_m = std::isfinite(geometry.zMin_m) ? geometry.zMin_m : 0.0;
        // A multi-part footprint keeps only its largest part: its surfaces would not match it.
        if (otherParts == 0) building.surfaces = surfacesAboveBase(geometry);
        const std::string measured = attributeOf(*object, "measuredHeight");
        char* end = nullptr;
        const double measured_m = measured.empty() ? 0.0 : std::strtod(measured.c_str(), &end);
        if (!measured.empty() && measured_m > 0.0) {
            building.height_m = measured_m;
            building.heightSource = HeightSource::CityGml;
        } else if (geometry.zMax_m > geometry.zMin_m) {
            // LoD1+ geometry is a measurement too: the z extent above the lowest vertex.
            building.height_m = geometry.zMax_m - geometry.zMin_m;
            building.heightSource = HeightSource::CityGml;
        } else {
            building.heightSource = HeightSource::Rule;
        }
        building.detailedModel = geometry.maxLod >= 3;
        keepAttributes(*object, options, building);
        data.buildings.push_back(std::move(building));
    }
    return data;
}

}  // namespace cw::generalization::detail
