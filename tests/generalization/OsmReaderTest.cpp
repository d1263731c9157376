// The OSM importer on the real extracts of shared/data/osm (counts from SOURCES.md).

#include <cw/generalization/import.h>

#include "import/SourceData.h"

#include <TestData.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cw::generalization {
namespace {

struct Imported {
    CityModel city;
    double seconds = 0.0;
};

Imported importTimed(const std::filesystem::path& path, const ImportOptions& options = {}) {
    const std::vector<std::string> inputs{path.string()};
    const auto start = std::chrono::steady_clock::now();
    Imported result{importInputs(inputs, options)};
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ timing   ] %s: %.3f s, %zu buildings, %zu roads, %zu water, %zu warnings\n",
                path.filename().c_str(), result.seconds, result.city.buildings.size(), result.city.roads.size(),
                result.city.water.size(), result.city.warnings.size());
    return result;
}

std::size_t countHeightSource(const CityModel& city, HeightSource source) {
    return static_cast<std::size_t>(std::count_if(city.buildings.begin(), city.buildings.end(),
                                                  [&](const Building& b) { return b.heightSource == source; }));
}

std::size_t countWarnings(const CityModel& city, const std::string& reasonPrefix) {
    return static_cast<std::size_t>(std::count_if(city.warnings.begin(), city.warnings.end(), [&](const Warning& w) {
        return w.reason.rfind(reasonPrefix, 0) == 0;
    }));
}

// Every coordinate finite and within `radius_m` of the origin; rings valid and oriented.
void expectSaneGeometry(const CityModel& city, double radius_m) {
    std::size_t bad = 0, misoriented = 0;
    auto check = [&](Point2 p) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > radius_m || std::abs(p.y) > radius_m) ++bad;
    };
    auto checkRing = [&](const Ring& ring) {
        for (Point2 p : ring) check(p);
    };
    double area_m2 = 0.0;
    for (const Building& building : city.buildings) {
        checkRing(building.footprint.outer);
        ASSERT_GE(building.footprint.outer.size(), 3u) << building.sourceId;
        double twiceArea = 0.0;
        const Ring& ring = building.footprint.outer;
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const Point2 a = ring[i], b = ring[(i + 1) % ring.size()];
            twiceArea += a.x * b.y - b.x * a.y;
        }
        if (twiceArea <= 0.0) ++misoriented;
        area_m2 += 0.5 * twiceArea;
        EXPECT_TRUE(std::isfinite(building.height_m)) << building.sourceId;
        EXPECT_GT(building.height_m, 0.0) << building.sourceId;
    }
    for (const Road& road : city.roads) {
        for (Point2 p : road.line) check(p);
        EXPECT_GE(road.line.size(), 2u);
        EXPECT_GE(road.weight, 1);
        EXPECT_LE(road.weight, 7);
    }
    for (const WaterArea& water : city.water) checkRing(water.area.outer);
    EXPECT_EQ(bad, 0u) << "coordinates outside " << radius_m << " m of the origin";
    EXPECT_EQ(misoriented, 0u) << "outer rings must be counter-clockwise";
    if (!city.buildings.empty()) {
        EXPECT_GT(area_m2 / static_cast<double>(city.buildings.size()), 20.0);
    }
}

TEST(OsmReader, NycWestVillageIsUnsortedButComplete) {
    CW_REQUIRE_TEST_DATA(path, "osm/nyc_west_village.osm.pbf");
    const Imported imported = importTimed(path);
    const CityModel& city = imported.city;
    EXPECT_EQ(city.frame.crs, "EPSG:32618");
    // 1,520 building ways + 5 relations; heights on 1,509 + 5.
    EXPECT_NEAR(static_cast<double>(city.buildings.size()), 1525.0, 30.0);
    EXPECT_NEAR(static_cast<double>(countHeightSource(city, HeightSource::Measured)), 1514.0, 30.0);
    EXPECT_GT(city.roads.size(), 30u);
    std::vector<double> measured;
    for (const Building& b : city.buildings) {
        if (b.heightSource == HeightSource::Measured) measured.push_back(b.height_m);
    }
    ASSERT_FALSE(measured.empty());
    std::sort(measured.begin(), measured.end());
    EXPECT_NEAR(measured[measured.size() / 2], 14.2, 1.0);  // median height in SOURCES.md
    EXPECT_NEAR(measured.back(), 69.4, 1.0);
    expectSaneGeometry(city, 5000.0);
}

