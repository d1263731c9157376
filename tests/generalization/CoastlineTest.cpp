// natural=coastline: the sea closed against the extract's bounds, on small hand-made OSM files and
// on Monaco, whose harbour and open sea must be water and whose casino and palace must not.

#include <cw/generalization/generalize.h>
#include <cw/generalization/import.h>
#include <cw/generalization/polygon.h>

#include "CrsTransform.h"
#include "geometry/predicates.h"
#include "import/Coastline.h"

#include <TestData.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;

// The hand-made files lie near Berlin (UTM 33N); a node at (x, y) is x metres east and y metres
// north of kLon0/kLat0, and the extract's bounds are the square 0..1000 m.
constexpr double kLat0 = 52.52, kLon0 = 13.4;
constexpr double kMetresPerDegreeLat = 111'320.0;
constexpr double kBox_m = 1000.0;

Point2 lonLatOf(Point2 local_m) {
    const double metresPerDegreeLon = kMetresPerDegreeLat * std::cos(kLat0 * std::numbers::pi / 180.0);
    return {kLon0 + local_m.x / metresPerDegreeLon, kLat0 + local_m.y / kMetresPerDegreeLat};
}

struct Node {
    int id;
    Point2 at_m;
};

struct Way {
    int id;
    std::vector<int> refs;
    std::vector<std::pair<std::string, std::string>> tags;
};

// An OSM XML file with the given coastline (and other) ways, a road on land so that the import has
// something besides water, and the 0..1000 m bounds unless `withBounds` is false.
fs::path writeOsm(const std::string& name, const std::vector<Node>& nodes, const std::vector<Way>& ways,
                  bool withBounds = true, const std::string& relations = {}) {
    std::ostringstream osm;
    osm.precision(12);
    osm << "<?xml version='1.0' encoding='UTF-8'?>\n<osm version=\"0.6\" generator=\"test\">\n";
    if (withBounds) {
        const Point2 low = lonLatOf({0.0, 0.0}), high = lonLatOf({kBox_m, kBox_m});
        osm << " <bounds minlat=\"" << low.y << "\" minlon=\"" << low.x << "\" maxlat=\"" << high.y << "\" maxlon=\""
            << high.x << "\"/>\n";
    }
    std::vector<Node> all = nodes;
    all.push_back({9001, {100.0, 950.0}});
    all.push_back({9002, {900.0, 950.0}});
    for (const Node& node : all) {
        const Point2 lonLat = lonLatOf(node.at_m);
        osm << " <node id=\"" << node.id << "\" version=\"1\" lat=\"" << lonLat.y << "\" lon=\"" << lonLat.x << "\"/>\n";
    }
    std::vector<Way> allWays = ways;
    allWays.push_back({9100, {9001, 9002}, {{"highway", "primary"}}});
    for (const Way& way : allWays) {
        osm << " <way id=\"" << way.id << "\" version=\"1\">\n";
        for (const int ref : way.refs) osm << "  <nd ref=\"" << ref << "\"/>\n";
        for (const auto& [key, value] : way.tags) osm << "  <tag k=\"" << key << "\" v=\"" << value << "\"/>\n";
        osm << " </way>\n";
    }
    osm << relations << "</osm>\n";
    const fs::path path = test::scratchDirectory("Coastline." + name) / (name + ".osm");
    std::ofstream(path) << osm.str();
    return path;
}

const std::vector<std::pair<std::string, std::string>> kCoastline{{"natural", "coastline"}};

CityModel importOne(const fs::path& path) {
    const std::vector<std::string> inputs{path.string()};
    return importInputs(inputs, {});
}

// A point of the data's CRS (lon/lat) in the city frame, as the importer placed it.
Point2 cityPointOf(const CityModel& city, Point2 lonLat_deg) {
    const CrsTransform toFrame("EPSG:4326", city.frame.crs);
    return toFrame.transform(lonLat_deg) - city.frame.origin;
}

bool inPolygon(const Polygon& polygon, Point2 point) {
    if (!geometry::ringContains(polygon.outer, point)) return false;
    return std::none_of(polygon.holes.begin(), polygon.holes.end(), [&](const Ring& hole) { return geometry::ringContains(hole, point); });
}

