// Road weight classes for OSM highways and the rule that fills in missing building heights.

#include <cw/generalization/heights.h>
#include <cw/generalization/import.h>
#include <cw/generalization/polygon.h>

#include "FootprintNeighbours.h"
#include "geometry/UniformGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

namespace cw::generalization {

int roadWeightForHighway(std::string_view highway, bool includeMinorWays) {
    struct Entry {
        std::string_view highway;
        int weight;
    };
    // The classes of CityModel.h's Road. Links get their road's class: a slip road belongs to
    // the motorway network it connects, and dropping it would cut the network apart.
    static constexpr std::array<Entry, 18> kWeights{{
        {"motorway", 7},      {"motorway_link", 7},     {"trunk", 6},       {"trunk_link", 6},
        {"primary", 5},       {"primary_link", 5},      {"secondary", 4},   {"secondary_link", 4},
        {"tertiary", 3},      {"tertiary_link", 3},     {"residential", 2}, {"unclassified", 2},
        {"road", 2},          {"service", 1},           {"living_street", 1}, {"busway", 1},
        {"raceway", 1},       {"bus_guideway", 1},
    }};
    for (const Entry& entry : kWeights) {
        if (entry.highway == highway) return entry.weight;
    }
    static constexpr std::array<std::string_view, 8> kMinorWays{
        "footway", "path", "cycleway", "track", "steps", "pedestrian", "bridleway", "corridor"};
    if (std::find(kMinorWays.begin(), kMinorWays.end(), highway) != kMinorWays.end()) {
        return includeMinorWays ? 1 : 0;
    }
    // Everything else (construction, proposed, platform, elevator, bus_stop, ...) is not a street
    // that exists on the ground as a through route.
    return 0;
}

namespace {

// The rule is documented field by field in heights.h. Only measured (Measured, CityGml) and Levels heights count as
// known neighbours (step 1), never other rule results, and the neighbour passes (step 3) read the
// floors of the pass before: the result does not depend on the order of the buildings.

bool isKnown(const Building& building) {
    return (building.heightSource == HeightSource::Measured || building.heightSource == HeightSource::CityGml ||
            building.heightSource == HeightSource::Levels) &&
           building.height_m > 0.0;
}

int floorsFromArea(double area_m2, const HeightRules& rules) {
    for (const FloorBand& band : rules.bands) {
        if (area_m2 < band.maxArea_m2) return band.floors;
    }
    return rules.largeFloors;
}

// Step 1: the median of the known heights around each building that needs one, or -1.
std::vector<double> knownNeighbourMedians(const CityModel& city, const std::vector<bool>& missing,
                                          const HeightRules& rules) {
    const std::size_t count = city.buildings.size();
    std::vector<double> medians(count, -1.0);
    const double radius_m = rules.knownNeighbourRadius_m;
    if (rules.minKnownNeighbours <= 0 || !(radius_m > 0.0)) return medians;
    std::vector<Point2> centroids(count);
    // A grid of radius-sized cells over the known buildings' centroids: a query looks at the few
    // cells under its radius, so one pass is O(n) for any realistic density.
    std::vector<geometry::Box2> known(count);  // empty (not filed) but for known buildings
    geometry::Box2 extent;
    for (std::size_t i = 0; i < count; ++i) {
        const Building& building = city.buildings[i];
        if (!missing[i] && !isKnown(building)) continue;
        centroids[i] = centroidOf(building.footprint);
        if (!isKnown(building)) continue;
        known[i] = geometry::Box2{centroids[i], centroids[i]};
        extent.add(known[i]);
    }
    if (extent.empty()) return medians;
    const geometry::UniformGrid grid(geometry::GridCells::covering(extent, radius_m), known);
    std::vector<double> heights;
    for (std::size_t i = 0; i < count; ++i) {
        if (!missing[i]) continue;
        heights.clear();
        const Point2 centre = centroids[i];
        // The order in which the grid hands out the neighbours does not matter: only the median of
        // their heights is kept.
        grid.visit(geometry::Box2{centre, centre}.expanded(radius_m), [&](std::uint32_t other) {
            const Point2 offset = centroids[other] - centre;
            if (offset.x * offset.x + offset.y * offset.y <= radius_m * radius_m) heights.push_back(city.buildings[other].height_m);
            return true;
        });
        if (heights.size() < static_cast<std::size_t>(rules.minKnownNeighbours)) continue;
        // The upper one of the middle pair for even counts, which keeps it a real height.
        const auto middle = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2);
        std::nth_element(heights.begin(), middle, heights.end());
        medians[i] = *middle;
    }
    return medians;
}

// Step 3: Jacobi passes over the neighbour graph of the area-rule buildings.
void pullNeighboursTogether(const CityModel& city, const std::vector<bool>& fromArea, const HeightRules& rules,
                            std::vector<int>& floors) {
    if (rules.neighbourPasses <= 0 || !(rules.neighbourStrength > 0.0) || !(rules.neighbourGap_m >= 0.0)) return;
    const std::vector<std::vector<std::uint32_t>> neighbours =
        neighbouringFootprints(city.buildings, fromArea, rules.neighbourGap_m);
    std::vector<int> around;
    for (int pass = 0; pass < rules.neighbourPasses; ++pass) {
        std::vector<int> next = floors;
        bool changed = false;
        for (std::size_t i = 0; i < floors.size(); ++i) {
            if (!fromArea[i] || neighbours[i].empty()) continue;
            around.assign(1, floors[i]);
            for (const std::uint32_t j : neighbours[i]) around.push_back(floors[j]);
            const auto middle = around.begin() + static_cast<std::ptrdiff_t>(around.size() / 2);
            std::nth_element(around.begin(), middle, around.end());
            const double pulled = floors[i] + rules.neighbourStrength * (*middle - floors[i]);
            next[i] = std::clamp(static_cast<int>(std::lround(pulled)), rules.minFloors, rules.maxFloors);
            changed |= next[i] != floors[i];
        }
        floors = std::move(next);
        if (!changed) break;
    }
}

}  // namespace

