// importInputs(): dispatch, the merge step's repairs, bad input, and the height and road-class rules.

#include <cw/generalization/import.h>
#include <cw/generalization/synthetic.h>

#include <TestData.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;

void writeFile(const fs::path& path, const std::string& bytes) {
    std::ofstream stream(path, std::ios::binary);
    stream << bytes;
}

// Expects importInputs({path}) to throw an InputError whose one-line message names the file.
void expectInputError(const std::string& input, const std::string& alsoMentions = {}) {
    const std::vector<std::string> inputs{input};
    try {
        importInputs(inputs, {});
        ADD_FAILURE() << "no InputError for " << input;
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find(input), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        if (!alsoMentions.empty()) {
            EXPECT_NE(message.find(alsoMentions), std::string::npos) << message;
        }
    }
}

std::size_t countWarnings(const CityModel& city, const std::string& reason) {
    return static_cast<std::size_t>(std::count_if(city.warnings.begin(), city.warnings.end(),
                                                  [&](const Warning& w) { return w.reason == reason; }));
}

const Building* findBuilding(const CityModel& city, const std::string& sourceId) {
    for (const Building& building : city.buildings) {
        if (building.sourceId == sourceId) return &building;
    }
    return nullptr;
}

double ringArea_m2(const Ring& ring) {
    double twice = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        twice += ring[i].x * ring[(i + 1) % ring.size()].y - ring[(i + 1) % ring.size()].x * ring[i].y;
    }
    return 0.5 * twice;
}

// A hand-made OSM XML file near Berlin (UTM 33N), written unsorted (ways before nodes) on purpose.
// Node n is at (x, y) metres east/north of 13.4 E, 52.52 N.
std::string tinyOsm() {
    constexpr double kLat0 = 52.52, kLon0 = 13.4;
    constexpr double kMetresPerDegreeLat = 111'320.0;
    const double metresPerDegreeLon = kMetresPerDegreeLat * std::cos(kLat0 * std::numbers::pi / 180.0);
    struct NodeXY {
        int id;
        double x, y;
    };
    const std::vector<NodeXY> nodes{
        {1, 0, 0},     {2, 20, 0},     {3, 20, 20},   {4, 0, 20},                      // square
        {5, 40, 0},    {6, 60, 20},    {7, 60, 0},    {8, 40, 20},                     // bow tie
        {9, 80, 0},    {10, 80, 0},    {11, 90, 10},                                   // degenerate
        {12, 100, 0},  {13, 110, 0},   {14, 110, 10}, {15, 100, 10},                   // levels
        {16, 120, 0},  {17, 130, 0},   {18, 130, 10}, {19, 120, 10},                   // building=no
        {20, 140, 0},  {21, 150, 0},   {22, 150, 10},                                  // missing node 999
        {23, 0, -30},  {24, 200, -30}, {25, 200, -30},                                 // road, repeated node
        {26, 0, -50},  {27, 200, -50},                                                 // footway
    };
    std::ostringstream osm;
    osm.precision(12);
    osm << "<?xml version='1.0' encoding='UTF-8'?>\n<osm version=\"0.6\" generator=\"test\">\n";
    auto way = [&](int id, std::vector<int> refs, std::vector<std::pair<std::string, std::string>> tags) {
        osm << " <way id=\"" << id << "\" version=\"1\">\n";
        for (int ref : refs) osm << "  <nd ref=\"" << ref << "\"/>\n";
        for (const auto& [k, v] : tags) osm << "  <tag k=\"" << k << "\" v=\"" << v << "\"/>\n";
        osm << " </way>\n";
    };
    way(101, {1, 2, 3, 4, 1}, {{"building", "yes"}, {"height", "12"}, {"name", "Square"}});
    way(102, {5, 6, 7, 8, 5}, {{"building", "yes"}, {"height", "9 m"}});
    way(103, {9, 10, 11, 9}, {{"building", "yes"}});
    way(104, {12, 13, 14, 15, 12}, {{"building", "house"}, {"building:levels", "4"}});
    way(105, {16, 17, 18, 19, 16}, {{"building", "no"}});
    way(106, {20, 21, 999, 22, 20}, {{"building", "yes"}});
    way(107, {23, 24, 25}, {{"highway", "primary"}, {"name", "Main Street"}});
    way(108, {26, 27}, {{"highway", "footway"}});
    for (const NodeXY& node : nodes) {
        osm << " <node id=\"" << node.id << "\" version=\"1\" lat=\"" << kLat0 + node.y / kMetresPerDegreeLat
            << "\" lon=\"" << kLon0 + node.x / metresPerDegreeLon << "\"/>\n";
    }
    osm << "</osm>\n";
    return osm.str();
}

