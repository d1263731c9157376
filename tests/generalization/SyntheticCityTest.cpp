// The embedded procedural city: sizes, determinism and the geometric invariants the generalization
// relies on (no overlaps, nothing in water, roads clear of buildings, rings oriented, ends joined).

#include <cw/generalization/synthetic.h>

#include "ClipperConvert.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace cw::generalization {
namespace {

// The widest buffer the generalization may give a road of each weight class (1..7).
constexpr std::array<double, 8> kRoadHalfWidth_m{0.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0};

/// Each preset is generated once per test binary: berlin takes a noticeable fraction of a second.
const CityModel& city(const std::string& preset) {
    static std::map<std::string, CityModel> cache;
    auto it = cache.find(preset);
    if (it == cache.end()) {
        const auto start = std::chrono::steady_clock::now();
        CityModel generated = generateSyntheticCity(*syntheticCityPreset(preset));
        const double elapsed_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        std::printf("[ synthetic ] %s: %zu buildings, %zu roads, generated in %.1f ms\n", preset.c_str(),
                    generated.buildings.size(), generated.roads.size(), elapsed_ms);
        it = cache.emplace(preset, std::move(generated)).first;
    }
    return it->second;
}

struct Box {
    Point2 lo{1e300, 1e300};
    Point2 hi{-1e300, -1e300};
    void add(Point2 p) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
    bool overlaps(const Box& o, double margin = 0.0) const {
        return lo.x - margin <= o.hi.x && o.lo.x - margin <= hi.x && lo.y - margin <= o.hi.y && o.lo.y - margin <= hi.y;
    }
};

Box boxOf(const Ring& ring) {
    Box box;
    for (const Point2& p : ring) box.add(p);
    return box;
}

double segmentDistance(Point2 p, Point2 a, Point2 b) {
    const Point2 ab = b - a;
    const double lengthSquared = ab.x * ab.x + ab.y * ab.y;
    const double t =
        lengthSquared > 0.0 ? std::clamp(((p - a).x * ab.x + (p - a).y * ab.y) / lengthSquared, 0.0, 1.0) : 0.0;
    const Point2 d = p - (a + t * ab);
    return std::sqrt(d.x * d.x + d.y * d.y);
}

double cross(Point2 a, Point2 b) { return a.x * b.y - a.y * b.x; }

bool segmentsCross(Point2 p0, Point2 p1, Point2 q0, Point2 q1) {
    const double d1 = cross(p1 - p0, q0 - p0);
    const double d2 = cross(p1 - p0, q1 - p0);
    const double d3 = cross(q1 - q0, p0 - q0);
    const double d4 = cross(q1 - q0, p1 - q0);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

double segmentSegmentDistance(Point2 p0, Point2 p1, Point2 q0, Point2 q1) {
    if (segmentsCross(p0, p1, q0, q1)) return 0.0;
    return std::min({segmentDistance(p0, q0, q1), segmentDistance(p1, q0, q1), segmentDistance(q0, p0, p1),
                     segmentDistance(q1, p0, p1)});
}

bool pointInRing(const Ring& ring, Point2 p) {
    bool inside = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        if ((ring[i].y > p.y) != (ring[j].y > p.y) &&
            p.x < ring[i].x + (p.y - ring[i].y) * (ring[j].x - ring[i].x) / (ring[j].y - ring[i].y))
            inside = !inside;
    }
    return inside;
}

double intersectionArea_m2(const Polygon& a, const Polygon& b) {
    ClipperLib::Clipper clipper;
    clipper.AddPaths(toClipperPaths(a), ClipperLib::ptSubject, true);
    clipper.AddPaths(toClipperPaths(b), ClipperLib::ptClip, true);
    ClipperLib::PolyTree tree;
    clipper.Execute(ClipperLib::ctIntersection, tree, ClipperLib::pftEvenOdd, ClipperLib::pftEvenOdd);
    double area = 0.0;
    for (const Polygon& piece : polygonsFromTree(tree)) area += area_m2(piece);
    return area;
}

/// Calls visit(i, j) for every pair of footprints whose boxes overlap (sweep over x).
template <typename Visit>
void forOverlappingPairs(const std::vector<Building>& buildings, Visit&& visit) {
    std::vector<std::pair<Box, std::size_t>> boxes;
    for (std::size_t i = 0; i < buildings.size(); ++i) boxes.push_back({boxOf(buildings[i].footprint.outer), i});
    std::sort(boxes.begin(), boxes.end(), [](const auto& a, const auto& b) { return a.first.lo.x < b.first.lo.x; });
    for (std::size_t i = 0; i < boxes.size(); ++i)
        for (std::size_t j = i + 1; j < boxes.size() && boxes[j].first.lo.x <= boxes[i].first.hi.x; ++j)
            if (boxes[i].first.overlaps(boxes[j].first)) visit(boxes[i].second, boxes[j].second);
}

TEST(SyntheticCity, PresetsHaveTheirSizes) {
    const CityModel& tiny = city("tiny");
    EXPECT_GE(tiny.buildings.size(), 250u);
    EXPECT_LE(tiny.buildings.size(), 350u);
    EXPECT_GE(tiny.roads.size(), 60u);
    EXPECT_LE(tiny.roads.size(), 140u);

    const CityModel& small = city("small");
    EXPECT_NEAR(static_cast<double>(small.buildings.size()), 5000.0, 0.02 * 5000.0);
    EXPECT_NEAR(static_cast<double>(small.roads.size()), 1100.0, 0.05 * 1100.0);

    // Table 1 of the paper: 61,792 buildings and 12,854 line features.
    const CityModel& berlin = city("berlin");
    EXPECT_NEAR(static_cast<double>(berlin.buildings.size()), 62000.0, 0.02 * 62000.0);
    EXPECT_NEAR(static_cast<double>(berlin.roads.size()), 13000.0, 0.05 * 13000.0);
}

// The benchmark's second city: berlin's buildings and streets between few arterials, so that
// the coarse LOAs have a few huge cells.
TEST(SyntheticCity, SuperblocksHasBerlinsSizeAndFewArterials) {
    const CityModel& superblocks = city("superblocks");
    EXPECT_NEAR(static_cast<double>(superblocks.buildings.size()), 62000.0, 0.02 * 62000.0);
    EXPECT_NEAR(static_cast<double>(superblocks.roads.size()), 13000.0, 0.05 * 13000.0);
    auto arterials = [](const CityModel& model) {
        return std::count_if(model.roads.begin(), model.roads.end(), [](const Road& road) { return road.weight >= 5; });
    };
    EXPECT_LT(10 * arterials(superblocks), arterials(city("berlin")));  // 4 against 104
}

TEST(SyntheticCity, PresetsSpanTheirExtents) {
    auto extent = [](const CityModel& model) {
        Box box;
        for (const Building& building : model.buildings)
            for (const Point2& p : building.footprint.outer) box.add(p);
        return std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
    };
    EXPECT_GT(extent(city("tiny")), 600.0);
    EXPECT_LT(extent(city("tiny")), 1500.0);
    EXPECT_GT(extent(city("small")), 3000.0);
    EXPECT_LT(extent(city("small")), 5500.0);
    EXPECT_GT(extent(city("berlin")), 18000.0);
    EXPECT_LT(extent(city("berlin")), 26000.0);
}

TEST(SyntheticCity, UnknownPresetIsEmpty) {
    EXPECT_FALSE(syntheticCityPreset("atlantis").has_value());
    EXPECT_FALSE(syntheticCityPreset("").has_value());
    EXPECT_TRUE(syntheticCityPreset("tiny").has_value());
}

TEST(SyntheticCity, SameSpecGivesTheSameCity) {
    const SyntheticCitySpec spec = *syntheticCityPreset("small");
    const CityModel a = generateSyntheticCity(spec);
    const CityModel b = generateSyntheticCity(spec);
    ASSERT_EQ(a.buildings.size(), b.buildings.size());
    ASSERT_EQ(a.roads.size(), b.roads.size());
    ASSERT_EQ(a.water.size(), b.water.size());
    for (std::size_t i = 0; i < a.buildings.size(); ++i) {
        ASSERT_EQ(a.buildings[i].sourceId, b.buildings[i].sourceId);
        ASSERT_EQ(a.buildings[i].name, b.buildings[i].name);
        ASSERT_EQ(a.buildings[i].height_m, b.buildings[i].height_m);
        ASSERT_EQ(a.buildings[i].footprint.outer, b.buildings[i].footprint.outer);
        ASSERT_EQ(a.buildings[i].footprint.holes, b.buildings[i].footprint.holes);
    }
    for (std::size_t i = 0; i < a.roads.size(); ++i) {
        ASSERT_EQ(a.roads[i].line, b.roads[i].line);
        ASSERT_EQ(a.roads[i].weight, b.roads[i].weight);
        ASSERT_EQ(a.roads[i].name, b.roads[i].name);
    }
    for (std::size_t i = 0; i < a.water.size(); ++i) ASSERT_EQ(a.water[i].area.outer, b.water[i].area.outer);

    // A different seed gives a different city.
    SyntheticCitySpec other = spec;
    other.seed += 1;
    const CityModel c = generateSyntheticCity(other);
    EXPECT_NE(a.roads.front().line, c.roads.front().line);
}

TEST(SyntheticCity, EveryRoadWeightIsPresent) {
    for (const char* preset : {"tiny", "small", "berlin"}) {
        std::set<int> weights;
        for (const Road& road : city(preset).roads) {
            EXPECT_GE(road.weight, 1);
            EXPECT_LE(road.weight, 7);
            weights.insert(road.weight);
        }
        EXPECT_EQ(weights, (std::set<int>{1, 2, 3, 4, 5, 6, 7})) << preset;
    }
}

TEST(SyntheticCity, FrameIdsAndHeightSources) {
    const CityModel& model = city("small");
    EXPECT_EQ(model.frame.crs, "EPSG:32633");
    EXPECT_NEAR(model.frame.origin.x, 391000.0, 5000.0);
    EXPECT_NEAR(model.frame.origin.y, 5820000.0, 5000.0);
    std::set<std::string> ids;
    for (const Building& building : model.buildings) {
        EXPECT_EQ(building.sourceId.rfind("synthetic:b", 0), 0u);
        EXPECT_EQ(building.heightSource, HeightSource::Measured);
        EXPECT_GT(building.height_m, 3.0);
        EXPECT_LE(building.height_m, 260.0);
        EXPECT_EQ(building.cadModel, -1);
        ids.insert(building.sourceId);
    }
    for (const Road& road : model.roads) {
        EXPECT_EQ(road.sourceId.rfind("synthetic:r", 0), 0u);
        ids.insert(road.sourceId);
    }
    for (const WaterArea& water : model.water) {
        EXPECT_EQ(water.sourceId.rfind("synthetic:w", 0), 0u);
        ids.insert(water.sourceId);
    }
    EXPECT_EQ(ids.size(), model.buildings.size() + model.roads.size() + model.water.size());
    EXPECT_EQ(model.water.size(), 2u);  // the river and the lake
}

TEST(SyntheticCity, RingsAreOrientedAndFinite) {
    for (const char* preset : {"tiny", "small"}) {
        const CityModel& model = city(preset);
        auto checkRing = [&](const Ring& ring, bool outer, const std::string& id) {
            ASSERT_GE(ring.size(), 3u) << id;
            for (const Point2& p : ring) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << id;
            if (outer)
                EXPECT_GT(signedArea_m2(ring), 1.0) << id;
            else
                EXPECT_LT(signedArea_m2(ring), -1.0) << id;
        };
        for (const Building& building : model.buildings) {
            checkRing(building.footprint.outer, true, building.sourceId);
            for (const Ring& hole : building.footprint.holes) checkRing(hole, false, building.sourceId);
        }
        for (const WaterArea& water : model.water) checkRing(water.area.outer, true, water.sourceId);
        for (const Road& road : model.roads) {
            ASSERT_GE(road.line.size(), 2u) << road.sourceId;
            for (std::size_t k = 0; k + 1 < road.line.size(); ++k)
                ASSERT_NE(road.line[k], road.line[k + 1]) << road.sourceId;
            for (const Point2& p : road.line) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << road.sourceId;
        }
    }
}

TEST(SyntheticCity, FootprintsVary) {
    const CityModel& model = city("small");
    int courtyards = 0;
    int shaped = 0;  // L, U, cross, round: more than four corners
    for (const Building& building : model.buildings) {
        courtyards += !building.footprint.holes.empty();
        shaped += building.footprint.outer.size() > 4;
    }
    EXPECT_GT(courtyards, 5);
    EXPECT_GT(shaped, 100);
}

TEST(SyntheticCity, FootprintsDoNotOverlap) {
    for (const char* preset : {"tiny", "small"}) {
        const CityModel& model = city(preset);
        int overlaps = 0;
        forOverlappingPairs(model.buildings, [&](std::size_t i, std::size_t j) {
            const double area = intersectionArea_m2(model.buildings[i].footprint, model.buildings[j].footprint);
            if (area > 0.01) {
                ++overlaps;
                ADD_FAILURE() << preset << ": " << model.buildings[i].sourceId << " and " << model.buildings[j].sourceId
                              << " overlap by " << area << " m2";
            }
        });
        EXPECT_EQ(overlaps, 0) << preset;
    }
}

TEST(SyntheticCity, FootprintsStayOutOfWater) {
    for (const char* preset : {"tiny", "small"}) {
        const CityModel& model = city(preset);
        for (const WaterArea& water : model.water) {
            const Box waterBox = boxOf(water.area.outer);
            for (const Building& building : model.buildings) {
                if (!boxOf(building.footprint.outer).overlaps(waterBox)) continue;
                EXPECT_LT(intersectionArea_m2(building.footprint, water.area), 0.01)
                    << preset << ": " << building.sourceId << " stands in " << water.sourceId;
            }
        }
    }
}

TEST(SyntheticCity, FootprintsClearTheRoads) {
    // Every footprint stays outside each road buffered by its weight's widest half width.
    for (const char* preset : {"tiny", "small"}) {
        const CityModel& model = city(preset);
        struct Segment {
            Point2 a, b;
            double clearance_m;
            const Road* road;
        };
        std::vector<Segment> segments;
        for (const Road& road : model.roads)
            for (std::size_t k = 0; k + 1 < road.line.size(); ++k)
                segments.push_back({road.line[k], road.line[k + 1],
                                    kRoadHalfWidth_m[static_cast<std::size_t>(road.weight)] + 1.0, &road});
        std::sort(segments.begin(), segments.end(),
                  [](const Segment& s, const Segment& t) { return std::min(s.a.x, s.b.x) < std::min(t.a.x, t.b.x); });
        double longest = 0.0;
        for (const Segment& s : segments) longest = std::max(longest, std::abs(s.a.x - s.b.x));
        int violations = 0;
        for (const Building& building : model.buildings) {
            const Ring& ring = building.footprint.outer;
            const Box box = boxOf(ring);
            const double reach = 13.0;
            auto first = std::lower_bound(segments.begin(), segments.end(), box.lo.x - reach - longest,
                                          [](const Segment& s, double x) { return std::min(s.a.x, s.b.x) < x; });
            for (auto it = first; it != segments.end() && std::min(it->a.x, it->b.x) <= box.hi.x + reach; ++it) {
                Box segmentBox;
                segmentBox.add(it->a);
                segmentBox.add(it->b);
                if (!segmentBox.overlaps(box, it->clearance_m)) continue;
                double distance = pointInRing(ring, it->a) ? 0.0 : 1e300;
                for (std::size_t k = 0; k < ring.size(); ++k)
                    distance =
                        std::min(distance, segmentSegmentDistance(ring[k], ring[(k + 1) % ring.size()], it->a, it->b));
                if (distance < it->clearance_m && violations++ < 10)
                    ADD_FAILURE() << preset << ": " << building.sourceId << " is " << distance << " m from "
                                  << it->road->sourceId << " (weight " << it->road->weight << ")";
            }
        }
        EXPECT_EQ(violations, 0) << preset;
    }
}

TEST(SyntheticCity, StreetEndsMeetOtherRoads) {
    // Apart from service lanes (cul-de-sacs) and the roads leaving the city, every road end lies
    // on another road: the arrangement of the roads then closes its cells.
    for (const char* preset : {"tiny", "small"}) {
        const CityModel& model = city(preset);
        double cityRadius_m = 0.0;
        for (const Building& building : model.buildings)
            for (const Point2& p : building.footprint.outer)
                cityRadius_m = std::max(cityRadius_m, std::hypot(p.x, p.y));
        int dangling = 0;
        for (std::size_t r = 0; r < model.roads.size(); ++r) {
            const Road& road = model.roads[r];
            if (road.weight == 1) continue;
            for (const Point2& end : {road.line.front(), road.line.back()}) {
                if (std::hypot(end.x, end.y) > cityRadius_m) continue;
                bool met = false;
                for (std::size_t o = 0; o < model.roads.size() && !met; ++o) {
                    if (o == r) continue;
                    const std::vector<Point2>& line = model.roads[o].line;
                    for (std::size_t k = 0; k + 1 < line.size() && !met; ++k)
                        met = segmentDistance(end, line[k], line[k + 1]) < 1e-6;
                }
                if (!met && dangling++ < 10)
                    ADD_FAILURE() << preset << ": " << road.sourceId << " ends nowhere at " << end.x << ", " << end.y;
            }
        }
        EXPECT_EQ(dangling, 0) << preset;
    }
}

TEST(SyntheticCity, HasLandmarks) {
    for (const char* preset : {"tiny", "small", "berlin"}) {
        const CityModel& model = city(preset);
        double sum = 0.0;
        double sumSquares = 0.0;
        for (const Building& building : model.buildings) {
            sum += building.height_m;
            sumSquares += building.height_m * building.height_m;
        }
        const double n = static_cast<double>(model.buildings.size());
        const double mean = sum / n;
        const double sigma = std::sqrt(std::max(0.0, sumSquares / n - mean * mean));
        int above = 0;
        int named = 0;
        bool tvTower = false;
        for (const Building& building : model.buildings) {
            above += building.height_m > mean + 2.0 * sigma;
            named += !building.name.empty();
            tvTower = tvTower || (building.name == "Fernsehturm" && building.height_m >= 200.0);
        }
        EXPECT_GE(above, 3) << preset;
        EXPECT_GE(named, 4) << preset;
        EXPECT_TRUE(tvTower) << preset;
    }
    // A dozen or so global landmarks of 60 m and more in the big city.
    int tall = 0;
    for (const Building& building : city("berlin").buildings)
        tall += building.height_m >= 60.0 && !building.name.empty();
    EXPECT_GE(tall, 12);
}

}  // namespace
}  // namespace cw::generalization