bool inWater(const CityModel& city, Point2 lonLat_deg) {
    const Point2 point = cityPointOf(city, lonLat_deg);
    return std::any_of(city.water.begin(), city.water.end(), [&](const WaterArea& water) { return inPolygon(water.area, point); });
}

bool inSyntheticWater(const CityModel& city, Point2 local_m) { return inWater(city, lonLatOf(local_m)); }

bool inSea(const CityModel& city, Point2 point) {
    return std::any_of(city.water.begin(), city.water.end(), [&](const WaterArea& water) {
        return water.sourceId.rfind("osm:sea", 0) == 0 && inPolygon(water.area, point);
    });
}

std::size_t seaCount(const CityModel& city) {
    return static_cast<std::size_t>(std::count_if(city.water.begin(), city.water.end(), [](const WaterArea& water) {
        return water.sourceId.rfind("osm:sea", 0) == 0;
    }));
}

std::vector<Warning> coastlineWarnings(const CityModel& city) {
    std::vector<Warning> found;
    std::copy_if(city.warnings.begin(), city.warnings.end(), std::back_inserter(found),
                 [](const Warning& warning) { return warning.reason.find("coastline") != std::string::npos; });
    return found;
}

// A coastline from west to east through the middle of the box: land north (left), sea south.
const std::vector<Node> kCrossingNodes{{1, {-100.0, 500.0}}, {2, {500.0, 520.0}}, {3, {1100.0, 500.0}}};

TEST(Coastline, CrossingTheBoundsMakesSeaOnItsRightOnly) {
    const CityModel city = importOne(writeOsm("Crossing", kCrossingNodes, {{10, {1, 2, 3}, kCoastline}}));
    EXPECT_TRUE(coastlineWarnings(city).empty());
    EXPECT_GT(seaCount(city), 0u);
    EXPECT_TRUE(inSyntheticWater(city, {500.0, 200.0}));
    EXPECT_TRUE(inSyntheticWater(city, {20.0, 20.0}));
    EXPECT_FALSE(inSyntheticWater(city, {500.0, 800.0}));
    EXPECT_FALSE(inSyntheticWater(city, {980.0, 980.0}));
    // The sea reaches the bounds and no farther: about half of the 1 km square.
    double sea_m2 = 0.0;
    for (const WaterArea& water : city.water) sea_m2 += area_m2(water.area);
    EXPECT_NEAR(sea_m2, 0.5 * kBox_m * kBox_m + 10.0 * kBox_m, 0.02 * kBox_m * kBox_m);
}

TEST(Coastline, ReversedWayFlipsTheSides) {
    const CityModel city = importOne(writeOsm("Reversed", kCrossingNodes, {{10, {3, 2, 1}, kCoastline}}));
    EXPECT_TRUE(coastlineWarnings(city).empty());
    EXPECT_TRUE(inSyntheticWater(city, {500.0, 800.0}));
    EXPECT_FALSE(inSyntheticWater(city, {500.0, 200.0}));
}

TEST(Coastline, IslandRingIsLandInsideTheSea) {
    std::vector<Node> nodes = kCrossingNodes;
    // Counter-clockwise: land inside.
    nodes.insert(nodes.end(), {{20, {400.0, 150.0}}, {21, {600.0, 150.0}}, {22, {600.0, 350.0}}, {23, {400.0, 350.0}}});
    const CityModel city =
        importOne(writeOsm("Island", nodes, {{10, {1, 2, 3}, kCoastline}, {11, {20, 21, 22, 23, 20}, kCoastline}}));
    EXPECT_TRUE(coastlineWarnings(city).empty());
    EXPECT_FALSE(inSyntheticWater(city, {500.0, 250.0}));
    EXPECT_TRUE(inSyntheticWater(city, {500.0, 100.0}));
    EXPECT_TRUE(inSyntheticWater(city, {200.0, 250.0}));
    EXPECT_FALSE(inSyntheticWater(city, {500.0, 800.0}));
}

TEST(Coastline, IslandAloneInTheSeaMakesEverythingElseSea) {
    const std::vector<Node> nodes{{20, {400.0, 150.0}}, {21, {600.0, 150.0}}, {22, {600.0, 350.0}}, {23, {400.0, 350.0}}};
    const CityModel city = importOne(writeOsm("LoneIsland", nodes, {{11, {20, 21, 22, 23, 20}, kCoastline}}));
    EXPECT_TRUE(coastlineWarnings(city).empty());
    EXPECT_FALSE(inSyntheticWater(city, {500.0, 250.0}));
    EXPECT_TRUE(inSyntheticWater(city, {800.0, 800.0}));
}