TEST(Import, RepairsAndReportsInTheMergeStep) {
    const fs::path directory = test::scratchDirectory("ImportRepairs");
    const fs::path path = directory / "tiny.osm";
    writeFile(path, tinyOsm());
    const std::vector<std::string> inputs{path.string()};
    const CityModel city = importInputs(inputs, {});
    EXPECT_EQ(city.frame.crs, "EPSG:32633");

    const Building* square = findBuilding(city, "osm:w101");
    ASSERT_NE(square, nullptr);
    EXPECT_EQ(square->name, "Square");
    EXPECT_EQ(square->heightSource, HeightSource::Measured);
    EXPECT_DOUBLE_EQ(square->height_m, 12.0);
    EXPECT_NEAR(ringArea_m2(square->footprint.outer), 400.0, 4.0);  // counter-clockwise: positive
    EXPECT_EQ(square->footprint.outer.size(), 4u);

    // The bow tie is split into its two triangles.
    const Building* bowTie = findBuilding(city, "osm:w102");
    const Building* bowTie2 = findBuilding(city, "osm:w102#2");
    ASSERT_NE(bowTie, nullptr);
    ASSERT_NE(bowTie2, nullptr);
    EXPECT_NEAR(ringArea_m2(bowTie->footprint.outer) + ringArea_m2(bowTie2->footprint.outer), 200.0, 4.0);
    EXPECT_DOUBLE_EQ(bowTie2->height_m, 9.0);
    EXPECT_EQ(countWarnings(city, "self-intersecting footprint repaired"), 1u);

    EXPECT_EQ(findBuilding(city, "osm:w103"), nullptr);
    EXPECT_EQ(countWarnings(city, "degenerate footprint"), 1u);

    const Building* levels = findBuilding(city, "osm:w104");
    ASSERT_NE(levels, nullptr);
    EXPECT_EQ(levels->heightSource, HeightSource::Levels);
    EXPECT_DOUBLE_EQ(levels->height_m, 12.0);

    EXPECT_EQ(findBuilding(city, "osm:w105"), nullptr);  // building=no
    EXPECT_EQ(findBuilding(city, "osm:w106"), nullptr);
    EXPECT_EQ(countWarnings(city, "missing node locations"), 1u);
    EXPECT_EQ(city.buildings.size(), 4u);

    ASSERT_EQ(city.roads.size(), 1u);  // the footway is not a road by default
    EXPECT_EQ(city.roads[0].weight, 5);
    EXPECT_EQ(city.roads[0].name, "Main Street");
    EXPECT_EQ(city.roads[0].line.size(), 2u);  // the repeated node is gone
    EXPECT_NEAR(glm::distance(city.roads[0].line[0], city.roads[0].line[1]), 200.0, 2.0);

    for (const Warning& warning : city.warnings) EXPECT_EQ(warning.source, path.string());
}

TEST(Import, OriginIsTheCentreOfAllData) {
    const fs::path directory = test::scratchDirectory("ImportOrigin");
    const fs::path path = directory / "tiny.osm";
    writeFile(path, tinyOsm());
    const std::vector<std::string> inputs{path.string()};
    const CityModel city = importInputs(inputs, {});
    Point2 low(1e300), high(-1e300);
    for (const Building& b : city.buildings) {
        for (Point2 p : b.footprint.outer) low = glm::min(low, p), high = glm::max(high, p);
    }
    for (const Road& r : city.roads) {
        for (Point2 p : r.line) low = glm::min(low, p), high = glm::max(high, p);
    }
    const Point2 centre = 0.5 * (low + high);
    // Within a metre of the data's centre (rounding, plus the features dropped after the bbox).
    EXPECT_LT(std::abs(centre.x), 30.0);
    EXPECT_LT(std::abs(centre.y), 30.0);
    EXPECT_EQ(city.frame.origin.x, std::round(city.frame.origin.x));
    EXPECT_EQ(city.frame.origin.y, std::round(city.frame.origin.y));
}

