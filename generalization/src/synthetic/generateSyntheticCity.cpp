// The embedded procedural city: a Berlin-like layout built in stages.
//
//  1. Skeleton: noisy concentric rings crossed by radials (motorway ring, trunk radials, primary and
//     secondary arterials). Every ring/radial crossing is one shared vertex, so arterial pieces meet
//     exactly; each piece between two junctions is one road feature.
//  2. Water: a winding river with an embankment road on each bank, and a lake with a shore road.
//  3. Districts: each face of the skeleton is a district with its own (rotated, sometimes warped)
//     street grid, clipped to the district and to dry land. Clipped street ends are inserted as
//     vertices into the road they end on, so every end lies exactly on another road.
//  4. Service lanes (cul-de-sacs and through lanes) top the road count up to the requested one;
//     merging street segments across junctions brings it down.
//  5. Buildings: footprints from per-district lot styles (perimeter blocks with courtyards, rows of
//     L/U shapes, detached houses, halls), accepted only where they clear every road by its buffer
//     width, stay out of water and overlap nothing (uniform grids keep this fast). Landmarks are
//     placed first; the count is calibrated, then trimmed to the exact target.
//
// All randomness comes from seeded local streams (never rand(), no global state, no unordered
// iteration), so one spec gives bit-identical output.
//
// This file plans the layout and runs the stages in order; each stage lives in its own file.

#include <cw/generalization/synthetic.h>

#include "CityBuilder.h"
#include "GlobalLandmarks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cw::generalization {

namespace synthetic {

CityLayout planLayout(const SyntheticCitySpec& spec) {
    CityLayout layout;
    const double buildings = std::max(50.0, static_cast<double>(spec.buildings));
    // ~58 m per sqrt(building) matches a compact town; big cities get relatively more parks,
    // forest and water, hence the extra growth above 5,000 buildings.
    const double diameter_m = 58.0 * std::sqrt(buildings) * std::max(1.0, std::pow(buildings / 5000.0, 0.13));
    layout.radius_m = diameter_m / 2.0;
    const double r = layout.radius_m;
    if (spec.fewArterials) {
        layout.rings = {{0.5, 5, "Innenring", 2, 4}, {1.0, 7, "Autobahnring", 0, 0}};
    } else if (r < 1200.0) {
        layout.rings = {{0.3, 5, "Innenring", 4, 6}, {1.0, 7, "Autobahnring", 0, 0}};
    } else if (r < 5000.0) {
        layout.rings = {{0.16, 5, "Innenring", 6, 6}, {0.5, 7, "Stadtautobahn", 6, 5}, {1.0, 4, "Außenring", 0, 0}};
    } else {
        layout.rings = {{0.07, 5, "Innenring", 8, 6},
                        {0.2, 5, "Mittelring", 8, 5},
                        {0.4, 7, "Stadtautobahn", 0, 0},
                        {0.65, 4, "Tangentialring", 16, 4},
                        {1.0, 4, "Außenring", 0, 0}};
    }
    layout.sampleStep_m = std::clamp(r / 80.0, 20.0, 100.0);
    layout.riverHalfWidth_m = std::clamp(0.0045 * r, 18.0, 45.0);
    layout.landmarks = buildings < 1000.0 ? 4 : (buildings < 20000.0 ? 9 : static_cast<int>(kGlobalLandmarks.size()));
    return layout;
}

CityModel CityBuilder::build() {
    CityModel city;
    city.frame.crs = "EPSG:32633";
    city.frame.origin = {391000.0, 5820000.0};

    buildSkeleton();
    m_inserts.assign(m_roads.size(), {});
    buildRiver();
    // The bank roads cut the districts they cross.
    for (Region& region : m_regions)
        for (int road : m_bankRoads) {
            const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(road)].line;
            for (std::size_t k = 0; k + 1 < line.size(); ++k)
                if (Box2::around(line[k], line[k + 1]).overlaps(region.bounds))
                    region.extraEdges.push_back({road, static_cast<int>(k)});
        }
    buildLake();
    m_skeletonRoads = static_cast<int>(m_roads.size());
    m_inserts.resize(m_roads.size());
    assignDistrictTypes();

