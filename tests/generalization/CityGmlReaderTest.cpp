// The CityGML importer on the real files of shared/data/citygml (numbers from SOURCES.md).

#include <cw/generalization/import.h>

#include "import/SourceData.h"

#include <TestData.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cw::generalization {
namespace {

CityModel importTimed(const std::filesystem::path& path) {
    const std::vector<std::string> inputs{path.string()};
    const auto start = std::chrono::steady_clock::now();
    CityModel city = importInputs(inputs, {});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ timing   ] %s: %.3f s, %zu buildings, %zu warnings\n", path.filename().c_str(), seconds,
                city.buildings.size(), city.warnings.size());
    return city;
}

double outerArea_m2(const Building& building) {
    const Ring& ring = building.footprint.outer;
    double twice = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        twice += ring[i].x * ring[(i + 1) % ring.size()].y - ring[(i + 1) % ring.size()].x * ring[i].y;
    }
    return 0.5 * twice;
}

void expectNearOrigin(const CityModel& city, double radius_m) {
    for (const Building& building : city.buildings) {
        EXPECT_GT(outerArea_m2(building), 1.0) << building.sourceId;  // counter-clockwise, not a sliver
        for (Point2 p : building.footprint.outer) {
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << building.sourceId;
            ASSERT_LT(std::abs(p.x), radius_m) << building.sourceId;
            ASSERT_LT(std::abs(p.y), radius_m) << building.sourceId;
        }
    }
}

const Building* named(const CityModel& city, const std::string& name) {
    for (const Building& building : city.buildings) {
        if (building.name == name) return &building;
    }
    return nullptr;
}