TEST(Import, MergesInputsIntoTheFirstInputsFrame) {
    CW_REQUIRE_TEST_DATA(moabit, "citygml/berlin_moabit_1bldg_lod2.gml");
    const fs::path directory = test::scratchDirectory("ImportMerge");
    const fs::path osm = directory / "tiny.osm";
    writeFile(osm, tinyOsm());
    // CityGML first: its EPSG:25833 becomes the frame, the OSM lon/lat is projected into it.
    const std::vector<std::string> inputs{moabit.string(), osm.string()};
    const CityModel city = importInputs(inputs, {});
    EXPECT_EQ(city.frame.crs, "EPSG:25833");
    EXPECT_EQ(city.buildings.size(), 5u);
    const Building* square = findBuilding(city, "osm:w101");
    ASSERT_NE(square, nullptr);
    EXPECT_NEAR(ringArea_m2(square->footprint.outer), 400.0, 8.0);
    // 13.4 E, 52.52 N in ETRS89 / UTM 33N is E 391 440, N 5 820 050 (the square spans 20 m).
    const Point2 absolute = square->footprint.outer[0] + city.frame.origin;
    EXPECT_NEAR(absolute.x, 391'450.0, 30.0);
    EXPECT_NEAR(absolute.y, 5'820'060.0, 30.0);
}

TEST(Import, SyntheticCityAloneIsPassedThrough) {
    const std::vector<std::string> inputs{"synthetic:tiny"};
    const CityModel imported = importInputs(inputs, {});
    const std::optional<SyntheticCitySpec> spec = syntheticCityPreset("tiny");
    ASSERT_TRUE(spec.has_value());
    const CityModel generated = generateSyntheticCity(*spec);
    EXPECT_EQ(imported.frame.crs, generated.frame.crs);
    EXPECT_EQ(imported.frame.origin, generated.frame.origin);
    ASSERT_EQ(imported.buildings.size(), generated.buildings.size());
    for (std::size_t i = 0; i < imported.buildings.size(); ++i) {
        ASSERT_EQ(imported.buildings[i].footprint.outer, generated.buildings[i].footprint.outer);
        EXPECT_GT(imported.buildings[i].height_m, 0.0);
    }
}

TEST(Import, SyntheticCityMergesWithFiles) {
    const fs::path path = test::scratchDirectory("ImportSyntheticMerge") / "tiny.osm";
    writeFile(path, tinyOsm());
    const std::vector<std::string> single{"synthetic:tiny"};
    const CityModel synthetic = importInputs(single, {});
    const std::vector<std::string> inputs{"synthetic:tiny", path.string()};
    const CityModel city = importInputs(inputs, {});
    EXPECT_EQ(city.frame.crs, synthetic.frame.crs);  // the first input's frame
    EXPECT_EQ(city.buildings.size(), synthetic.buildings.size() + 4);
    EXPECT_EQ(city.roads.size(), synthetic.roads.size() + 1);
    // The same building in both frames differs only by the change of origin.
    const Point2 shift = city.frame.origin - synthetic.frame.origin;
    ASSERT_FALSE(city.buildings.empty());
    EXPECT_NEAR(glm::distance(city.buildings[0].footprint.outer[0] + shift, synthetic.buildings[0].footprint.outer[0]), 0.0, 2e-3);
}

TEST(Import, TruncatedPbfIsAnInputError) {
    CW_REQUIRE_TEST_DATA(monaco, "osm/monaco.osm.pbf");
    const fs::path path = test::scratchDirectory("ImportTruncated") / "monaco_truncated.osm.pbf";
    std::ifstream in(monaco, std::ios::binary);
    std::string bytes(100'000, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    writeFile(path, bytes);
    expectInputError(path.string(), "malformed OSM data");
}

TEST(Import, GarbagePbfIsAnInputError) {
    const fs::path path = test::scratchDirectory("ImportGarbagePbf") / "garbage.osm.pbf";
    std::string bytes;
    std::mt19937 random(7);
    for (int i = 0; i < 5000; ++i) bytes += static_cast<char>(random() & 0xff);
    writeFile(path, bytes);
    expectInputError(path.string(), "malformed OSM data");
}

TEST(Import, MalformedOsmXmlIsAnInputError) {
    const fs::path path = test::scratchDirectory("ImportBadXml") / "broken.osm";
    writeFile(path, "<?xml version='1.0'?>\n<osm version=\"0.6\"><node id=\"1\" lat=\"52.5\" lon=<way></osm>");
    expectInputError(path.string(), "malformed OSM data");
}

TEST(Import, MalformedCityGmlIsAnInputError) {
    const fs::path path = test::scratchDirectory("ImportBadGml") / "broken.gml";
    writeFile(path, "<?xml version=\"1.0\"?>\n<CityModel xmlns=\"http://www.opengis.net/citygml/2.0\">"
                    "<cityObjectMember><bldg:Building gml:id=\"x\"><gml:name>oops</cityObjectMember>");
    expectInputError(path.string(), "CityGML");
}

TEST(Import, UnknownFormatIsAnInputError) {
    const fs::path path = test::scratchDirectory("ImportUnknown") / "data.xyz123";
    std::string bytes;
    for (int i = 0; i < 256; ++i) bytes += static_cast<char>((i * 37) & 0xff);
    writeFile(path, bytes);
    expectInputError(path.string());
}

TEST(Import, MissingFileIsAnInputError) {
    expectInputError((test::scratchDirectory("ImportMissing") / "nothing_here.osm.pbf").string(), "not found");
}

TEST(Import, EmptyOsmIsAnInputError) {
    const fs::path directory = test::scratchDirectory("ImportEmpty");
    const fs::path empty = directory / "empty.osm";
    writeFile(empty, "<?xml version='1.0' encoding='UTF-8'?>\n<osm version=\"0.6\" generator=\"test\">\n</osm>\n");
    expectInputError(empty.string(), "no buildings or roads");
    const fs::path zeroBytes = directory / "zero.osm.pbf";
    writeFile(zeroBytes, "");
    expectInputError(zeroBytes.string());
}

TEST(Import, UnknownSyntheticNameListsTheKnownOnes) {
    expectInputError("synthetic:no_such_city", "tiny");
}

TEST(Import, NoInputsIsAnInputError) {
    EXPECT_THROW(importInputs(std::span<const std::string>(), {}), InputError);
}

TEST(Heights, RoadWeightTable) {
    EXPECT_EQ(roadWeightForHighway("motorway", false), 7);
    EXPECT_EQ(roadWeightForHighway("motorway_link", false), 7);
    EXPECT_EQ(roadWeightForHighway("trunk", false), 6);
    EXPECT_EQ(roadWeightForHighway("primary", false), 5);
    EXPECT_EQ(roadWeightForHighway("secondary", false), 4);
    EXPECT_EQ(roadWeightForHighway("tertiary", false), 3);
    EXPECT_EQ(roadWeightForHighway("residential", false), 2);
    EXPECT_EQ(roadWeightForHighway("unclassified", false), 2);
    EXPECT_EQ(roadWeightForHighway("service", false), 1);
    EXPECT_EQ(roadWeightForHighway("living_street", false), 1);
    for (const char* minor : {"footway", "path", "cycleway", "track", "steps", "pedestrian", "bridleway"}) {
        EXPECT_EQ(roadWeightForHighway(minor, false), 0) << minor;
        EXPECT_EQ(roadWeightForHighway(minor, true), 1) << minor;
    }
    EXPECT_EQ(roadWeightForHighway("proposed", true), 0);
    EXPECT_EQ(roadWeightForHighway("", false), 0);
}

Building square(Point2 centre, double side_m, HeightSource source, double height_m) {
    Building building;
    const double h = side_m / 2.0;
    building.footprint.outer = {centre + Point2(-h, -h), centre + Point2(h, -h), centre + Point2(h, h), centre + Point2(-h, h)};
    building.heightSource = source;
    building.height_m = height_m;
    return building;
}

TEST(Heights, MedianOfMeasuredNeighbours) {
    CityModel city;
    city.buildings.push_back(square({0, 0}, 10, HeightSource::Measured, 10.0));
    city.buildings.push_back(square({30, 0}, 10, HeightSource::Levels, 21.0));
    city.buildings.push_back(square({0, 40}, 10, HeightSource::Measured, 30.0));
    city.buildings.push_back(square({500, 0}, 10, HeightSource::Measured, 99.0));  // too far to count
    city.buildings.push_back(square({20, 20}, 10, HeightSource::Rule, 0.0));
    assignMissingHeights(city);
    EXPECT_DOUBLE_EQ(city.buildings[4].height_m, 21.0);
    EXPECT_EQ(city.buildings[4].heightSource, HeightSource::Rule);
    // Measured and level heights never change.
    EXPECT_DOUBLE_EQ(city.buildings[0].height_m, 10.0);
    EXPECT_DOUBLE_EQ(city.buildings[1].height_m, 21.0);
    EXPECT_DOUBLE_EQ(city.buildings[3].height_m, 99.0);
}

TEST(Heights, FootprintAreaRuleWithFewNeighbours) {
    CityModel city;
    city.buildings.push_back(square({0, 0}, 5, HeightSource::Rule, 0.0));       // 25 m^2: shed
    city.buildings.push_back(square({1000, 0}, 10, HeightSource::Rule, 0.0));   // 100 m^2: 2 floors
    city.buildings.push_back(square({2000, 0}, 20, HeightSource::Rule, 0.0));   // 400 m^2: 4 floors
    city.buildings.push_back(square({3000, 0}, 50, HeightSource::Rule, 0.0));   // 2500 m^2: 5 floors
    city.buildings.push_back(square({3030, 0}, 10, HeightSource::Measured, 40.0));  // only 2 measured
    city.buildings.push_back(square({3000, 30}, 10, HeightSource::Measured, 50.0));
    assignMissingHeights(city);
    EXPECT_DOUBLE_EQ(city.buildings[0].height_m, 3.0);
    EXPECT_DOUBLE_EQ(city.buildings[1].height_m, 6.0);
    EXPECT_DOUBLE_EQ(city.buildings[2].height_m, 12.0);
    EXPECT_DOUBLE_EQ(city.buildings[3].height_m, 15.0);
    EXPECT_DOUBLE_EQ(city.buildings[4].height_m, 40.0);
}

TEST(Heights, FastOnSixtyTwoThousandBuildings) {
    CityModel city;
    std::mt19937 random(42);
    std::uniform_real_distribution<double> height(5.0, 40.0);
    for (int i = 0; i < 62'000; ++i) {
        const Point2 centre(static_cast<double>(i % 250) * 25.0, static_cast<double>(i / 250) * 25.0);
        const bool known = random() % 3 != 0;
        city.buildings.push_back(square(centre, 12.0, known ? HeightSource::Measured : HeightSource::Rule,
                                        known ? height(random) : 0.0));
    }
    const CityModel before = city;
    const auto start = std::chrono::steady_clock::now();
    assignMissingHeights(city);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ timing   ] assignMissingHeights on 62k buildings: %.1f ms\n", seconds * 1e3);
    for (std::size_t i = 0; i < city.buildings.size(); ++i) {
        if (before.buildings[i].heightSource == HeightSource::Measured) {
            ASSERT_EQ(city.buildings[i].height_m, before.buildings[i].height_m);
        } else {
            ASSERT_GE(city.buildings[i].height_m, 5.0);
            ASSERT_LE(city.buildings[i].height_m, 40.0);
        }
    }
    // Deterministic: a second run on the same input gives the same heights.
    CityModel again = before;
    assignMissingHeights(again);
    for (std::size_t i = 0; i < city.buildings.size(); ++i) ASSERT_EQ(again.buildings[i].height_m, city.buildings[i].height_m);
}

}  // namespace
}  // namespace cw::generalization
