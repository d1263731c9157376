// Loose line data in and repaired layers out through GDAL/OGR: DXF, shapefile, GeoPackage or any
// OGR vector source in; a GeoPackage for inspection in QGIS out.

#include <cw/core/AtomicFile.h>
#include <cw/generalization/import.h>
#include <cw/generalization/repair.h>

#include <algorithm>
#include <cctype>
#include <functional>
#include <memory>
#include <stdexcept>

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

namespace cw::generalization {
namespace {

constexpr const char* kLocalCrs = "LOCAL";

struct DatasetCloser {
    void operator()(GDALDataset* dataset) const { GDALClose(dataset); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

std::string lowercase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

bool matchesAny(const std::string& name, const std::vector<std::string>& patterns) {
    const std::string lower = lowercase(name);
    return std::any_of(patterns.begin(), patterns.end(),
                       [&](const std::string& pattern) { return lower.find(lowercase(pattern)) != std::string::npos; });
}

std::string crsOf(OGRLayer& layer) {
    const OGRSpatialReference* srs = layer.GetSpatialRef();
    if (!srs) return kLocalCrs;
    const char* authority = srs->GetAuthorityName(nullptr);
    const char* code = srs->GetAuthorityCode(nullptr);
    if (authority && code) return std::string(authority) + ":" + code;
    char* wkt = nullptr;
    if (srs->exportToWkt(&wkt) != OGRERR_NONE || !wkt) {
        CPLFree(wkt);
        return kLocalCrs;
    }
    std::string result(wkt);
    CPLFree(wkt);
    return result;
}

// Every line of a geometry (line strings, polygon rings, collections, curves made linear).
void forEachLine(const OGRGeometry& geometry, const std::function<void(const OGRSimpleCurve&)>& visit) {
    switch (wkbFlatten(geometry.getGeometryType())) {
        case wkbLineString:
        case wkbLinearRing:
            visit(*geometry.toSimpleCurve());
            break;
        case wkbPolygon:
            for (const OGRLinearRing* ring : *geometry.toPolygon()) visit(*ring);
            break;
        case wkbMultiLineString:
        case wkbMultiPolygon:
        case wkbGeometryCollection:
            for (const OGRGeometry* part : *geometry.toGeometryCollection()) forEachLine(*part, visit);
            break;
        default:
            if (geometry.hasCurveGeometry()) {
                const std::unique_ptr<OGRGeometry> linear(geometry.getLinearGeometry());
                if (linear && !linear->hasCurveGeometry()) forEachLine(*linear, visit);
            }
            break;
    }
}

bool isPolygonal(const OGRGeometry& geometry) {
    const OGRwkbGeometryType type = wkbFlatten(geometry.getGeometryType());
    return type == wkbPolygon || type == wkbMultiPolygon || type == wkbCurvePolygon || type == wkbMultiSurface;
}

[[noreturn]] void failWrite(const std::filesystem::path& path, const std::string& what) {
    const std::string gdal = CPLGetLastErrorMsg();
    throw std::runtime_error("cannot write " + path.string() + ": " + what + (gdal.empty() ? "" : ": " + gdal));
}

OGRLineString lineOf(const std::vector<Point2>& points) {
    OGRLineString line;
    for (const Point2& p : points) line.addPoint(p.x, p.y);
    return line;
}

OGRPolygon polygonOf(const Ring& outer, const std::vector<Ring>& holes) {
    OGRPolygon polygon;
    for (std::size_t r = 0; r <= holes.size(); ++r) {
        const Ring& ring = r == 0 ? outer : holes[r - 1];
        OGRLinearRing linear;
        for (const Point2& p : ring) linear.addPoint(p.x, p.y);
        linear.closeRings();
        polygon.addRing(&linear);
    }
    return polygon;
}

class GeoPackageWriter {
public:
    GeoPackageWriter(const std::filesystem::path& target, const std::filesystem::path& temporary, const std::string& crs)
        : m_target(target) {
        GDALAllRegister();
        GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GPKG");
        if (!driver) failWrite(target, "GDAL has no GPKG driver");
        CPLPushErrorHandler(CPLQuietErrorHandler);  // the temporary's name does not end in .gpkg
        m_dataset.reset(driver->Create(temporary.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
        CPLPopErrorHandler();
        if (!m_dataset) failWrite(target, "cannot create the GeoPackage");
        if (crs != kLocalCrs) {
            if (m_srs.SetFromUserInput(crs.c_str()) != OGRERR_NONE) failWrite(target, "unknown CRS " + crs);
            m_srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
            m_hasSrs = true;
        }
        if (m_dataset->StartTransaction() != OGRERR_NONE) failWrite(target, "cannot start a transaction");
    }

    OGRLayer& layer(const char* name, OGRwkbGeometryType type, const std::vector<std::pair<const char*, OGRFieldType>>& fields) {
        OGRLayer* layer = m_dataset->CreateLayer(name, m_hasSrs ? &m_srs : nullptr, type, nullptr);
        if (!layer) failWrite(m_target, std::string("cannot create layer ") + name);
        for (const auto& [field, fieldType] : fields) {
            OGRFieldDefn definition(field, fieldType);
            if (layer->CreateField(&definition) != OGRERR_NONE) failWrite(m_target, std::string("cannot create field ") + field);
        }
        return *layer;
    }

    void add(OGRLayer& layer, const OGRGeometry& geometry, const std::vector<std::pair<const char*, std::string>>& text,
             const std::vector<std::pair<const char*, long long>>& numbers = {}) {
        OGRFeature feature(layer.GetLayerDefn());
        feature.SetGeometry(&geometry);
        for (const auto& [field, value] : text) feature.SetField(field, value.c_str());
        for (const auto& [field, value] : numbers) feature.SetField(field, static_cast<GIntBig>(value));
        if (layer.CreateFeature(&feature) != OGRERR_NONE) failWrite(m_target, std::string("cannot add to ") + layer.GetName());
    }

    void close() {
        if (m_dataset->CommitTransaction() != OGRERR_NONE) failWrite(m_target, "cannot commit");
        // GDALClose reports nothing itself (GDAL < 3.7): a failed flush shows as the last error.
        CPLErrorReset();
        GDALClose(m_dataset.release());
        if (CPLGetLastErrorType() == CE_Failure) failWrite(m_target, "cannot close");
    }

private:
    std::filesystem::path m_target;
    DatasetPtr m_dataset;
    OGRSpatialReference m_srs;
    bool m_hasSrs = false;
};

}  // namespace

LineInput readLineInputs(std::span<const std::string> paths, const LineLayers& layers) {
    GDALAllRegister();
    LineInput input;
    std::int64_t feature = 0;
    bool anyData = false;
    for (const std::string& path : paths) {
        CPLPushErrorHandler(CPLQuietErrorHandler);
        DatasetPtr dataset(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
        CPLPopErrorHandler();
        if (!dataset) throw InputError(path + ": unknown or unreadable format");
        for (OGRLayer* layer : dataset->GetLayers()) {
            if (!layer) continue;
            const std::string layerName = layer->GetName();
            OGRFeatureDefn& definition = *layer->GetLayerDefn();
            const int dxfLayerField = definition.GetFieldIndex("Layer");  // DXF puts every entity in one OGR layer
            const int nameField = definition.GetFieldIndex("name");
            const int weightField = definition.GetFieldIndex("weight");
            std::size_t taken = 0;
            layer->ResetReading();
            while (OGRFeature* raw = layer->GetNextFeature()) {
                const std::unique_ptr<OGRFeature, decltype(&OGRFeature::DestroyFeature)> owned(raw, &OGRFeature::DestroyFeature);
                const OGRGeometry* geometry = owned->GetGeometryRef();
                ++feature;
                if (!geometry || geometry->IsEmpty()) continue;
                const std::string group = dxfLayerField >= 0 ? owned->GetFieldAsString(dxfLayerField) : layerName;
                const bool building = isPolygonal(*geometry) || matchesAny(group, layers.buildingLayers);
                const bool isStreet = !building && matchesAny(group, layers.streetLayers);
                if (!building && !isStreet) continue;
                ++taken;
                forEachLine(*geometry, [&](const OGRSimpleCurve& curve) {
                    if (building) {
                        for (int i = 0; i + 1 < curve.getNumPoints(); ++i) {
                            input.buildingEdges.push_back(
                                {{curve.getX(i), curve.getY(i)}, {curve.getX(i + 1), curve.getY(i + 1)}, feature});
                        }
                        return;
                    }
                    Road road;
                    road.sourceId = layerName + "/" + std::to_string(owned->GetFID());
                    if (nameField >= 0 && owned->IsFieldSetAndNotNull(nameField)) road.name = owned->GetFieldAsString(nameField);
                    road.weight = weightField >= 0 && owned->IsFieldSetAndNotNull(weightField)
                                      ? std::max(1, owned->GetFieldAsInteger(weightField))
                                      : 2;
                    for (int i = 0; i < curve.getNumPoints(); ++i) road.line.emplace_back(curve.getX(i), curve.getY(i));
                    if (road.line.size() >= 2) input.streets.push_back(std::move(road));
                });
            }
            if (taken == 0) {
                input.warnings.push_back({path, layerName, "no building or street lines: layer ignored"});
                continue;
            }
            // Tolerances are metres: lines in degrees would snap across whole blocks.
            if (const OGRSpatialReference* srs = layer->GetSpatialRef(); srs && srs->IsGeographic())
                throw InputError(path + ": layer " + layerName +
                                 " is in geographic coordinates; repair needs a projected CRS in metres (reproject it, "
                                 "e.g. ogr2ogr -t_srs EPSG:25832)");
            const std::string crs = crsOf(*layer);
            if (!anyData) {
                input.crs = crs;
                anyData = true;
            } else if (crs != input.crs) {
                throw InputError(path + ": layer " + layerName + " is in " + crs + ", the other inputs in " + input.crs);
            }
        }
    }
    if (!anyData) throw InputError((paths.empty() ? std::string("repair") : paths.front()) + ": no building or street lines found");
    return input;
}

void writeRepairedGeoPackage(const std::filesystem::path& path, const std::string& crs, const FootprintRepair& buildings,
                             const StreetRepair& streets, RepairLayers layers) {
    writeFileAtomically(path, [&](const std::filesystem::path& temporary) {
        GeoPackageWriter writer(path, temporary, crs);
        OGRLayer& buildingLayer = writer.layer("buildings", wkbPolygon, {{"id", OFTInteger64}});
        for (std::size_t i = 0; i < buildings.footprints.size(); ++i) {
            const Polygon& footprint = buildings.footprints[i];
            writer.add(buildingLayer, polygonOf(footprint.outer, footprint.holes), {}, {{"id", static_cast<long long>(i + 1)}});
        }
        OGRLayer& streetLayer =
            writer.layer("streets", wkbLineString, {{"source", OFTString}, {"name", OFTString}, {"weight", OFTInteger}});
        for (const Road& road : streets.streets) {
            writer.add(streetLayer, lineOf(road.line), {{"source", road.sourceId}, {"name", road.name}}, {{"weight", road.weight}});
        }
        if (layers == RepairLayers::RepairedOnly) {
            writer.close();
            return;
        }
        OGRLayer& dangling = writer.layer("dangling", wkbLineString, {{"why", OFTString}});
        OGRLayer& ambiguous = writer.layer("ambiguous", wkbUnknown, {{"kind", OFTString}, {"why", OFTString}});
        for (const RepairReport* report : {&buildings.report, &streets.report}) {
            for (const Ambiguity& ambiguity : report->ambiguities) {
                if (ambiguity.kind == AmbiguityKind::DanglingEdge) {
                    writer.add(dangling, lineOf(ambiguity.geometry), {{"why", ambiguity.why}});
                } else if (ambiguity.closed) {
                    writer.add(ambiguous, polygonOf(ambiguity.geometry, {}), {{"kind", nameOf(ambiguity.kind)}, {"why", ambiguity.why}});
                } else if (ambiguity.geometry.size() == 1) {
                    const OGRPoint point(ambiguity.geometry[0].x, ambiguity.geometry[0].y);
                    writer.add(ambiguous, point, {{"kind", nameOf(ambiguity.kind)}, {"why", ambiguity.why}});
                } else {
                    writer.add(ambiguous, lineOf(ambiguity.geometry), {{"kind", nameOf(ambiguity.kind)}, {"why", ambiguity.why}});
                }
            }
        }
        writer.close();
    });
}

}  // namespace cw::generalization
