// GIS vector data through GDAL/OGR (shapefile, GeoPackage, GeoJSON and any other OGR driver):
// polygons become buildings, lines become roads.

#include "SourceData.h"

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <gdal.h>
#include <ogr_api.h>
#include <ogr_core.h>
#include <ogr_feature.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

namespace cw::generalization::detail {

namespace {

struct DatasetCloser {
    void operator()(GDALDataset* dataset) const { GDALClose(dataset); }
};

// "EPSG:xxxx" where the layer's SRS has an authority code (PROJ then knows it exactly), else
// its WKT. A layer without SRS is taken as metric coordinates that need no reprojection (kLocalCrs).
std::string crsOf(const OGRLayer& layer) {
    const OGRSpatialReference* srs = const_cast<OGRLayer&>(layer).GetSpatialRef();
    if (!srs) return kLocalCrs;
    const char* authority = srs->GetAuthorityName(nullptr);
    const char* code = srs->GetAuthorityCode(nullptr);
    if (authority && code) return std::string(authority) + ":" + code;
    OGRSpatialReference copy(*srs);
    if (copy.AutoIdentifyEPSG() == OGRERR_NONE) {
        authority = copy.GetAuthorityName(nullptr);
        code = copy.GetAuthorityCode(nullptr);
        if (authority && code) return std::string(authority) + ":" + code;
    }
    char* wkt = nullptr;
    const char* options[] = {"FORMAT=WKT2_2019", nullptr};
    if (srs->exportToWkt(&wkt, options) != OGRERR_NONE || !wkt) {
        CPLFree(wkt);
        return kLocalCrs;
    }
    std::string result(wkt);
    CPLFree(wkt);
    return result;
}

Ring ringOf(const OGRLinearRing& ring) {
    Ring result;
    result.reserve(static_cast<std::size_t>(ring.getNumPoints()));
    for (int i = 0; i < ring.getNumPoints(); ++i) result.emplace_back(ring.getX(i), ring.getY(i));
    if (result.size() > 1 && result.front() == result.back()) result.pop_back();
    return result;
}

Polygon polygonOf(const OGRPolygon& polygon) {
    Polygon result;
    if (const OGRLinearRing* exterior = polygon.getExteriorRing()) result.outer = ringOf(*exterior);
    for (int i = 0; i < polygon.getNumInteriorRings(); ++i) result.holes.push_back(ringOf(*polygon.getInteriorRing(i)));
    return result;
}

std::vector<Point2> lineOf(const OGRLineString& line) {
    std::vector<Point2> result;
    result.reserve(static_cast<std::size_t>(line.getNumPoints()));
    for (int i = 0; i < line.getNumPoints(); ++i) result.emplace_back(line.getX(i), line.getY(i));
    return result;
}

// A case-insensitive field lookup, -1 when the layer has no such field.
int fieldIndex(OGRFeatureDefn& definition, const std::string& name) {
    return name.empty() ? -1 : definition.GetFieldIndex(name.c_str());
}

class LayerReader {
public:
    LayerReader(OGRLayer& layer, const std::string& path, const ImportOptions& options)
        : m_layer(layer), m_options(options) {
        m_data.source = path;
        m_data.crs = crsOf(layer);
        OGRFeatureDefn& definition = *layer.GetLayerDefn();
        m_layerName = definition.GetName();
        m_heightField = fieldIndex(definition, options.heightField);
        m_weightField = fieldIndex(definition, options.weightField);
        m_highwayField = fieldIndex(definition, "highway");
        if (m_highwayField < 0) m_highwayField = fieldIndex(definition, "fclass");
        m_nameField = fieldIndex(definition, "name");
        // Fields named like the salience keys (OSM-derived exports keep "wikidata", "historic", ...).
        for (const std::string& key : options.keptTags) {
            const int field = fieldIndex(definition, key);
            if (field >= 0 && field != m_nameField) m_tagFields.emplace_back(key, field);
        }
    }

