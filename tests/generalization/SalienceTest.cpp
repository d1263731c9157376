// The salience model on hand-made cities: every part (visual, tags, structural) on its own, the
// weights file, and the score as the criterion of the local landmark test and the hierarchy vote.

#include <cw/generalization/generalize.h>
#include <cw/generalization/import.h>
#include <cw/generalization/salience.h>

#include "TestData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;

Building square(double x, double y, double height_m, double size_m = 10.0, HeightSource source = HeightSource::Measured) {
    Building building;
    char id[64];  // snprintf: GCC 12 warns falsely on short string concatenations (its bug 105651)
    std::snprintf(id, sizeof id, "b%.0f_%.0f", x, y);
    building.sourceId = id;
    building.footprint.outer = {{x, y}, {x + size_m, y}, {x + size_m, y + size_m}, {x, y + size_m}};
    building.height_m = height_m;
    building.heightSource = source;
    return building;
}

Road road(std::vector<Point2> line, int weight) {
    Road r;
    r.line = std::move(line);
    r.weight = weight;
    return r;
}

double score(const CityModel& city, std::size_t building, const SalienceWeights& weights = defaultSalienceWeights()) {
    return computeSalience(city, weights).at(building).score;
}

std::vector<std::string> reasons(const CityModel& city, std::size_t building,
                                 const SalienceWeights& weights = defaultSalienceWeights()) {
    return reasonsOf(computeSalience(city, weights).at(building), city.buildings.at(building), weights, 8);
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
    return std::find(list.begin(), list.end(), item) != list.end();
}

TEST(Salience, MeasuredHeightIsTheScoreWithoutTagsOrStreets) {
    CityModel city;
    city.buildings = {square(0, 0, 12.0), square(50, 0, 75.0, 30.0)};
    EXPECT_DOUBLE_EQ(score(city, 0), 12.0);
    EXPECT_DOUBLE_EQ(score(city, 1), 75.0) << "a measured height needs no size: the paper's test";
    EXPECT_EQ(reasons(city, 1), std::vector<std::string>{"height 75 m"});
}

TEST(Salience, HeightCriterionIsTheHeightWhateverTheTags) {
    CityModel city;
    city.buildings = {square(0, 0, 15.0, 40.0, HeightSource::Rule)};
    city.buildings[0].tags = {{"wikidata", "Q1"}, {"building", "cathedral"}};
    city.buildings[0].name = "Dom";
    EXPECT_DOUBLE_EQ(score(city, 0, heightSalienceWeights()), 15.0);
    EXPECT_TRUE(heightSalienceWeights().tagKeys().empty()) << "nothing to keep on import";
}

TEST(Salience, RuleHeightTiesAreBrokenByFootprint) {
    // The rule caps heights at a whole number of floors: equal heights, different footprints.
    CityModel city;
    city.buildings = {square(0, 0, 15.0, 20.0, HeightSource::Rule), square(100, 0, 15.0, 60.0, HeightSource::Rule)};
    const double small = score(city, 0), large = score(city, 1);
    EXPECT_LT(small, large);
    // 0.2 x 15 + 0.8 x sqrt(15 x cbrt(3600 x 15)) for the large one.
    EXPECT_NEAR(large, 0.2 * 15.0 + 0.8 * std::sqrt(15.0 * std::cbrt(3600.0 * 15.0)), 1e-4);
    EXPECT_TRUE(contains(reasons(city, 1), "footprint 3600 m2"));
    EXPECT_TRUE(contains(reasons(city, 1), "height 15 m (rule)"));
}

TEST(Salience, LevelsAreTrustedLessThanMeasurements) {
    CityModel city;
    city.buildings = {square(0, 0, 30.0, 20.0, HeightSource::Measured), square(100, 0, 30.0, 20.0, HeightSource::Levels)};
    EXPECT_DOUBLE_EQ(score(city, 0), 30.0);
    EXPECT_NE(score(city, 1), 30.0);
    EXPECT_EQ(reasons(city, 1).front(), "height 30 m (levels)");
}