void assignMissingHeights(CityModel& city) { assignMissingHeights(city, HeightRules{}); }

void assignMissingHeights(CityModel& city, const HeightRules& rules) {
    const std::size_t count = city.buildings.size();
    // A rule building that already has a height (a synthetic city's, or one assigned by an earlier
    // call) keeps it, so the function is idempotent.
    std::vector<bool> missing(count, false);
    bool anyMissing = false;
    for (std::size_t i = 0; i < count; ++i) {
        const Building& building = city.buildings[i];
        missing[i] = building.heightSource == HeightSource::Rule && !(building.height_m > 0.0);
        anyMissing |= missing[i];
    }
    if (!anyMissing) return;

    const std::vector<double> medians = knownNeighbourMedians(city, missing, rules);
    std::vector<bool> fromArea(count, false);
    std::vector<int> floors(count, 0);
    for (std::size_t i = 0; i < count; ++i) {
        if (!missing[i]) continue;
        if (medians[i] > 0.0) {
            city.buildings[i].height_m = medians[i];
            continue;
        }
        fromArea[i] = true;
        floors[i] = std::clamp(floorsFromArea(area_m2(city.buildings[i].footprint), rules), rules.minFloors,
                               rules.maxFloors);
    }
    pullNeighboursTogether(city, fromArea, rules, floors);
    for (std::size_t i = 0; i < count; ++i) {
        if (fromArea[i]) city.buildings[i].height_m = floors[i] * rules.metresPerFloor;
    }
}

const char* toString(HeightSource source) noexcept {
    switch (source) {
    case HeightSource::Measured: return "measured";
    case HeightSource::Levels: return "levels";
    case HeightSource::Rule: return "rule";
    case HeightSource::CadModel: return "cad";
    case HeightSource::CityGml: return "citygml";
    }
    return "rule";
}

}  // namespace cw::generalization