TEST(Coastline, TwoWaysAreJoinedByTheirSharedNode) {
    // The later way has the lower id, so joining must follow node ids, not the file's order.
    const CityModel city =
        importOne(writeOsm("Joined", kCrossingNodes, {{20, {1, 2}, kCoastline}, {10, {2, 3}, kCoastline}}));
    EXPECT_TRUE(coastlineWarnings(city).empty());
    EXPECT_TRUE(inSyntheticWater(city, {500.0, 200.0}));
    EXPECT_FALSE(inSyntheticWater(city, {500.0, 800.0}));
}

TEST(Coastline, EndsJustInsideTheBoundsAreCarriedOnToThem) {
    // An extract cut at its bounds drops the nodes outside: the coastline ends one segment short.
    // The carried-on ends are horizontal edges, at a low and at a high point of the chain (the
    // latter is where Clipper splits open paths; see clipToBounds()).
    for (const double middle_m : {520.0, 480.0}) {
        const std::vector<Node> nodes{{1, {30.0, 500.0}}, {2, {500.0, middle_m}}, {3, {990.0, 500.0}}};
        const CityModel city = importOne(writeOsm("ShortEnds", nodes, {{10, {1, 2, 3}, kCoastline}}));
        EXPECT_TRUE(coastlineWarnings(city).empty()) << middle_m;
        EXPECT_TRUE(inSyntheticWater(city, {10.0, 200.0})) << middle_m;
        EXPECT_TRUE(inSyntheticWater(city, {995.0, 200.0})) << middle_m;
        EXPECT_FALSE(inSyntheticWater(city, {500.0, 800.0})) << middle_m;
    }
}

TEST(Coastline, BrokenChainWarnsNamingItsWaysAndAddsNoSea) {
    const std::vector<Node> nodes{{1, {-100.0, 500.0}}, {2, {300.0, 520.0}}, {3, {500.0, 510.0}}};
    const CityModel city = importOne(writeOsm("Broken", nodes, {{10, {1, 2}, kCoastline}, {11, {2, 3}, kCoastline}}));
    EXPECT_EQ(seaCount(city), 0u);
    const std::vector<Warning> warnings = coastlineWarnings(city);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].feature.find("osm:w10"), std::string::npos) << warnings[0].feature;
    EXPECT_NE(warnings[0].feature.find("osm:w11"), std::string::npos) << warnings[0].feature;
    EXPECT_NE(warnings[0].reason.find("no sea"), std::string::npos) << warnings[0].reason;
}

TEST(Coastline, DisagreeingDirectionsWarnAndAddNoSea) {
    // Two coastlines crossing the box both with land to the north: the sea between them has land on
    // both sides, which no closing along the bounds can honour.
    const std::vector<Node> nodes{{1, {-100.0, 300.0}}, {2, {1100.0, 300.0}}, {3, {-100.0, 700.0}}, {4, {1100.0, 700.0}}};
    const CityModel city = importOne(writeOsm("Disagree", nodes, {{10, {1, 2}, kCoastline}, {11, {3, 4}, kCoastline}}));
    EXPECT_EQ(seaCount(city), 0u);
    EXPECT_EQ(coastlineWarnings(city).size(), 1u);
}

TEST(Coastline, WithoutBoundsTheNodesBoxCloses) {
    // The road (y = 950) and the coastline span the nodes' box; a lone node sets its bottom.
    std::vector<Node> nodes{{1, {0.0, 500.0}}, {2, {500.0, 520.0}}, {3, {1000.0, 500.0}}, {4, {500.0, 0.0}}};
    const CityModel city = importOne(writeOsm("NoBounds", nodes, {{10, {1, 2, 3}, kCoastline}}, false));
    EXPECT_TRUE(coastlineWarnings(city).empty());
    EXPECT_TRUE(inSyntheticWater(city, {500.0, 200.0}));
    EXPECT_FALSE(inSyntheticWater(city, {500.0, 800.0}));
}

