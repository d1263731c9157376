#include <cw/generalization/generalize.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cw::generalization {
namespace {

Building box(double x, double y, double height_m, double size_m = 8.0) {
    Building building;
    // Formatted into a buffer: GCC 12 warns falsely (-Wrestrict, its bug 105651) on short string
    // assignments and concatenations inlined here.
    char id[64];
    std::snprintf(id, sizeof id, "b%.1f_%.1f", x, y);
    building.sourceId = id;
    building.footprint.outer = {{x, y}, {x + size_m, y}, {x + size_m, y + size_m}, {x, y + size_m}};
    building.height_m = height_m;
    return building;
}

// One row of buildings with the given heights, 12 m apart, no roads: one cell.
CityModel row(const std::vector<double>& heights) {
    CityModel city;
    for (std::size_t i = 0; i < heights.size(); ++i) city.buildings.push_back(box(12.0 * i, 0.0, heights[i]));
    return city;
}

std::vector<std::uint32_t> landmarksOf(const CityModel& city, double k) {
    GeneralizationOptions options;
    options.k = k;
    const GeneralizedCity result = generalize(city, options);
    EXPECT_FALSE(result.loas.empty());
    return result.loas.empty() ? std::vector<std::uint32_t>{} : result.loas[0].landmarks;
}

TEST(Landmark, CellStatisticsArePopulationMeanAndVariance) {
    // Nine at 10 m and one at 40 m: mean 13 m, variance (9 * 3^2 + 27^2) / 10 = 81 m^2.
    const CityModel city = row({10, 10, 10, 10, 10, 10, 10, 10, 10, 40});
    const GeneralizedCity result = generalize(city, {});
    ASSERT_EQ(result.loas.size(), 1u);
    ASSERT_EQ(result.loas[0].cells.size(), 1u);
    const CellStats& stats = result.loas[0].cells[0].stats;
    EXPECT_EQ(stats.buildingCount, 10u);
    EXPECT_DOUBLE_EQ(stats.meanHeight_m, 13.0);
    EXPECT_NEAR(stats.heightVariance_m2, 81.0, 1e-9);
    EXPECT_NEAR(stats.footprintArea_m2, 640.0, 1e-9);
}

TEST(Landmark, TallerThanMeanPlusKSigmaIsALandmark) {
    // mean 13, sigma 9: the 40 m building is above 13 + k * 9 for k < 3 only.
    const CityModel city = row({10, 10, 10, 10, 10, 10, 10, 10, 10, 40});
    EXPECT_EQ(landmarksOf(city, 2.0), std::vector<std::uint32_t>{9});
    EXPECT_EQ(landmarksOf(city, 2.9), std::vector<std::uint32_t>{9});
    EXPECT_TRUE(landmarksOf(city, 3.0).empty()) << "equal to the threshold is not above it";
    EXPECT_TRUE(landmarksOf(city, 3.1).empty());
    // k = 0: everything above the mean.
    EXPECT_EQ(landmarksOf(city, 0.0), std::vector<std::uint32_t>{9});
    EXPECT_EQ(landmarksOf(row({10, 12, 14, 16}), 0.0), (std::vector<std::uint32_t>{2, 3}));
}

TEST(Landmark, LandmarksAreLocalToTheirCell) {
    // A ring road around buildings 0..4 makes two cells: a 20 m building is a landmark among
    // 10 m buildings, but not among 20-30 m ones outside the ring.
    CityModel city;
    for (int i = 0; i < 4; ++i) city.buildings.push_back(box(12.0 * i, 0.0, 10.0));
    city.buildings.push_back(box(48.0, 0.0, 20.0));  // 4: landmark inside
    for (int i = 0; i < 4; ++i) city.buildings.push_back(box(12.0 * i, 100.0, 30.0));
    city.buildings.push_back(box(48.0, 100.0, 20.0));  // 9: not outside
    city.roads.push_back({"ring", "", {{-10.0, -10.0}, {70.0, -10.0}, {70.0, 20.0}, {-10.0, 20.0}, {-10.0, -10.0}}, 3});
    GeneralizationOptions options;
    options.k = 1.5;  // inside: mean 12, sigma 4 -> threshold 18; outside: mean 28, sigma 4 -> 34
    const GeneralizedCity result = generalize(city, options);
    ASSERT_GE(result.loas.size(), 1u);
    EXPECT_EQ(result.loas[0].cells.size(), 2u);
    EXPECT_EQ(result.loas[0].landmarks, std::vector<std::uint32_t>{4});
}

TEST(Landmark, CadModelsAreAlwaysLandmarks) {
    CityModel city = row({10, 10, 10, 10, 5});
    city.buildings[4].cadModel = 0;
    city.buildings[4].heightSource = HeightSource::CadModel;
    city.cadModels.push_back({"/tmp/model.glb", {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 1.0, {}, 4});
    EXPECT_EQ(landmarksOf(city, 2.0), std::vector<std::uint32_t>{4});
}

TEST(Landmark, LandmarksAreNotAggregatedIntoBlocks) {
    const CityModel city = row({10, 10, 10, 10, 10, 10, 10, 10, 10, 40});
    const GeneralizedCity result = generalize(city, {});
    const Loa& loa = result.loas.at(0);
    EXPECT_EQ(loa.buildingGeneralizesTo[9], 9u) << "a landmark generalizes to itself";
    ASSERT_EQ(loa.blocks.size(), 1u);
    EXPECT_EQ(loa.blocks[0].buildingCount, 9u);
    EXPECT_DOUBLE_EQ(loa.blocks[0].height_m, 10.0);
    for (int b = 0; b < 9; ++b) EXPECT_EQ(loa.buildingGeneralizesTo[static_cast<std::size_t>(b)], loa.blocks[0].id);
}

}  // namespace
}  // namespace cw::generalization