    // Streets: scale the blocks so that the street count lands near the requested road count,
    // leaving a share for service lanes.
    const int targetRoads = std::max(m_spec.roadFeatures, 1);
    double blockScale = 1.0;
    for (int attempt = 0; attempt < 3; ++attempt) {
        buildGrids(blockScale);
        // A small town's streets are merged across junctions more often (whole streets as one
        // feature), so its blocks can stay town-sized within its road budget.
        const double wanted = (m_layout.radius_m < 5000.0 ? 1.2 : 0.7) * std::max(1, targetRoads - m_skeletonRoads);
        const double ratio = countGridFeatures() / wanted;
        if (std::abs(ratio - 1.0) < 0.15 || attempt == 2) break;
        blockScale *= std::clamp(std::sqrt(ratio), 0.6, 1.6);
    }
    emitStreets(targetRoads);
    applyInserts();
    splitRoadsToReach(targetRoads);
    buildIndexes();

    // Buildings: calibrate the lot widths, then trim the surplus to the exact count.
    // The count falls roughly as 1 / lot width; keep the best scale that reaches the target.
    const int targetBuildings = std::max(m_spec.buildings, 0);
    double lotScale = 1.0;
    double bestAbove = 0.0;  // the largest lot scale seen that reached the target
    constexpr int kAttempts = 5;
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
        placeBuildings(lotScale);
        const double count = static_cast<double>(m_buildings.size());
        if (count >= targetBuildings) bestAbove = std::max(bestAbove, lotScale);
        if (count >= targetBuildings && count <= 1.25 * targetBuildings) break;
        if (attempt + 2 == kAttempts && bestAbove > 0.0) {
            if (count < targetBuildings || lotScale != bestAbove) {
                lotScale = bestAbove;
                continue;
            }
            break;
        }
        if (attempt + 1 == kAttempts) break;
        lotScale *= std::clamp(count / (1.1 * targetBuildings), 0.5, 2.0);
        lotScale = std::max(lotScale, 0.25);
    }
    if (static_cast<int>(m_buildings.size()) > targetBuildings) {
        Random random(streamSeed(m_spec.seed, 9));
        std::vector<std::size_t> removable;
        for (std::size_t b = 0; b < m_buildings.size(); ++b)
            if (m_buildings[b].globalLandmark < 0) removable.push_back(b);
        random.shuffle(removable);
        const std::size_t surplus =
            std::min(removable.size(), m_buildings.size() - static_cast<std::size_t>(targetBuildings));
        std::vector<std::uint8_t> remove(m_buildings.size(), 0);
        for (std::size_t k = 0; k < surplus; ++k) remove[removable[k]] = 1;
        std::vector<PlacedBuilding> kept;
        kept.reserve(m_buildings.size() - surplus);
        for (std::size_t b = 0; b < m_buildings.size(); ++b)
            if (!remove[b]) kept.push_back(std::move(m_buildings[b]));
        m_buildings = std::move(kept);
    }

    city.buildings.reserve(m_buildings.size());
    for (std::size_t b = 0; b < m_buildings.size(); ++b) {
        Building building;
        building.sourceId = "synthetic:b" + std::to_string(b + 1);
        const PlacedBuilding& placed = m_buildings[b];
        const auto first = m_points.begin() + placed.first;
        building.footprint.outer.assign(first, first + placed.outerCount);
        if (placed.holeCount > 0)
            building.footprint.holes.emplace_back(first + placed.outerCount,
                                                  first + placed.outerCount + placed.holeCount);
        building.heightSource = HeightSource::Measured;
        city.buildings.push_back(std::move(building));
    }
    assignHeights(city);

    city.roads.reserve(m_roads.size());
    for (std::size_t r = 0; r < m_roads.size(); ++r)
        city.roads.push_back(
            {"synthetic:r" + std::to_string(r + 1), m_roads[r].name, m_roads[r].line, m_roads[r].weight});
    city.water.push_back({"synthetic:w1", m_riverArea});
    if (!m_lakeArea.outer.empty()) city.water.push_back({"synthetic:w2", m_lakeArea});
    return city;
}

}  // namespace synthetic

std::optional<SyntheticCitySpec> syntheticCityPreset(std::string_view name) {
    if (name == "tiny") return SyntheticCitySpec{300, 100, 0x7469u};
    if (name == "small") return SyntheticCitySpec{5000, 1100, 0x736d616cu};
    if (name == "berlin") return SyntheticCitySpec{62000, 13000, 0xbe71u};
    if (name == "superblocks") return SyntheticCitySpec{62000, 13000, 0x5b10c5u, true};
    return std::nullopt;
}

CityModel generateSyntheticCity(const SyntheticCitySpec& spec) { return synthetic::CityBuilder(spec).build(); }

}  // namespace cw::generalization