TEST(Coastline, LakeMultipolygonStaysWaterBesideTheSea) {
    std::vector<Node> nodes = kCrossingNodes;
    nodes.insert(nodes.end(), {{30, {100.0, 700.0}}, {31, {300.0, 700.0}}, {32, {300.0, 850.0}}, {33, {100.0, 850.0}}});
    const std::string lake = " <relation id=\"500\" version=\"1\">\n  <member type=\"way\" ref=\"40\" role=\"outer\"/>\n"
                             "  <tag k=\"type\" v=\"multipolygon\"/>\n  <tag k=\"natural\" v=\"water\"/>\n </relation>\n";
    const CityModel city =
        importOne(writeOsm("Lake", nodes, {{10, {1, 2, 3}, kCoastline}, {40, {30, 31, 32, 33, 30}, {}}}, true, lake));
    EXPECT_TRUE(coastlineWarnings(city).empty());
    const Point2 inLake = cityPointOf(city, lonLatOf({200.0, 775.0}));
    EXPECT_TRUE(std::any_of(city.water.begin(), city.water.end(), [&](const WaterArea& water) {
        return water.sourceId == "osm:r500" && inPolygon(water.area, inLake);
    }));
    EXPECT_TRUE(inSyntheticWater(city, {500.0, 200.0}));
    EXPECT_FALSE(inSyntheticWater(city, {500.0, 600.0}));
}

TEST(Coastline, SeaIsCutIntoTilesDeterministically) {
    const std::vector<Node> nodes{{1, {-100.0, 2900.0}}, {2, {5100.0, 2900.0}}};
    const Point2 low = lonLatOf({0.0, 0.0}), high = lonLatOf({5000.0, 3000.0});
    const std::vector<detail::CoastlineWay> ways{{10, {1, 2}, {lonLatOf(nodes[0].at_m), lonLatOf(nodes[1].at_m)}}};
    detail::SourceData first, second;
    detail::appendSea(ways, geometry::Box2{low, high}, first);
    detail::appendSea(ways, geometry::Box2{low, high}, second);
    EXPECT_TRUE(first.warnings.empty());
    // 5 x 3 tiles of 1 km, all sea.
    ASSERT_EQ(first.water.size(), 15u);
    ASSERT_EQ(second.water.size(), first.water.size());
    for (std::size_t i = 0; i < first.water.size(); ++i) {
        EXPECT_EQ(first.water[i].sourceId, second.water[i].sourceId);
        EXPECT_EQ(first.water[i].area.outer, second.water[i].area.outer);
        const geometry::Box2 box = geometry::boundsOf(first.water[i].area.outer);
        EXPECT_LE((box.max.y - box.min.y) * kMetresPerDegreeLat, detail::kSeaTile_m + 1.0);
    }
    EXPECT_EQ(first.water[0].sourceId, "osm:sea");
    EXPECT_EQ(first.water[1].sourceId, "osm:sea#2");
}

// ---- real extracts ----------------------------------------------------------------------------

double seaArea_m2(const CityModel& city) {
    double total_m2 = 0.0;
    for (const WaterArea& water : city.water)
        if (water.sourceId.rfind("osm:sea", 0) == 0) total_m2 += area_m2(water.area);
    return total_m2;
}

std::size_t buildingsInSea(const CityModel& city) {
    return static_cast<std::size_t>(std::count_if(city.buildings.begin(), city.buildings.end(), [&](const Building& building) {
        return inSea(city, centroidOf(building.footprint));
    }));
}