TEST(OsmReader, MonacoHasTheBigFootprintSet) {
    CW_REQUIRE_TEST_DATA(path, "osm/monaco.osm.pbf");
    const Imported imported = importTimed(path);
    const CityModel& city = imported.city;
    EXPECT_EQ(city.frame.crs, "EPSG:32632");
    EXPECT_NEAR(static_cast<double>(city.buildings.size()), 23373.0, 500.0);
    EXPECT_GT(city.roads.size(), 1000u);
    EXPECT_LE(countHeightSource(city, HeightSource::Measured), 5u);  // almost no heights in the data
    EXPECT_GT(countHeightSource(city, HeightSource::Rule), 22000u);
    // The origin is the centre of the data, rounded to the metre.
    EXPECT_EQ(city.frame.origin.x, std::round(city.frame.origin.x));
    EXPECT_NEAR(city.frame.origin.y, 4.85e6, 0.05e6);
    expectSaneGeometry(city, 8000.0);
}

TEST(OsmReader, LondonCity) {
    CW_REQUIRE_TEST_DATA(path, "osm/london_city.osm.pbf");
    const Imported imported = importTimed(path);
    const CityModel& city = imported.city;
    EXPECT_EQ(city.frame.crs, "EPSG:32630");
    EXPECT_NEAR(static_cast<double>(city.buildings.size()), 2160.0, 80.0);
    // 1,053 buildings tagged with height or levels.
    const std::size_t tagged = countHeightSource(city, HeightSource::Measured) + countHeightSource(city, HeightSource::Levels);
    EXPECT_NEAR(static_cast<double>(tagged), 1053.0, 40.0);
    EXPECT_GT(countHeightSource(city, HeightSource::Levels), 1000u);
    EXPECT_GT(city.roads.size(), 1000u);
    expectSaneGeometry(city, 15000.0);
}

TEST(OsmReader, MunichCentre) {
    CW_REQUIRE_TEST_DATA(path, "osm/munich_centre.osm.pbf");
    const Imported imported = importTimed(path);
    const CityModel& city = imported.city;
    EXPECT_EQ(city.frame.crs, "EPSG:32632");
    EXPECT_NEAR(static_cast<double>(city.buildings.size()), 2427.0, 80.0);
    const std::size_t tagged = countHeightSource(city, HeightSource::Measured) + countHeightSource(city, HeightSource::Levels);
    EXPECT_NEAR(static_cast<double>(tagged), 625.0, 30.0);
    EXPECT_NEAR(static_cast<double>(countHeightSource(city, HeightSource::Measured)), 54.0, 10.0);
    EXPECT_GT(city.roads.size(), 500u);  // of 2,959 highway ways, most in the core are footways
    expectSaneGeometry(city, 15000.0);

    // The keys salience reads stay with the building (any value), in the data's order; others (height) do not.
    const auto dom = std::find_if(city.buildings.begin(), city.buildings.end(),
                                  [](const Building& b) { return b.name == "Liebfrauendom"; });
    ASSERT_NE(dom, city.buildings.end());
    std::vector<std::string> kept;
    for (const Tag& tag : dom->tags) kept.push_back(tag.key + "=" + tag.value);
    EXPECT_EQ(kept, (std::vector<std::string>{"amenity=place_of_worship", "tourism=attraction", "building=cathedral",
                                              "wikidata=Q167193", "wikipedia=de:Frauenkirche (München)",
                                              "roof:shape=gabled"}));
    // place=square and pedestrian areas: 3 squares and 62 areas, some of them multipolygons.
    EXPECT_GE(city.squares.size(), 40u);
}