TEST(CityGmlReader, BerlinMuseumIsland) {
    CW_REQUIRE_TEST_DATA(path, "citygml/berlin_lod2_3910_5820.gml");
    const CityModel city = importTimed(path);
    EXPECT_EQ(city.frame.crs, "EPSG:25833");
    ASSERT_EQ(city.buildings.size(), 56u);
    // The extent is E 390977-392020, N 5819967-5820386: the origin is its centre.
    EXPECT_NEAR(city.frame.origin.x, 391'498.0, 10.0);
    EXPECT_NEAR(city.frame.origin.y, 5'820'176.0, 10.0);
    expectNearOrigin(city, 600.0);

    const Building* marienkirche = named(city, "Marienkirche");
    ASSERT_NE(marienkirche, nullptr);
    EXPECT_NEAR(marienkirche->height_m, 88.04, 0.005);  // 88.03908 in the file
    EXPECT_EQ(marienkirche->heightSource, HeightSource::CityGml);
    EXPECT_EQ(marienkirche->sourceId.rfind("citygml:", 0), 0u);
    for (const char* name : {"Altes_Museum", "Neues_Museum", "Alte_Nationalgalerie", "Bodemuseum", "Kolonnaden"}) {
        EXPECT_NE(named(city, name), nullptr) << name;
    }
    // All 56 carry measuredHeight: mean 23.3 m, sd 14.0 m.
    double sum = 0.0;
    for (const Building& b : city.buildings) {
        EXPECT_EQ(b.heightSource, HeightSource::CityGml);
        sum += b.height_m;
    }
    EXPECT_NEAR(sum / 56.0, 23.3, 0.2);
    // Without terrain every building stands on the city's ground plane; the frame keeps the ground's
    // elevation (NHN): Berlin Mitte lies about 30-40 m above sea level.
    for (const Building& b : city.buildings) EXPECT_EQ(b.baseZ_m, 0.0);
    EXPECT_GT(city.frame.originZ_m, 25.0);
    EXPECT_LT(city.frame.originZ_m, 45.0);
}

TEST(CityGmlReader, Lod2BuildingsKeepTheirRoofAndWallSurfacesAboveTheirBase) {
    CW_REQUIRE_TEST_DATA(path, "citygml/berlin_lod2_3900_5820.gml");
    const CityModel city = importTimed(path);
    std::size_t roofs = 0, walls = 0, withSurfaces = 0;
    for (const Building& b : city.buildings) {
        if (!b.surfaces.empty()) ++withSurfaces;
        double top = 0.0, bottom = 1e9;
        for (const BuildingSurface& surface : b.surfaces) {
            ASSERT_EQ(surface.xy.size(), surface.height_m.size());
            ASSERT_GE(surface.xy.size(), 3u);
            (surface.kind == BuildingSurface::Kind::Roof ? roofs : walls) += 1;
            for (const double h : surface.height_m) top = std::max(top, h), bottom = std::min(bottom, h);
            // In the city frame, near the footprint (not in EPSG:25833 metres).
            for (const Point2& p : surface.xy) EXPECT_LT(glm::length(p), 2000.0);
        }
        if (b.surfaces.empty()) continue;
        EXPECT_NEAR(bottom, 0.0, 1e-6) << b.sourceId;  // heights above the base
        EXPECT_GT(top, 0.0) << b.sourceId;
    }
    // The file's 199 RoofSurface and 736 WallSurface hold 365 and 1818 polygons; buildings whose
    // footprint is split into parts keep prisms, so a few are left out.
    EXPECT_GT(withSurfaces, 60u);
    EXPECT_GT(roofs, 300u);
    EXPECT_LE(roofs, 365u);
    EXPECT_GT(walls, 1500u);
    EXPECT_LE(walls, 1818u);
}

TEST(CityGmlReader, BerlinFriedrichstrasse) {
    CW_REQUIRE_TEST_DATA(path, "citygml/berlin_lod2_3900_5820.gml");
    const CityModel city = importTimed(path);
    EXPECT_EQ(city.frame.crs, "EPSG:25833");
    EXPECT_EQ(city.buildings.size(), 75u);
    double highest = 0.0;
    for (const Building& b : city.buildings) highest = std::max(highest, b.height_m);
    EXPECT_NEAR(highest, 93.94, 0.01);
    expectNearOrigin(city, 500.0);
}

TEST(CityGmlReader, MoabitCompoundCrs) {
    CW_REQUIRE_TEST_DATA(path, "citygml/berlin_moabit_1bldg_lod2.gml");
    const CityModel city = importTimed(path);
    EXPECT_EQ(city.frame.crs, "EPSG:25833");  // the horizontal part of EPSG:25833 + EPSG:5783
    ASSERT_EQ(city.buildings.size(), 1u);
    EXPECT_NEAR(city.buildings[0].height_m, 4.09, 0.005);  // 4.08551 in the file
    EXPECT_EQ(city.buildings[0].heightSource, HeightSource::CityGml);
    EXPECT_GT(outerArea_m2(city.buildings[0]), 10.0);
    expectNearOrigin(city, 100.0);
}

TEST(CityGmlReader, BavariaAdvGaussKruegerZone4) {
    CW_REQUIRE_TEST_DATA(path, "citygml/bavaria_lod2_1bldg_DEBY_LOD2_5744682.gml");
    const CityModel city = importTimed(path);
    EXPECT_EQ(city.frame.crs, "EPSG:31468");
    ASSERT_EQ(city.buildings.size(), 1u);
    const Building& building = city.buildings[0];
    EXPECT_EQ(building.sourceId, "citygml:DEBY_LOD2_5744682");
    EXPECT_EQ(building.name, "DEBY_LOD2_5744682");
    // The attributes salience reads, the function without its code list prefix ("31001_9998").
    ASSERT_EQ(building.tags.size(), 2u);
    EXPECT_EQ(building.tags[0].key, "function");
    EXPECT_EQ(building.tags[0].value, "9998");
    EXPECT_EQ(building.tags[1].key, "roofType");
    EXPECT_EQ(building.tags[1].value, "3100");
    EXPECT_FALSE(building.detailedModel) << "LoD2";
    // No measuredHeight: the z extent of the envelope, 548.47 to 557.02 m.
    EXPECT_NEAR(building.height_m, 557.02 - 548.47, 0.01);
    EXPECT_EQ(building.baseZ_m, 0.0);
    EXPECT_NEAR(city.frame.originZ_m, 548.47, 0.01);
    // Inside the 15.8 m x 12.5 m envelope.
    EXPECT_GT(outerArea_m2(building), 50.0);
    EXPECT_LT(outerArea_m2(building), 15.8 * 12.6);
    EXPECT_NEAR(city.frame.origin.x, 4'490'663.0, 2.0);
    EXPECT_NEAR(city.frame.origin.y, 5'322'012.0, 2.0);
    expectNearOrigin(city, 20.0);
}

TEST(CityGmlReader, SrsNames) {
    using detail::crsFromSrsName;
    EXPECT_EQ(crsFromSrsName("EPSG:25833"), "EPSG:25833");
    EXPECT_EQ(crsFromSrsName("urn:ogc:def:crs:EPSG::25833"), "EPSG:25833");
    EXPECT_EQ(crsFromSrsName("urn:ogc:def:crs:EPSG:6.12:25832"), "EPSG:25832");
    EXPECT_EQ(crsFromSrsName("urn:ogc:def:crs,crs:EPSG:6.12:25833,crs:EPSG:6.12:5783"), "EPSG:25833");
    EXPECT_EQ(crsFromSrsName("http://www.opengis.net/def/crs/EPSG/0/3068"), "EPSG:3068");
    EXPECT_EQ(crsFromSrsName("urn:adv:crs:DE_DHDN_3GK2*DE_DHHN92_NH"), "EPSG:31466");
    EXPECT_EQ(crsFromSrsName("urn:adv:crs:DE_DHDN_3GK3"), "EPSG:31467");
    EXPECT_EQ(crsFromSrsName("urn:adv:crs:DE_DHDN_3GK4*DE_DHHN92_NH"), "EPSG:31468");
    EXPECT_EQ(crsFromSrsName("urn:adv:crs:DE_DHDN_3GK5*DE_DHHN92_NH"), "EPSG:31469");
    EXPECT_EQ(crsFromSrsName("urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH"), "EPSG:25832");
    EXPECT_EQ(crsFromSrsName("urn:adv:crs:ETRS89_UTM33"), "EPSG:25833");
    EXPECT_EQ(crsFromSrsName("something else"), "");
}

}  // namespace
}  // namespace cw::generalization