TEST(Salience, TagsOfOneGroupCountOnceAndGroupsAdd) {
    CityModel city;
    city.buildings = {square(0, 0, 20.0)};
    city.buildings[0].tags = {{"wikipedia", "en:Dom"}, {"wikidata", "Q1"}, {"amenity", "place_of_worship"},
                              {"building", "cathedral"}, {"historic", "church"}, {"heritage", "2"}};
    city.buildings[0].name = "Dom";
    // height 20 + known 40 (wikidata = wikipedia) + cathedral 35 (not + place_of_worship 15)
    // + historic 20 (not + heritage 15) + name 3.
    EXPECT_DOUBLE_EQ(score(city, 0), 20.0 + 40.0 + 35.0 + 20.0 + 3.0);
    const std::vector<std::string> why = reasons(city, 0);
    ASSERT_GE(why.size(), 4u);
    EXPECT_EQ(why[0], "wikipedia") << "of equal weights, the building's first tag";
    EXPECT_EQ(why[1], "cathedral");
    EXPECT_TRUE(contains(why, "historic=church"));
    EXPECT_TRUE(contains(why, "name"));
    EXPECT_FALSE(contains(why, "place_of_worship"));
    EXPECT_TRUE(hasSemanticReason(computeSalience(city, defaultSalienceWeights())[0], defaultSalienceWeights()));
}

TEST(Salience, ANameOrADomeIsNoSemanticReason) {
    CityModel city;
    city.buildings = {square(0, 0, 20.0)};
    city.buildings[0].name = "Villa";
    city.buildings[0].tags = {{"roof:shape", "dome"}};
    const auto weights = defaultSalienceWeights();
    const BuildingSalience salience = computeSalience(city, weights)[0];
    EXPECT_DOUBLE_EQ(salience.score, 20.0 + 10.0 + 3.0);
    EXPECT_FALSE(hasSemanticReason(salience, weights));
}

TEST(Salience, CityGmlFunctionCodesAndDetailedModels) {
    CityModel city;
    city.buildings = {square(0, 0, 30.0, 10.0, HeightSource::CityGml)};
    city.buildings[0].tags = {{"function", "3041"}};
    city.buildings[0].detailedModel = true;
    EXPECT_DOUBLE_EQ(score(city, 0), 30.0 + 20.0 + 10.0);
    const std::vector<std::string> why = reasons(city, 0);
    EXPECT_TRUE(contains(why, "church"));
    EXPECT_TRUE(contains(why, "detailed model"));
}

TEST(Salience, StreetEndingAtABuildingIsAVista) {
    // A 600 m straight street (two ways sharing a node, slightly bent) ends 8 m before a building's
    // front; a second building stands beside the axis and sees nothing.
    CityModel city;
    city.buildings = {square(-10, 608, 12.0, 20.0), square(40, 560, 12.0, 20.0)};
    city.roads = {road({{0, 0}, {0.5, 300}}, 3), road({{0.5, 300}, {0, 600}}, 3)};
    const std::vector<BuildingSalience> salience = computeSalience(city, defaultSalienceWeights());
    EXPECT_NEAR(salience[0].score, 12.0 * (1.0 + 0.2 * 0.6), 1e-4) << "a fifth more at 1000 m and beyond";
    EXPECT_DOUBLE_EQ(salience[1].score, 12.0);
    EXPECT_TRUE(contains(reasons(city, 0), "vista 600 m"));
}

TEST(Salience, ShortOrMinorStreetsAndBentOnesAreNoVista) {
    CityModel city;
    city.buildings = {square(-10, 158, 12.0, 20.0), square(990, 608, 12.0, 20.0), square(1990, 608, 12.0, 20.0)};
    city.roads = {road({{0, 0}, {0, 150}}, 3),                      // too short
                  road({{1000, 0}, {1000, 600}}, 1),                // a service way
                  road({{2000, 0}, {2050, 150}, {2000, 300}, {2050, 450}, {2000, 600}}, 3)};  // zigzag
    for (std::size_t b = 0; b < city.buildings.size(); ++b) EXPECT_DOUBLE_EQ(score(city, b), 12.0) << b;
}

