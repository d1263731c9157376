// The GDAL/OGR importer on a shapefile and a GeoPackage that the test writes with the GDAL API.

#include "ClipperConvert.h"

#include <cw/generalization/import.h>

#include <TestData.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <gtest/gtest.h>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;

// All geometry is in ETRS89 / UTM 33N around this point (Berlin Mitte).
constexpr double kE0 = 391'000.0, kN0 = 5'820'000.0;

struct DatasetCloser {
    void operator()(GDALDataset* dataset) const { GDALClose(dataset); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

DatasetPtr createDataset(const char* driverName, const fs::path& path) {
    GDALAllRegister();
    GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(driverName);
    if (!driver) return nullptr;
    return DatasetPtr(driver->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
}

OGRPolygon rectangle(double x, double y, double width, double depth, bool clockwise = false) {
    OGRLinearRing ring;
    const std::vector<std::pair<double, double>> ccw{{x, y}, {x + width, y}, {x + width, y + depth}, {x, y + depth}};
    std::vector<std::pair<double, double>> points = ccw;
    if (clockwise) std::reverse(points.begin(), points.end());
    for (const auto& [px, py] : points) ring.addPoint(kE0 + px, kN0 + py);
    ring.closeRings();
    OGRPolygon polygon;
    polygon.addRing(&ring);
    return polygon;
}

struct PolygonFeature {
    OGRPolygon polygon;
    std::optional<double> height_m;
    std::string name;
};

void addPolygonLayer(GDALDataset& dataset, const char* name, const std::vector<PolygonFeature>& features,
                     const char* heightField = "height") {
    OGRSpatialReference srs;
    srs.importFromEPSG(25833);
    OGRLayer* layer = dataset.CreateLayer(name, &srs, wkbPolygon, nullptr);
    ASSERT_NE(layer, nullptr);
    if (heightField) {
        OGRFieldDefn height(heightField, OFTReal);
        ASSERT_EQ(layer->CreateField(&height), OGRERR_NONE);
    }
    OGRFieldDefn nameField("name", OFTString);
    ASSERT_EQ(layer->CreateField(&nameField), OGRERR_NONE);
    for (const PolygonFeature& input : features) {
        OGRFeature feature(layer->GetLayerDefn());
        feature.SetGeometry(&input.polygon);
        if (heightField && input.height_m) feature.SetField(heightField, *input.height_m);
        if (heightField && !input.height_m) feature.SetFieldNull(feature.GetFieldIndex(heightField));
        feature.SetField("name", input.name.c_str());
        ASSERT_EQ(layer->CreateFeature(&feature), OGRERR_NONE);
    }
}

struct LineFeature {
    std::vector<std::pair<double, double>> points;
    std::optional<int> weight;
    std::string highway;
};

void addLineLayer(GDALDataset& dataset, const char* name, const std::vector<LineFeature>& features) {
    OGRSpatialReference srs;
    srs.importFromEPSG(25833);
    OGRLayer* layer = dataset.CreateLayer(name, &srs, wkbLineString, nullptr);
    ASSERT_NE(layer, nullptr);
    OGRFieldDefn weight("weight", OFTInteger);
    OGRFieldDefn highway("highway", OFTString);
    ASSERT_EQ(layer->CreateField(&weight), OGRERR_NONE);
    ASSERT_EQ(layer->CreateField(&highway), OGRERR_NONE);
    for (const LineFeature& input : features) {
        OGRFeature feature(layer->GetLayerDefn());
        OGRLineString line;
        for (const auto& [x, y] : input.points) line.addPoint(kE0 + x, kN0 + y);
        feature.SetGeometry(&line);
        if (input.weight) feature.SetField("weight", *input.weight);
        else feature.SetFieldNull(feature.GetFieldIndex("weight"));
        if (!input.highway.empty()) feature.SetField("highway", input.highway.c_str());
        ASSERT_EQ(layer->CreateFeature(&feature), OGRERR_NONE);
    }
}


const Building* named(const CityModel& city, const std::string& name) {
    for (const Building& building : city.buildings) {
        if (building.name == name) return &building;
    }
    return nullptr;
}

std::vector<PolygonFeature> knownBuildings() {
    std::vector<PolygonFeature> buildings;
    buildings.push_back({rectangle(0, 0, 20, 10), 15.0, "A"});
    buildings.push_back({rectangle(40, 0, 10, 10, /*clockwise=*/true), 7.5, "B"});  // normalized to CCW
    OGRPolygon courtyard = rectangle(0, 40, 30, 30);
    OGRLinearRing hole;
    for (const auto& [x, y] : std::vector<std::pair<double, double>>{{10, 50}, {20, 50}, {20, 60}, {10, 60}}) {
        hole.addPoint(kE0 + x, kN0 + y);
    }
    hole.closeRings();
    courtyard.addRing(&hole);
    buildings.push_back({courtyard, 9.0, "C"});
    return buildings;
}

TEST(GdalReader, ShapefileWithHeightsAndWeights) {
    const fs::path directory = test::scratchDirectory("GdalShapefile");
    {
        DatasetPtr buildings = createDataset("ESRI Shapefile", directory / "buildings.shp");
        ASSERT_NE(buildings, nullptr);
        addPolygonLayer(*buildings, "buildings", knownBuildings());
        DatasetPtr roads = createDataset("ESRI Shapefile", directory / "roads.shp");
        ASSERT_NE(roads, nullptr);
        addLineLayer(*roads, "roads", {{{{-10, -20}, {90, -20}}, 5, ""}, {{{-10, -40}, {40, -40}, {40, -60}}, 3, ""}});
    }
    const std::vector<std::string> inputs{(directory / "buildings.shp").string(), (directory / "roads.shp").string()};
    const CityModel city = importInputs(inputs, {});
    EXPECT_EQ(city.frame.crs, "EPSG:25833");
    // The data spans E -10..90 and N -60..70 around (kE0, kN0): the origin is its rounded centre.
    EXPECT_EQ(city.frame.origin, Point2(kE0 + 40.0, kN0 + 5.0));
    ASSERT_EQ(city.buildings.size(), 3u);
    const Building* a = named(city, "A");
    const Building* b = named(city, "B");
    const Building* c = named(city, "C");
    ASSERT_TRUE(a && b && c);
    EXPECT_DOUBLE_EQ(a->height_m, 15.0);
    EXPECT_EQ(a->heightSource, HeightSource::Measured);
    EXPECT_NEAR(area_m2(a->footprint), 200.0, 1e-6);
    Point2 low(1e300);
    for (Point2 p : a->footprint.outer) low = glm::min(low, p);
    EXPECT_NEAR(low.x + city.frame.origin.x - kE0, 0.0, 1e-6);
    EXPECT_NEAR(low.y + city.frame.origin.y - kN0, 0.0, 1e-6);
    EXPECT_NEAR(area_m2(b->footprint), 100.0, 1e-6);  // counter-clockwise now
    EXPECT_DOUBLE_EQ(b->height_m, 7.5);
    ASSERT_EQ(c->footprint.holes.size(), 1u);
    EXPECT_NEAR(area_m2(c->footprint), 800.0, 1e-6);
    ASSERT_EQ(city.roads.size(), 2u);
    EXPECT_EQ(city.roads[0].weight, 5);
    EXPECT_EQ(city.roads[1].weight, 3);
    EXPECT_EQ(city.roads[1].line.size(), 3u);
    EXPECT_NEAR(glm::distance(city.roads[0].line[0], city.roads[0].line[1]), 100.0, 1e-6);
}

TEST(GdalReader, GeoPackageLayersMissingValuesAndBadHeights) {
    const fs::path path = test::scratchDirectory("GdalGeoPackage") / "city.gpkg";
    {
        DatasetPtr dataset = createDataset("GPKG", path);
        ASSERT_NE(dataset, nullptr);
        std::vector<PolygonFeature> buildings = knownBuildings();
        buildings.push_back({rectangle(200, 0, 10, 10), std::nullopt, "NoHeight"});
        buildings.push_back({rectangle(400, 0, 20, 20), -3.0, "Negative"});
        buildings.push_back({rectangle(60, 0, 1e-3, 1e-3), 5.0, "Sliver"});
        addPolygonLayer(*dataset, "buildings", buildings);
        addPolygonLayer(*dataset, "sheds", {{rectangle(600, 0, 5, 5), std::nullopt, "Shed"}}, /*heightField=*/nullptr);
        addLineLayer(*dataset, "roads",
                     {{{{0, -20}, {100, -20}}, 6, ""},
                      {{{0, -30}, {100, -30}}, std::nullopt, "residential"},
                      {{{0, -40}, {100, -40}}, std::nullopt, "footway"},  // not a road by default
                      {{{0, -50}, {100, -50}}, std::nullopt, ""}});
    }
    const std::vector<std::string> inputs{path.string()};
    const CityModel city = importInputs(inputs, {});
    EXPECT_EQ(city.frame.crs, "EPSG:25833");
    EXPECT_EQ(city.buildings.size(), 6u);  // the sliver is dropped
    const Building* noHeight = named(city, "NoHeight");
    const Building* negative = named(city, "Negative");
    const Building* shed = named(city, "Shed");
    ASSERT_TRUE(noHeight && negative && shed);
    // Missing heights follow the rule: too few measured neighbours, so by footprint area.
    EXPECT_EQ(noHeight->heightSource, HeightSource::Rule);
    EXPECT_DOUBLE_EQ(noHeight->height_m, 6.0);      // 100 m^2: two floors
    EXPECT_EQ(negative->heightSource, HeightSource::Rule);
    EXPECT_DOUBLE_EQ(negative->height_m, 12.0);     // 400 m^2: four floors
    EXPECT_EQ(shed->heightSource, HeightSource::Rule);
    EXPECT_DOUBLE_EQ(shed->height_m, 3.0);          // 25 m^2 in a layer without a height field
    auto hasWarning = [&](const std::string& reason) {
        return std::any_of(city.warnings.begin(), city.warnings.end(), [&](const Warning& w) { return w.reason.find(reason) == 0; });
    };
    EXPECT_TRUE(hasWarning("invalid height"));
    EXPECT_TRUE(hasWarning("degenerate footprint"));
    EXPECT_TRUE(hasWarning("no height field"));
    ASSERT_EQ(city.roads.size(), 3u);
    EXPECT_EQ(city.roads[0].weight, 6);
    EXPECT_EQ(city.roads[1].weight, 2);  // from highway=residential
    EXPECT_EQ(city.roads[2].weight, 2);  // nothing known: an ordinary street
}

TEST(GdalReader, HeightFieldOption) {
    const fs::path path = test::scratchDirectory("GdalHeightField") / "hoehe.gpkg";
    {
        DatasetPtr dataset = createDataset("GPKG", path);
        ASSERT_NE(dataset, nullptr);
        addPolygonLayer(*dataset, "gebaeude", {{rectangle(0, 0, 10, 10), 21.0, "X"}}, "hoehe");
    }
    const std::vector<std::string> inputs{path.string()};
    ImportOptions options;
    EXPECT_EQ(importInputs(inputs, options).buildings.at(0).heightSource, HeightSource::Rule);
    options.heightField = "hoehe";
    const CityModel city = importInputs(inputs, options);
    EXPECT_EQ(city.buildings.at(0).heightSource, HeightSource::Measured);
    EXPECT_DOUBLE_EQ(city.buildings.at(0).height_m, 21.0);
}

TEST(GdalReader, GeoJsonInLonLatGetsItsUtmZone) {
    const fs::path path = test::scratchDirectory("GdalGeoJson") / "block.geojson";
    {
        std::ofstream stream(path);
        stream << R"({"type": "FeatureCollection", "features": [
            {"type": "Feature", "properties": {"height": 30, "name": "Tower"},
             "geometry": {"type": "Polygon", "coordinates": [[[2.2945, 48.8582], [2.2947, 48.8582],
                                                              [2.2947, 48.8584], [2.2945, 48.8584], [2.2945, 48.8582]]]}}]})";
    }
    const std::vector<std::string> inputs{path.string()};
    const CityModel city = importInputs(inputs, {});
    EXPECT_EQ(city.frame.crs, "EPSG:32631");  // Paris: UTM 31N
    ASSERT_EQ(city.buildings.size(), 1u);
    EXPECT_DOUBLE_EQ(city.buildings[0].height_m, 30.0);
    // 0.0002 degrees square at 48.86 N: about 14.7 m x 22.2 m.
    EXPECT_NEAR(area_m2(city.buildings[0].footprint), 14.68 * 22.24, 5.0);
}

}  // namespace
}  // namespace cw::generalization
