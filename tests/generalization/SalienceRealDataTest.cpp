// The salience model on the shared real extracts (issue 13): known landmarks become dynamic
// landmarks, the hierarchy keeps its reduction per level, measured CityGML behaves as the paper's
// height test, and --salience height is the behaviour before the model.

#include <cw/generalization/generalize.h>
#include <cw/generalization/import.h>
#include <cw/generalization/salience.h>

#include "TestData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace cw::generalization {
namespace {

struct Outcome {
    CityModel city;
    std::vector<BuildingSalience> salience;
    GeneralizedCity generalized;
};

Outcome generalizeWith(const std::vector<std::string>& inputs, const SalienceWeights& weights) {
    ImportOptions import;
    import.keptTags = weights.tagKeys();
    Outcome outcome;
    outcome.city = importInputs(inputs, import);
    outcome.salience = computeSalience(outcome.city, weights);
    GeneralizationOptions options;
    options.salience = scoresOf(outcome.salience);
    options.localMargin = weights.localMargin_m;
    outcome.generalized = generalize(outcome.city, options);
    return outcome;
}

std::set<std::string> dynamicNames(const Outcome& outcome) {
    std::set<std::string> names;
    for (const DynamicLandmark& landmark : outcome.generalized.dynamicLandmarks)
        names.insert(outcome.city.buildings[landmark.building].name);
    return names;
}

TEST(SalienceRealData, MonacosKnownLandmarksAreDynamicLandmarks) {
    CW_REQUIRE_TEST_DATA(monaco, "osm/monaco.osm.pbf");
    const Outcome outcome = generalizeWith({monaco.string()}, defaultSalienceWeights());
    const std::set<std::string> names = dynamicNames(outcome);
    int known = 0;
    for (const char* name : {"Palais Princier de Monaco", "Musée Océanographique", "Casino de Monte Carlo",
                             "Chapelle Sainte-Dévote", "Trophée d'Auguste"})
        known += names.count(name) ? 1 : 0;
    std::string listed;
    for (const std::string& name : names) listed += " [" + name + "]";
    EXPECT_GE(known, 3) << "dynamic landmarks:" << listed;
}

TEST(SalienceRealData, HeightCriterionIsTheBehaviourBeforeTheModel) {
    CW_REQUIRE_TEST_DATA(monaco, "osm/monaco.osm.pbf");
    const Outcome outcome = generalizeWith({monaco.string()}, heightSalienceWeights());
    // The paper's criterion without the model (options.salience empty) decides exactly the same.
    const GeneralizedCity paper = generalize(outcome.city, GeneralizationOptions{});
    EXPECT_EQ(outcome.generalized.hierarchy.levels, paper.hierarchy.levels);
    // And what this extract gave before the model existed: heights from the rule, ties at its cap.
    std::vector<std::size_t> sizes;
    for (const auto& level : outcome.generalized.hierarchy.levels) sizes.push_back(level.size());
    EXPECT_EQ(sizes, (std::vector<std::size_t>{1195, 390, 138, 48, 19, 6, 2, 1}));
    const std::set<std::string> names = dynamicNames(outcome);
    for (const char* name : {"Monte Carlo Sporting Club and Casino", "Trophée d'Auguste", "Yacht Club de Monaco", "La Roccabella"})
        EXPECT_TRUE(names.count(name)) << name;
    for (const DynamicLandmark& landmark : outcome.generalized.dynamicLandmarks) EXPECT_EQ(landmark.height_m, 15.0);
}

class SalienceOnExtract : public ::testing::TestWithParam<const char*> {};

TEST_P(SalienceOnExtract, NamedKnownLandmarksAndTheHierarchysReduction) {
    CW_REQUIRE_TEST_DATA(extract, std::string("osm/") + GetParam() + ".osm.pbf");
    const SalienceWeights weights = defaultSalienceWeights();
    const Outcome outcome = generalizeWith({extract.string()}, weights);
    const auto& dynamic = outcome.generalized.dynamicLandmarks;
    ASSERT_FALSE(dynamic.empty());

    std::size_t semanticBuildings = 0;  // in the data: buildings with a semantic reason and a name
    for (std::size_t b = 0; b < outcome.city.buildings.size(); ++b)
        if (!outcome.city.buildings[b].name.empty() && hasSemanticReason(outcome.salience[b], weights)) ++semanticBuildings;
    std::size_t namedAndKnown = 0;
    std::string listed;
    for (const DynamicLandmark& landmark : dynamic) {
        const Building& building = outcome.city.buildings[landmark.building];
        const bool known = !building.name.empty() && hasSemanticReason(outcome.salience[landmark.building], weights);
        namedAndKnown += known ? 1 : 0;
        listed += " [" + building.name + "]";
    }
    // Most of them where the data has enough such buildings to fill the top of the hierarchy;
    // at least one where it has a few (a residential district's churches next to its towers).
    if (semanticBuildings >= 2 * dynamic.size()) {
        EXPECT_GT(2 * namedAndKnown, dynamic.size()) << semanticBuildings << " named known buildings; dynamic:" << listed;
    } else if (semanticBuildings > 0) {
        EXPECT_GE(namedAndKnown, 1u) << listed;
    }

    // Seed 000 §4.3: each level about a third of the one below. A vote among a handful is decided by
    // who neighbours the most salient (five that all neighbour one leave one): per level where the
    // level below has ten or more, and on average (geometrically) over all levels.
    const auto& spread = outcome.generalized.hierarchySpread;
    ASSERT_GE(spread.size(), 2u);
    for (std::size_t level = 1; level < spread.size(); ++level) {
        if (spread[level - 1].landmarks < 10) continue;
        EXPECT_GE(spread[level].reduction, 2.0) << "level " << level;
        EXPECT_LE(spread[level].reduction, 4.5) << "level " << level;
    }
    const double mean = std::pow(double(spread.front().landmarks) / spread.back().landmarks, 1.0 / (spread.size() - 1));
    EXPECT_GE(mean, 2.0);
    EXPECT_LE(mean, 4.5);
}

INSTANTIATE_TEST_SUITE_P(SharedOsm, SalienceOnExtract,
                         ::testing::Values("monaco", "helsinki_centre", "london_city", "munich_centre", "nyc_west_village"));

TEST(SalienceRealData, MeasuredCityGmlSelectsAsThePapersHeightTest) {
    for (const char* tile : {"citygml/berlin_lod2_3900_5820.gml", "citygml/berlin_lod2_3910_5820.gml"}) {
        CW_REQUIRE_TEST_DATA(path, tile);
        const Outcome model = generalizeWith({path.string()}, defaultSalienceWeights());
        const Outcome height = generalizeWith({path.string()}, heightSalienceWeights());
        for (const Building& building : model.city.buildings) EXPECT_EQ(building.heightSource, HeightSource::CityGml);
        EXPECT_EQ(model.generalized.hierarchy.levels, height.generalized.hierarchy.levels) << tile;
        EXPECT_FALSE(model.generalized.hierarchy.levels.empty()) << tile;
    }
}

}  // namespace
}  // namespace cw::generalization