TEST(Salience, MajorJunctionsAndSquares) {
    CityModel city;
    // Two primary roads crossing at (0, 0); the corner building is 12 m away, the far one 80 m.
    city.buildings = {square(12, 12, 10.0), square(80, 80, 10.0), square(500, 500, 10.0), square(500, 0, 10.0)};
    city.roads = {road({{-300, 0}, {0, 0}, {300, 0}}, 5), road({{0, -300}, {0, 0}, {0, 300}}, 5),
                  road({{400, -300}, {400, 300}}, 2), road({{300, 0}, {400, 0}}, 2)};  // minor: no junction
    Square plaza;
    plaza.area.outer = {{480, 470}, {530, 470}, {530, 495}, {480, 495}};  // 5 m in front of building 2
    city.squares.push_back(plaza);
    const std::vector<BuildingSalience> salience = computeSalience(city, defaultSalienceWeights());
    EXPECT_NEAR(salience[0].score, 11.0, 1e-5) << "a tenth more";
    EXPECT_DOUBLE_EQ(salience[1].score, 10.0);
    EXPECT_NEAR(salience[2].score, 11.0, 1e-5);
    EXPECT_DOUBLE_EQ(salience[3].score, 10.0);
    EXPECT_TRUE(contains(reasons(city, 0), "at a major junction"));
    EXPECT_TRUE(contains(reasons(city, 2), "on a square"));
}

TEST(Salience, TheScoreDecidesTheLocalLandmarksAndTheVote) {
    // Ten houses of 10 m in one cell; the 14 m one is no outlier by height, but a church.
    CityModel city;
    for (int i = 0; i < 10; ++i) city.buildings.push_back(square(15.0 * i, 0, i == 3 ? 14.0 : 10.0));
    city.buildings[3].tags = {{"building", "church"}, {"wikidata", "Q9"}};
    const GeneralizedCity byHeight = generalize(city, {});
    GeneralizationOptions options;
    options.salience = scoresOf(computeSalience(city, defaultSalienceWeights()));
    const GeneralizedCity bySalience = generalize(city, options);
    ASSERT_FALSE(byHeight.loas.empty());
    ASSERT_FALSE(bySalience.loas.empty());
    EXPECT_EQ(byHeight.loas[0].landmarks, std::vector<std::uint32_t>{3}) << "14 > 10.4 + 2 x 1.2";
    EXPECT_EQ(bySalience.loas[0].landmarks, std::vector<std::uint32_t>{3});
    ASSERT_EQ(bySalience.dynamicLandmarks.size(), 1u);
    EXPECT_EQ(bySalience.dynamicLandmarks[0].building, 3u);

    // A margin keeps a building out that only a little more than equal neighbours.
    options.localMargin = 5.0;
    city.buildings[3].tags.clear();
    city.buildings[3].name = "Haus";
    city.buildings[3].height_m = 12.0;  // 12 + 3 m against a mean of 10.5 m: above 2 sigma (3 m), not 5 m
    options.salience = scoresOf(computeSalience(city, defaultSalienceWeights()));
    EXPECT_TRUE(generalize(city, options).loas[0].landmarks.empty());
    options.localMargin = 0.0;
    EXPECT_EQ(generalize(city, options).loas[0].landmarks, std::vector<std::uint32_t>{3});
    city.buildings[3].tags = {{"building", "church"}, {"wikidata", "Q9"}};

    // With the church 10 m like its neighbours, only the score finds it.
    city.buildings[3].height_m = 10.0;
    EXPECT_TRUE(generalize(city, {}).loas[0].landmarks.empty());
    options.salience = scoresOf(computeSalience(city, defaultSalienceWeights()));
    EXPECT_EQ(generalize(city, options).loas[0].landmarks, std::vector<std::uint32_t>{3});

    options.salience.pop_back();
    EXPECT_THROW(generalize(city, options), Error) << "one score per building";
}