TEST(OsmReader, HelsinkiIsClippedWithMissingNodes) {
    CW_REQUIRE_TEST_DATA(path, "osm/helsinki_centre.osm.pbf");
    const Imported imported = importTimed(path);
    const CityModel& city = imported.city;
    EXPECT_EQ(city.frame.crs, "EPSG:32635");
    // 433 ways + 67 relations, less those cut by the bbox.
    EXPECT_GT(city.buildings.size(), 400u);
    EXPECT_LT(city.buildings.size(), 560u);
    EXPECT_GT(countHeightSource(city, HeightSource::Levels), 120u);
    // Every building is either imported or reported: 433 ways + 67 relations.
    const std::size_t skipped = countWarnings(city, "missing node locations") - countWarnings(city, "missing node locations (road") +
                                countWarnings(city, "missing relation members");
    EXPECT_GT(skipped, 10u);
    EXPECT_NEAR(static_cast<double>(city.buildings.size() + skipped), 500.0, 25.0);
    // Roads crossing the cut are kept in pieces and reported.
    EXPECT_GT(countWarnings(city, "missing node locations (road cut at the gap)"), 0u);
    EXPECT_GT(city.roads.size(), 500u);
    for (const Warning& warning : city.warnings) EXPECT_EQ(warning.source, path.string());
    expectSaneGeometry(city, 5000.0);
}

TEST(OsmReader, MinorWaysOnlyWhenAsked) {
    CW_REQUIRE_TEST_DATA(path, "osm/helsinki_centre.osm.pbf");
    const std::vector<std::string> inputs{path.string()};
    ImportOptions options;
    const CityModel streets = importInputs(inputs, options);
    options.includeMinorWays = true;
    const CityModel all = importInputs(inputs, options);
    EXPECT_GT(all.roads.size(), streets.roads.size());
    EXPECT_EQ(all.buildings.size(), streets.buildings.size());
}

TEST(OsmReader, MetresPerLevelScalesLevelHeights) {
    CW_REQUIRE_TEST_DATA(path, "osm/london_city.osm.pbf");
    const std::vector<std::string> inputs{path.string()};
    ImportOptions options;
    const CityModel standard = importInputs(inputs, options);
    options.metresPerLevel = 4.0;
    const CityModel tall = importInputs(inputs, options);
    ASSERT_EQ(standard.buildings.size(), tall.buildings.size());
    std::size_t compared = 0;
    for (std::size_t i = 0; i < standard.buildings.size(); ++i) {
        if (standard.buildings[i].heightSource != HeightSource::Levels) continue;
        EXPECT_NEAR(tall.buildings[i].height_m, standard.buildings[i].height_m * 4.0 / 3.0, 1e-9);
        ++compared;
    }
    EXPECT_GT(compared, 1000u);
}

TEST(OsmReader, ParsesLengths) {
    using detail::parseLength_m;
    EXPECT_DOUBLE_EQ(parseLength_m("12"), 12.0);
    EXPECT_DOUBLE_EQ(parseLength_m("12.5 m"), 12.5);
    EXPECT_DOUBLE_EQ(parseLength_m("12.5m"), 12.5);
    EXPECT_DOUBLE_EQ(parseLength_m("12,5"), 12.5);
    EXPECT_NEAR(parseLength_m("40'"), 12.192, 1e-9);
    EXPECT_NEAR(parseLength_m("40 ft"), 12.192, 1e-9);
    EXPECT_NEAR(parseLength_m("10'6\""), 3.2004, 1e-9);
    EXPECT_LT(parseLength_m("tall"), 0.0);
    EXPECT_LT(parseLength_m(""), 0.0);
    EXPECT_LT(parseLength_m("12 storeys"), 0.0);
}

}  // namespace
}  // namespace cw::generalization
