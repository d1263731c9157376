#include "ClipperConvert.h"

#include <cw/generalization/generalize.h>
#include <cw/generalization/synthetic.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace cw::generalization {
namespace {

Building box(std::string id, double x, double y, double w, double d, double height_m) {
    Building building;
    building.sourceId = std::move(id);
    building.footprint.outer = {{x, y}, {x + w, y}, {x + w, y + d}, {x, y + d}};
    building.height_m = height_m;
    return building;
}

// 8 x 8 blocks of 80 m; street weights 4 every 4th line, 3 every 2nd, else 2; a dead-end
// service road (weight 1) into each block; eight buildings per block with a few towers, one CAD
// model and a pond.
CityModel smallCity() {
    CityModel city;
    constexpr int kBlocks = 8;
    constexpr double kBlock_m = 80.0;
    std::mt19937 random(99);
    std::uniform_real_distribution<double> height(8.0, 16.0);
    for (int line = 0; line <= kBlocks; ++line) {
        const int weight = line % 4 == 0 ? 4 : line % 2 == 0 ? 3 : 2;
        const double at = line * kBlock_m;
        city.roads.push_back({"h" + std::to_string(line), "", {{0.0, at}, {kBlocks * kBlock_m, at}}, weight});
        city.roads.push_back({"v" + std::to_string(line), "", {{at, 0.0}, {at, kBlocks * kBlock_m}}, weight});
    }
    for (int by = 0; by < kBlocks; ++by)
        for (int bx = 0; bx < kBlocks; ++bx) {
            const double x0 = bx * kBlock_m, y0 = by * kBlock_m;
            city.roads.push_back({"s" + std::to_string(bx) + "_" + std::to_string(by), "", {{x0 + 40.0, y0}, {x0 + 40.0, y0 + 20.0}}, 1});
            for (int i = 0; i < 4; ++i) {
                const std::string id = "b" + std::to_string(bx) + "_" + std::to_string(by) + "_";
                double tall = height(random);
                if (i == 2 && (bx + 3 * by) % 5 == 0) tall = 45.0 + bx + 2 * by;  // a local landmark
                city.buildings.push_back(box(id + "s" + std::to_string(i), x0 + 8.0 + 16.0 * i, y0 + 50.0, 12.0, 15.0, tall));
                city.buildings.push_back(box(id + "n" + std::to_string(i), x0 + 8.0 + 16.0 * i, y0 + 25.0, 12.0, 15.0, height(random)));
            }
        }
    city.buildings[100].cadModel = 0;
    city.cadModels.push_back({"/tmp/model.glb", {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 1.0, {}, 100});
    WaterArea pond;
    pond.sourceId = "pond";
    pond.area.outer = {{250.0, 250.0}, {300.0, 250.0}, {300.0, 300.0}, {250.0, 300.0}};
    city.water.push_back(pond);
    return city;
}

const GeneralizedCity& smallResult() {
    static const GeneralizedCity result = generalize(smallCity(), GeneralizationOptions{});
    return result;
}

TEST(Generalize, LoasGetCoarserMonotonically) {
    const GeneralizedCity& result = smallResult();
    // Weights 1..4: LOA1 all, LOA2 >= 2, LOA3 >= 3, LOA4 >= 4 (options.loas = 4).
    ASSERT_EQ(result.loas.size(), 4u);
    for (std::size_t i = 0; i < result.loas.size(); ++i) {
        EXPECT_EQ(result.loas[i].level, static_cast<int>(i) + 1);
        EXPECT_EQ(result.loas[i].minRoadWeight, static_cast<int>(i) + 1);
    }
    EXPECT_EQ(result.loas[0].cells.size(), 8u * 8u + 1u) << "64 blocks and the frame ring";
    EXPECT_EQ(result.loas[2].cells.size(), 4u * 4u + 1u);
    EXPECT_EQ(result.loas[3].cells.size(), 2u * 2u + 1u);
    for (std::size_t i = 1; i < result.loas.size(); ++i) {
        EXPECT_LE(result.loas[i].cells.size(), result.loas[i - 1].cells.size());
        EXPECT_LT(result.loas[i].streets, result.loas[i - 1].streets);
        EXPECT_LE(result.loas[i].landmarks.size(), result.loas[i - 1].landmarks.size());
        EXPECT_LE(result.loas[i].blocks.size(), result.loas[i - 1].blocks.size());
    }
    EXPECT_EQ(result.loas[0].streets, 18u + 64u);
}

TEST(Generalize, StopsAtTheLoaWithoutStreets) {
    GeneralizationOptions options;
    options.loas = 10;
    const GeneralizedCity result = generalize(smallCity(), options);
    ASSERT_EQ(result.loas.size(), 5u) << "four weight classes, then one LOA without streets";
    EXPECT_EQ(result.loas.back().streets, 0u);
    EXPECT_EQ(result.loas.back().cells.size(), 1u);
    EXPECT_TRUE(result.loas.back().roads.empty());
}

void expectEveryOrdinaryBuildingInABlockOrSkipped(const CityModel& city, const GeneralizedCity& result) {
    std::unordered_set<std::string> skipped;
    for (const Warning& warning : result.warnings)
        if (warning.reason == "building not in any block") skipped.insert(warning.feature);
    for (const Loa& loa : result.loas) {
        ASSERT_EQ(loa.buildingGeneralizesTo.size(), city.buildings.size());
        std::unordered_map<FeatureId, std::uint32_t> countOfBlock;
        for (const Block& block : loa.blocks) countOfBlock[block.id] = 0;
        const std::set<std::uint32_t> landmarks(loa.landmarks.begin(), loa.landmarks.end());
        for (std::uint32_t b = 0; b < city.buildings.size(); ++b) {
            const FeatureId to = loa.buildingGeneralizesTo[b];
            if (landmarks.count(b)) {
                EXPECT_EQ(to, b);
            } else if (to == kNoFeature) {
                EXPECT_TRUE(skipped.count(city.buildings[b].sourceId)) << city.buildings[b].sourceId;
            } else {
                ASSERT_TRUE(countOfBlock.count(to)) << "LOA" << loa.level << " building " << b;
                ++countOfBlock[to];
            }
        }
        std::size_t assigned = 0;
        for (const Block& block : loa.blocks) {
            EXPECT_EQ(block.buildingCount, countOfBlock[block.id]);
            assigned += block.buildingCount;
            EXPECT_GE(area_m2(block.polygon), GeneralizationOptions{}.minBlockArea_m2);
        }
        EXPECT_GT(assigned, 0u);
        EXPECT_GT(loa.coverage, 0.0);
    }
}

TEST(Generalize, EveryOrdinaryBuildingIsInABlockOrReportedSkipped) {
    expectEveryOrdinaryBuildingInABlockOrSkipped(smallCity(), smallResult());
}

TEST(Generalize, IdsAreUniqueAndLinksPointIntoTheNextLoa) {
    const CityModel city = smallCity();
    const GeneralizedCity& result = smallResult();
    std::unordered_set<FeatureId> ids;
    const FeatureId first = static_cast<FeatureId>(city.buildings.size());
    auto take = [&](FeatureId id) {
        EXPECT_GE(id, first);
        EXPECT_LT(id, result.nextFeatureId);
        EXPECT_TRUE(ids.insert(id).second) << "duplicate id " << id;
    };
    for (const Loa& loa : result.loas) {
        for (const Cell& cell : loa.cells) take(cell.id);
        for (const Block& block : loa.blocks) take(block.id);
        for (const Area& road : loa.roads) take(road.id);
        for (const Area& water : loa.water) take(water.id);
    }
    EXPECT_EQ(ids.size(), static_cast<std::size_t>(result.nextFeatureId - first)) << "ids are dense";
    for (std::size_t i = 0; i < result.loas.size(); ++i) {
        const Loa& loa = result.loas[i];
        const bool last = i + 1 == result.loas.size();
        std::unordered_set<FeatureId> nextCells, nextBlocks, cells;
        for (const Cell& cell : loa.cells) cells.insert(cell.id);
        if (!last) {
            for (const Cell& cell : result.loas[i + 1].cells) nextCells.insert(cell.id);
            for (const Block& block : result.loas[i + 1].blocks) nextBlocks.insert(block.id);
        }
        for (const Cell& cell : loa.cells) {
            if (last) EXPECT_EQ(cell.generalizesTo, kNoFeature);
            else EXPECT_TRUE(nextCells.count(cell.generalizesTo)) << "LOA" << loa.level << " cell " << cell.id;
        }
        for (const Block& block : loa.blocks) {
            EXPECT_TRUE(cells.count(block.cell));
            if (last) EXPECT_EQ(block.generalizesTo, kNoFeature);
            else EXPECT_TRUE(block.generalizesTo == kNoFeature || nextBlocks.count(block.generalizesTo));
        }
    }
    // In this city every block sits inside a block of the next LOA.
    for (std::size_t i = 0; i + 1 < result.loas.size(); ++i)
        for (const Block& block : result.loas[i].blocks) EXPECT_NE(block.generalizesTo, kNoFeature);
}

// Blocks and buffered roads or water overlap by at most maxOverlap_m2 (rounding on Clipper's grid).
void expectBlocksOffTheRoadsAndWater(const Loa& loa, double maxOverlap_m2) {
    ClipperLib::Paths obstacles;
    for (const Area& road : loa.roads) appendClipperPaths(road.polygon, obstacles);
    for (const Area& water : loa.water) appendClipperPaths(water.polygon, obstacles);
    ClipperLib::Paths blocks;
    for (const Block& block : loa.blocks) appendClipperPaths(block.polygon, blocks);
    ClipperLib::Clipper clipper;
    clipper.AddPaths(blocks, ClipperLib::ptSubject, true);
    clipper.AddPaths(obstacles, ClipperLib::ptClip, true);
    ClipperLib::Paths overlap;
    clipper.Execute(ClipperLib::ctIntersection, overlap, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    double area = 0.0;
    for (const ClipperLib::Path& path : overlap) {
        const double pieceArea_m2 = std::abs(ClipperLib::Area(path)) / 1e6;
        area += pieceArea_m2;
        // Whatever overlaps is a seam of rounding on Clipper's millimetre grid, never a real piece.
        double perimeter_m = 0.0;
        for (std::size_t i = 0; i < path.size(); ++i) {
            const ClipperLib::IntPoint& a = path[i];
            const ClipperLib::IntPoint& b = path[(i + 1) % path.size()];
            perimeter_m += std::hypot(double(b.X - a.X), double(b.Y - a.Y)) / 1e3;
        }
        EXPECT_LT(2.0 * pieceArea_m2 / perimeter_m, 0.02) << "LOA" << loa.level << ": a block overlaps a road";
    }
    EXPECT_LT(area, maxOverlap_m2) << "LOA" << loa.level;
}

TEST(Generalize, BlocksStayOffTheRoadsAndWater) {
    const GeneralizedCity& result = smallResult();
    for (const Loa& loa : {result.loas.front(), result.loas.back()}) {
        expectBlocksOffTheRoadsAndWater(loa, 0.5);
        EXPECT_EQ(loa.water.size(), 1u);
        EXPECT_EQ(loa.roads.size(), loa.streets);
    }
}

// The same properties on the embedded generated cities, whose roads curve, meet at odd angles and
// cross a river.
class GeneralizeGeneratedCity : public testing::TestWithParam<const char*> {};

TEST_P(GeneralizeGeneratedCity, BlocksStayOffRoadsAndEveryBuildingIsInABlockOrSkipped) {
    const CityModel city = generateSyntheticCity(*syntheticCityPreset(GetParam()));
    const GeneralizedCity result = generalize(city, GeneralizationOptions{});
    ASSERT_EQ(result.loas.size(), 4u);
    expectEveryOrdinaryBuildingInABlockOrSkipped(city, result);
    for (const Loa& loa : result.loas) {
        EXPECT_FALSE(loa.blocks.empty());
        // A block may touch a buffered road only within Clipper's rounding: under 0.05 m^2 per block.
        expectBlocksOffTheRoadsAndWater(loa, 0.05 * static_cast<double>(loa.blocks.size()));
    }
}

INSTANTIATE_TEST_SUITE_P(Synthetic, GeneralizeGeneratedCity, testing::Values("tiny", "small"));

TEST(Generalize, HierarchyFeedsTheLoasAndTheDynamicLandmarks) {
    const GeneralizedCity& result = smallResult();
    const auto& levels = result.hierarchy.levels;
    ASSERT_GE(levels.size(), 2u);
    EXPECT_EQ(levels.back().size(), 1u);
    EXPECT_EQ(result.loas[0].landmarks, levels[0]);
    EXPECT_NE(std::find(levels[0].begin(), levels[0].end(), 100u), levels[0].end()) << "the CAD model is a landmark";
    for (std::size_t i = 1; i < result.loas.size(); ++i) EXPECT_EQ(result.loas[i].landmarks, levels[std::min(i, levels.size() - 1)]);
    ASSERT_FALSE(result.dynamicLandmarks.empty());
    EXPECT_LE(result.dynamicLandmarks.size(), 10u);
    for (const DynamicLandmark& landmark : result.dynamicLandmarks) {
        EXPECT_GT(landmark.dEnd_m, 0.0);
        // The small city's reference regions are far smaller than Berlin's: d_start follows d_end.
        EXPECT_DOUBLE_EQ(landmark.dStart_m, std::min(2500.0, landmark.dEnd_m / kMinEndToStartRatio));
        EXPECT_GT(landmark.dEnd_m, landmark.dStart_m) << "every dynamic landmark is exaggerated somewhere";
        EXPECT_EQ(landmark.id, landmark.building);
        EXPECT_GT(landmark.radius_m, 0.0);
        EXPECT_GT(landmark.height_m, 0.0);
    }
}

TEST(Generalize, ResultsDoNotDependOnTheThreadCount) {
    GeneralizationOptions one;
    one.threads = 1;
    GeneralizationOptions two;
    two.threads = 2;
    const GeneralizedCity a = generalize(smallCity(), one);
    const GeneralizedCity b = generalize(smallCity(), two);
    ASSERT_EQ(a.loas.size(), b.loas.size());
    EXPECT_EQ(a.nextFeatureId, b.nextFeatureId);
    for (std::size_t i = 0; i < a.loas.size(); ++i) {
        ASSERT_EQ(a.loas[i].blocks.size(), b.loas[i].blocks.size());
        for (std::size_t j = 0; j < a.loas[i].blocks.size(); ++j) {
            EXPECT_EQ(a.loas[i].blocks[j].polygon.outer, b.loas[i].blocks[j].polygon.outer);
            EXPECT_EQ(a.loas[i].blocks[j].generalizesTo, b.loas[i].blocks[j].generalizesTo);
        }
        EXPECT_EQ(a.loas[i].buildingGeneralizesTo, b.loas[i].buildingGeneralizesTo);
    }
}

// Most cells of LOA 2 are cells of LOA 1 unchanged: they take its blocks, and the result is the one
// computing every cell gives.
TEST(Generalize, ReusingUnchangedCellsChangesNothing) {
    const CityModel city = generateSyntheticCity(*syntheticCityPreset("small"));
    GeneralizationOptions fresh;
    fresh.reuseUnchangedCells = false;
    const GeneralizedCity a = generalize(city, GeneralizationOptions{});
    const GeneralizedCity b = generalize(city, fresh);
    ASSERT_EQ(a.loas.size(), b.loas.size());
    ASSERT_GE(a.loas.size(), 2u);
    EXPECT_GT(a.loas[1].reusedCells, a.loas[1].cells.size() / 3);  // 428 of 731
    EXPECT_EQ(a.loas[0].reusedCells, 0u);
    EXPECT_EQ(a.nextFeatureId, b.nextFeatureId);
    for (std::size_t i = 0; i < a.loas.size(); ++i) {
        EXPECT_EQ(b.loas[i].reusedCells, 0u);
        ASSERT_EQ(a.loas[i].blocks.size(), b.loas[i].blocks.size());
        for (std::size_t j = 0; j < a.loas[i].blocks.size(); ++j) {
            const Block& x = a.loas[i].blocks[j];
            const Block& y = b.loas[i].blocks[j];
            EXPECT_EQ(x.id, y.id);
            EXPECT_EQ(x.cell, y.cell);
            EXPECT_EQ(x.polygon.outer, y.polygon.outer);
            EXPECT_EQ(x.polygon.holes, y.polygon.holes);
            EXPECT_EQ(x.height_m, y.height_m);
            EXPECT_EQ(x.buildingCount, y.buildingCount);
            EXPECT_EQ(x.generalizesTo, y.generalizesTo);
        }
        EXPECT_EQ(a.loas[i].buildingGeneralizesTo, b.loas[i].buildingGeneralizesTo);
        EXPECT_EQ(a.loas[i].slivers, b.loas[i].slivers);
        EXPECT_EQ(a.loas[i].shrunkCells, b.loas[i].shrunkCells);
    }
}

TEST(Generalize, TimingsAndProgressAreReported) {
    std::vector<std::string> stages;
    const GeneralizedCity result = generalize(smallCity(), {}, [&](const std::string& stage) { stages.push_back(stage); });
    EXPECT_NE(std::find(stages.begin(), stages.end(), "LOA 1: arrangement"), stages.end());
    EXPECT_NE(std::find(stages.begin(), stages.end(), "LOA 4: blocks"), stages.end());
    for (const Loa& loa : result.loas) {
        EXPECT_GT(loa.seconds.arrangement_s, 0.0);
        EXPECT_GE(loa.seconds.total_s,
                  loa.seconds.arrangement_s + loa.seconds.pointInPolygon_s + loa.seconds.buffering_s + loa.seconds.booleanOps_s - 1e-9);
    }
}

TEST(Generalize, DegenerateInputIsSkippedWithWarnings) {
    CityModel city;
    EXPECT_NO_THROW({
        const GeneralizedCity empty = generalize(city, {});
        EXPECT_LE(empty.loas.size(), 1u);
        EXPECT_TRUE(empty.dynamicLandmarks.empty());
    });
    const double nan = std::numeric_limits<double>::quiet_NaN();
    city.buildings.push_back(box("ok", 0.0, 0.0, 10.0, 10.0, 12.0));
    city.buildings.push_back(box("nan", nan, 0.0, 10.0, 10.0, 12.0));
    Building flat;
    flat.sourceId = "flat";
    flat.footprint.outer = {{0.0, 0.0}, {5.0, 0.0}, {10.0, 0.0}};
    city.buildings.push_back(flat);
    city.roads.push_back({"dot", "", {{3.0, 3.0}, {3.0, 3.0}}, 2});
    city.roads.push_back({"single", "", {{3.0, 3.0}}, 2});
    city.roads.push_back({"nanroad", "", {{0.0, 0.0}, {nan, 1.0}}, 2});
    const GeneralizedCity result = generalize(city, {});
    auto warned = [&](const std::string& feature, const std::string& reason) {
        return std::any_of(result.warnings.begin(), result.warnings.end(), [&](const Warning& warning) {
            return warning.source == "generalization" && warning.feature == feature && warning.reason == reason;
        });
    };
    EXPECT_TRUE(warned("dot", "road has fewer than two distinct points"));
    EXPECT_TRUE(warned("single", "road has fewer than two distinct points"));
    EXPECT_TRUE(warned("nanroad", "road has non-finite coordinates"));
    EXPECT_TRUE(warned("nan", "building has non-finite coordinates or height"));
    EXPECT_TRUE(warned("flat", "building footprint has no interior"));
    ASSERT_EQ(result.loas.size(), 1u);
    EXPECT_EQ(result.loas[0].streets, 0u);
    ASSERT_EQ(result.loas[0].cells.size(), 1u);
    ASSERT_EQ(result.loas[0].blocks.size(), 1u);
    EXPECT_EQ(result.loas[0].buildingGeneralizesTo[0], result.loas[0].blocks[0].id);
    EXPECT_EQ(result.loas[0].buildingGeneralizesTo[1], kNoFeature);
    EXPECT_EQ(result.loas[0].buildingGeneralizesTo[2], kNoFeature);
}

TEST(Generalize, TwoLandmarksGetFiniteReferenceDistances) {
    CityModel city;
    for (int i = 0; i < 10; ++i) city.buildings.push_back(box("b" + std::to_string(i), 20.0 * i, 0.0, 10.0, 10.0, 10.0));
    city.buildings[2].height_m = 80.0;
    city.buildings[2].cadModel = 0;
    city.buildings[7].cadModel = 1;
    const GeneralizedCity result = generalize(city, {});
    ASSERT_EQ(result.hierarchy.levels.size(), 2u);
    EXPECT_EQ(result.hierarchy.levels[0], (std::vector<std::uint32_t>{2, 7}));
    EXPECT_EQ(result.hierarchy.levels[1], std::vector<std::uint32_t>{2});
    ASSERT_EQ(result.dynamicLandmarks.size(), 2u);
    for (const DynamicLandmark& landmark : result.dynamicLandmarks) EXPECT_NEAR(landmark.dEnd_m, 100.0, 1e-9);
    EXPECT_EQ(result.dynamicLandmarks[0].topLevel, 1);
    EXPECT_EQ(result.dynamicLandmarks[1].topLevel, 0);
    EXPECT_NEAR(result.dynamicLandmarks[0].centre.x, 45.0, 1e-9);
    EXPECT_NEAR(result.dynamicLandmarks[0].radius_m, std::sqrt(50.0), 1e-9);
}

}  // namespace
}  // namespace cw::generalization
