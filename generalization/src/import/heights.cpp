// Road weight classes for OSM highways and the rule that fills in missing building heights.

#include <cw/generalization/import.h>
#include <cw/generalization/polygon.h>

#include "ClipperConvert.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <unordered_map>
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

// The rule, in order:
//   1. Neighbours: if at least kMinNeighbours buildings with a Measured or Levels height stand
//      within kNeighbourRadius_m (footprint centroid to centroid), take their median. A street's
//      buildings are usually of a kind, so this is the best guess where the data has heights nearby.
//   2. Footprint area: sheds and garages (< 50 m^2) get 3 m, houses (< 200 m^2) 2 floors, blocks
//      (< 1000 m^2) 4 floors, larger footprints 5 floors, at kMetresPerFloor.
// Only Measured and Levels heights count as neighbours, never other rule results, so the result
// does not depend on the order of the buildings.
constexpr double kNeighbourRadius_m = 100.0;
constexpr std::size_t kMinNeighbours = 3;
constexpr double kMetresPerFloor = 3.0;

double heightFromArea_m(double area_m2) {
    if (area_m2 < 50.0) return 3.0;
    if (area_m2 < 200.0) return 2.0 * kMetresPerFloor;
    if (area_m2 < 1000.0) return 4.0 * kMetresPerFloor;
    return 5.0 * kMetresPerFloor;
}

std::int64_t cellKey(std::int64_t cx, std::int64_t cy) { return (cx << 32) ^ (cy & 0xffffffff); }

}  // namespace

void assignMissingHeights(CityModel& city) {
    const std::size_t count = city.buildings.size();
    std::vector<Point2> centroids(count);
    // A grid of kNeighbourRadius_m cells over the buildings with known heights: a query looks at
    // the 3 x 3 cells around its own, so one pass is O(n) for any realistic density.
    std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
    bool anyMissing = false;
    for (std::size_t i = 0; i < count; ++i) {
        const Building& building = city.buildings[i];
        const bool known = building.heightSource == HeightSource::Measured || building.heightSource == HeightSource::Levels;
        if (!known && building.heightSource == HeightSource::CadModel) continue;
        centroids[i] = centroidOf(building.footprint);
        if (known) {
            if (!(building.height_m > 0.0)) continue;
            const auto cx = static_cast<std::int64_t>(std::floor(centroids[i].x / kNeighbourRadius_m));
            const auto cy = static_cast<std::int64_t>(std::floor(centroids[i].y / kNeighbourRadius_m));
            grid[cellKey(cx, cy)].push_back(static_cast<std::uint32_t>(i));
        } else {
            anyMissing = true;
        }
    }
    if (!anyMissing) return;

    std::vector<double> neighbourHeights;
    constexpr double kRadiusSquared = kNeighbourRadius_m * kNeighbourRadius_m;
    for (std::size_t i = 0; i < count; ++i) {
        Building& building = city.buildings[i];
        // A rule building that already has a height (a synthetic city's, or one assigned by an
        // earlier call) keeps it, so the function is idempotent.
        if (building.heightSource != HeightSource::Rule || building.height_m > 0.0) continue;
        neighbourHeights.clear();
        const Point2 centre = centroids[i];
        const auto cx = static_cast<std::int64_t>(std::floor(centre.x / kNeighbourRadius_m));
        const auto cy = static_cast<std::int64_t>(std::floor(centre.y / kNeighbourRadius_m));
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
            for (std::int64_t dx = -1; dx <= 1; ++dx) {
                const auto found = grid.find(cellKey(cx + dx, cy + dy));
                if (found == grid.end()) continue;
                for (const std::uint32_t other : found->second) {
                    const Point2 offset = centroids[other] - centre;
                    if (offset.x * offset.x + offset.y * offset.y <= kRadiusSquared) {
                        neighbourHeights.push_back(city.buildings[other].height_m);
                    }
                }
            }
        }
        if (neighbourHeights.size() >= kMinNeighbours) {
            // The median; the upper one of the middle pair for even counts, which keeps it a real height.
            const auto middle = neighbourHeights.begin() + static_cast<std::ptrdiff_t>(neighbourHeights.size() / 2);
            std::nth_element(neighbourHeights.begin(), middle, neighbourHeights.end());
            building.height_m = *middle;
        } else {
            building.height_m = heightFromArea_m(area_m2(building.footprint));
        }
    }
}

}  // namespace cw::generalization