TEST(Salience, HierarchySpreadIsMeasuredPerLevel) {
    CityModel city;
    for (int i = 0; i < 9; ++i) city.buildings.push_back(square(100.0 * (i % 3), 100.0 * (i / 3), 10.0 + i));
    GeneralizationOptions options;
    options.k = -10.0;  // every building is a local landmark
    const GeneralizedCity result = generalize(city, options);
    ASSERT_EQ(result.hierarchySpread.size(), result.hierarchy.levels.size());
    ASSERT_GE(result.hierarchySpread.size(), 2u);
    EXPECT_EQ(result.hierarchySpread[0].landmarks, 9u);
    EXPECT_EQ(result.hierarchySpread[0].reduction, 0.0);
    // A 3 x 3 lattice 100 m apart in a hull of 200 x 200 m: 100 / (0.5 sqrt(40000 / 9)) = 3.
    EXPECT_NEAR(result.hierarchySpread[0].clarkEvans, 3.0, 1e-9);
    EXPECT_DOUBLE_EQ(result.hierarchySpread[1].reduction, 9.0 / result.hierarchySpread[1].landmarks);
}

fs::path writeWeights(const std::string& name, const std::string& text) {
    const fs::path file = test::scratchDirectory("SalienceWeights") / name;
    std::ofstream(file) << text;
    return file;
}

TEST(SalienceWeights, FileOverridesWhatItNames) {
    const fs::path file = writeWeights("weights.json", R"({
        "visual": {"height": 2, "detailed_model": 0},
        "tags": [{"tag": "amenity=pub", "weight": 50, "reason": "pub"}, {"tag": "wikidata", "weight": 5}],
        "structural": {"vista": 0, "major_road_weight": 5}
    })");
    const SalienceWeights weights = loadSalienceWeights(file);
    EXPECT_EQ(weights.source, file.string());
    EXPECT_DOUBLE_EQ(weights.height, 2.0);
    EXPECT_DOUBLE_EQ(weights.size, 1.0) << "left out: the default";
    EXPECT_EQ(weights.majorRoadWeight, 5);
    ASSERT_EQ(weights.tags.size(), 2u) << "a tags list replaces the default list";
    EXPECT_EQ(weights.tags[0].key, "amenity");
    EXPECT_EQ(weights.tags[0].value, "pub");
    EXPECT_EQ(weights.tags[1].value, "*");
    EXPECT_EQ(weights.tags[1].group, "wikidata");
    EXPECT_EQ(weights.tagKeys(), (std::vector<std::string>{"amenity", "wikidata"}));

    CityModel city;
    city.buildings = {square(0, 0, 10.0)};
    city.buildings[0].tags = {{"amenity", "pub"}};
    EXPECT_DOUBLE_EQ(score(city, 0, weights), 2.0 * 10.0 + 50.0);
    EXPECT_EQ(reasons(city, 0, weights).front(), "pub");
}

TEST(SalienceWeights, MalformedFilesAreOneLineErrors) {
    const std::pair<const char*, const char*> cases[] = {
        {"{", "malformed JSON"},
        {"[]", "must be a JSON object"},
        {R"({"colour": {}})", "unknown key \"colour\""},
        {R"({"visual": {"height": -1}})", "visual.height must be a finite number >= 0"},
        {R"({"visual": {"heigth": 1}})", "visual: unknown key \"heigth\""},
        {R"({"tags": [{"weight": 3}]})", "tags[0]: missing \"tag\""},
        {R"({"tags": [{"tag": "=x", "weight": 3}]})", "tags[0].tag must be"},
        {R"({"tags": [{"tag": "a", "weight": "3"}]})", "tags[0].weight must be a number"},
        {R"({"structural": {"major_road_weight": 2.5}})", "major_road_weight must be a whole number"},
    };
    for (const auto& [text, expected] : cases) {
        const fs::path file = writeWeights("bad.json", text);
        try {
            loadSalienceWeights(file);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const InputError& error) {
            const std::string message = error.what();
            EXPECT_NE(message.find(file.string()), std::string::npos) << message;
            EXPECT_NE(message.find(expected), std::string::npos) << message;
            EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        }
    }
    EXPECT_THROW(salienceWeightsFor("/no/such/weights.json"), InputError);
    EXPECT_EQ(salienceWeightsFor("height").criterion, SalienceWeights::Criterion::Height);
    EXPECT_EQ(salienceWeightsFor("default").tags.size(), defaultSalienceWeights().tags.size());
}

}  // namespace
}  // namespace cw::generalization