    SourceData read() {
        bool missingHeightField = m_heightField < 0;
        bool anyPolygon = false;
        m_layer.ResetReading();
        while (OGRFeature* raw = m_layer.GetNextFeature()) {
            const std::unique_ptr<OGRFeature, decltype(&OGRFeature::DestroyFeature)> feature(raw, &OGRFeature::DestroyFeature);
            const OGRGeometry* geometry = feature->GetGeometryRef();
            if (!geometry || geometry->IsEmpty()) continue;
            const std::string id = m_layerName + "/" + std::to_string(feature->GetFID());
            std::string name;
            if (m_nameField >= 0 && feature->IsFieldSetAndNotNull(m_nameField)) name = feature->GetFieldAsString(m_nameField);
            switch (wkbFlatten(geometry->getGeometryType())) {
                case wkbPolygon:
                    anyPolygon = true;
                    addBuilding(*feature, id, name, polygonOf(*geometry->toPolygon()));
                    break;
                case wkbMultiPolygon: {
                    anyPolygon = true;
                    const OGRMultiPolygon& multi = *geometry->toMultiPolygon();
                    for (int i = 0; i < multi.getNumGeometries(); ++i) {
                        addBuilding(*feature, i == 0 ? id : id + "#" + std::to_string(i + 1), name,
                                    polygonOf(*multi.getGeometryRef(i)));
                    }
                    break;
                }
                case wkbLineString:
                    addRoad(*feature, id, name, lineOf(*geometry->toLineString()));
                    break;
                case wkbMultiLineString: {
                    const OGRMultiLineString& multi = *geometry->toMultiLineString();
                    for (int i = 0; i < multi.getNumGeometries(); ++i) {
                        addRoad(*feature, id, name, lineOf(*multi.getGeometryRef(i)));
                    }
                    break;
                }
                default:
                    if (!m_warnedGeometryType) {
                        m_data.warn(id, std::string("unsupported geometry type ") + geometry->getGeometryName());
                        m_warnedGeometryType = true;
                    }
                    break;
            }
        }
        if (anyPolygon && missingHeightField) {
            m_data.warn(m_layerName, "no height field '" + m_options.heightField + "': heights by rule");
        }
        return std::move(m_data);
    }

private:
    void addBuilding(OGRFeature& feature, std::string id, std::string name, Polygon footprint) {
        Building building;
        building.sourceId = std::move(id);
        building.name = std::move(name);
        building.footprint = std::move(footprint);
        if (m_heightField >= 0 && feature.IsFieldSetAndNotNull(m_heightField)) {
            // Numeric fields directly; text fields may carry units ("12 m"), as OSM-derived data does.
            const OGRFieldType type = feature.GetFieldDefnRef(m_heightField)->GetType();
            const double height_m = type == OFTReal || type == OFTInteger || type == OFTInteger64
                                        ? feature.GetFieldAsDouble(m_heightField)
                                        : parseLength_m(feature.GetFieldAsString(m_heightField));
            // Zero means "unknown" in most GIS exports; negative and NaN values go on to the merge
            // step, which reports them and falls back to the rule.
            if (height_m != 0.0) {
                building.height_m = height_m;
                building.heightSource = HeightSource::Measured;
            }
        }
        for (const auto& [key, field] : m_tagFields) {
            if (!feature.IsFieldSetAndNotNull(field)) continue;
            std::string value = feature.GetFieldAsString(field);
            if (!value.empty()) building.tags.push_back(Tag{key, std::move(value)});
        }
        m_data.buildings.push_back(std::move(building));
    }

    void addRoad(OGRFeature& feature, const std::string& id, const std::string& name, std::vector<Point2> line) {
        Road road;
        road.sourceId = id;
        road.name = name;
        road.line = std::move(line);
        road.weight = 2;  // the class of an ordinary street when the data says nothing
        if (m_weightField >= 0 && feature.IsFieldSetAndNotNull(m_weightField)) {
            const int weight = feature.GetFieldAsInteger(m_weightField);
            if (weight == 0) return;  // as for OSM footways: not a road of the model
            if (weight < 0) {
                m_data.warn(id, "invalid road weight");
            } else {
                road.weight = weight;
            }
        } else if (m_highwayField >= 0 && feature.IsFieldSetAndNotNull(m_highwayField)) {
            const int weight = roadWeightForHighway(feature.GetFieldAsString(m_highwayField), m_options.includeMinorWays);
            if (weight == 0) return;
            road.weight = weight;
        }
        m_data.roads.push_back(std::move(road));
    }

    OGRLayer& m_layer;
    const ImportOptions& m_options;
    SourceData m_data;
    std::string m_layerName;
    int m_heightField = -1;
    int m_weightField = -1;
    int m_highwayField = -1;
    int m_nameField = -1;
    std::vector<std::pair<std::string, int>> m_tagFields;  // ImportOptions::keptTags found in the layer
    bool m_warnedGeometryType = false;
};

}  // namespace

std::vector<SourceData> readGdal(const std::string& path, const ImportOptions& options) {
    GDALAllRegister();
    CPLPushErrorHandler(CPLQuietErrorHandler);
    std::unique_ptr<GDALDataset, DatasetCloser> dataset(
        GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
    CPLPopErrorHandler();
    if (!dataset) {
        const std::string message = CPLGetLastErrorMsg();
        throwInputError(path, "unknown or unreadable format" + (message.empty() ? std::string() : ": " + message));
    }
    std::vector<SourceData> sources;
    for (OGRLayer* layer : dataset->GetLayers()) {
        if (layer) sources.push_back(LayerReader(*layer, path, options).read());
    }
    return sources;
}

}  // namespace cw::generalization::detail