// A hard cut: the coastline ways lose their nodes outside the bounds, so every piece ends a few
// metres inside them (and one end carried across a vertical edge trips Clipper's open-path split).
TEST(Coastline, HelsinkiCutAtItsBoundsStillClosesTheSea) {
    CW_REQUIRE_TEST_DATA(path, "osm/helsinki_centre.osm.pbf");
    const CityModel city = importOne(path);
    for (const Warning& warning : coastlineWarnings(city)) ADD_FAILURE() << warning.feature << ": " << warning.reason;
    // The harbour bays of a 1.0 x 1.7 km box; the ship M/S Maria and two pier buildings stand in them.
    EXPECT_GT(seaArea_m2(city), 50'000.0);
    EXPECT_LT(seaArea_m2(city), 400'000.0);
    EXPECT_LE(buildingsInSea(city), 4u);
}

// Complete ways: the coastline runs kilometres beyond the header's bounds and is clipped to them.
TEST(Coastline, NycHudsonIsSeaWithinTheHeaderBounds) {
    CW_REQUIRE_TEST_DATA(path, "osm/nyc_west_village.osm.pbf");
    const CityModel city = importOne(path);
    for (const Warning& warning : coastlineWarnings(city)) ADD_FAILURE() << warning.feature << ": " << warning.reason;
    // A strip of the Hudson along the west edge of the 1.2 x 0.74 km box.
    EXPECT_GT(seaArea_m2(city), 50'000.0);
    EXPECT_LT(seaArea_m2(city), 400'000.0);
    EXPECT_EQ(buildingsInSea(city), 0u);
}

// ---- Monaco -----------------------------------------------------------------------------------

// Points of SOURCES.md's Monaco extract, lon/lat.
const Point2 kPortHercule{7.4246, 43.7347};  // the harbour basin
const Point2 kOpenSea{7.440, 43.725};
const Point2 kCasino{7.4280, 43.7397};
const Point2 kPrincesPalace{7.4198, 43.7313};

class MonacoCoastline : public testing::Test {
protected:
    static void SetUpTestSuite() {
        const fs::path path = test::testDataRoot() / "osm/monaco.osm.pbf";
        if (!fs::exists(path)) return;
        const auto start = std::chrono::steady_clock::now();
        s_city = new CityModel(importOne(path));
        std::printf("[ timing   ] monaco.osm.pbf import: %.3f s, %zu water areas\n",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), s_city->water.size());
    }
    static void TearDownTestSuite() {
        delete s_city;
        s_city = nullptr;
    }
    static CityModel* s_city;
};

CityModel* MonacoCoastline::s_city = nullptr;

TEST_F(MonacoCoastline, HarbourAndOpenSeaAreWaterCasinoAndPalaceAreNot) {
    CW_REQUIRE_TEST_DATA(path, "osm/monaco.osm.pbf");
    ASSERT_NE(s_city, nullptr);
    const CityModel& city = *s_city;
    for (const Warning& warning : coastlineWarnings(city)) ADD_FAILURE() << warning.feature << ": " << warning.reason;
    EXPECT_GT(seaCount(city), 10u);
    EXPECT_TRUE(inWater(city, kPortHercule));
    EXPECT_TRUE(inWater(city, kOpenSea));
    EXPECT_FALSE(inWater(city, kCasino));
    EXPECT_FALSE(inWater(city, kPrincesPalace));
    // The harbour is sea from the coastline, not a water area of its own.
    EXPECT_TRUE(inSea(city, cityPointOf(city, kPortHercule)));
    // The sea floods no city: buildings standing in it are the odd one on a pier or breakwater.
    const std::size_t flooded = buildingsInSea(city);
    std::printf("[ info     ] %zu of %zu buildings have their centroid in the sea\n", flooded, city.buildings.size());
    EXPECT_LT(static_cast<double>(flooded), 0.002 * static_cast<double>(city.buildings.size()));
}

TEST_F(MonacoCoastline, GeneralizedLoasCarryTheSea) {
    CW_REQUIRE_TEST_DATA(path, "osm/monaco.osm.pbf");
    ASSERT_NE(s_city, nullptr);
    const auto start = std::chrono::steady_clock::now();
    const GeneralizedCity generalized = generalize(*s_city, GeneralizationOptions{});
    std::printf("[ timing   ] monaco generalize: %.3f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ASSERT_FALSE(generalized.loas.empty());
    const Point2 openSea = cityPointOf(*s_city, kOpenSea), casino = cityPointOf(*s_city, kCasino);
    for (const Loa& loa : generalized.loas) {
        EXPECT_TRUE(std::any_of(loa.water.begin(), loa.water.end(), [&](const Area& area) { return inPolygon(area.polygon, openSea); }))
            << "LOA " << loa.level;
        EXPECT_FALSE(std::any_of(loa.water.begin(), loa.water.end(), [&](const Area& area) { return inPolygon(area.polygon, casino); }))
            << "LOA " << loa.level;
    }
}

}  // namespace
}  // namespace cw::generalization
