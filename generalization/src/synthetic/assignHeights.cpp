// Heights: one mean per building group (a block's buildings look alike) with a little jitter, the
// named landmarks' real heights, and now and then a local landmark (church, chimney, high-rise).

#include "CityBuilder.h"
#include "GlobalLandmarks.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace cw::generalization::synthetic {

namespace {

constexpr std::array<const char*, 12> kChurchNames{"St.-Nikolai-Kirche",  "St.-Marien-Kirche", "Zionskirche",
                                                   "Gethsemanekirche",    "Emmauskirche",      "Heilig-Kreuz-Kirche",
                                                   "Passionskirche",      "Lutherkirche",      "Paul-Gerhardt-Kirche",
                                                   "St.-Matthias-Kirche", "Auenkirche",        "Dorfkirche"};

}  // namespace

void CityBuilder::assignHeights(CityModel& city) const {
    Random random(streamSeed(m_spec.seed, 8));
    struct Range {
        double low, high, jitter;
    };
    auto range = [](District type) {
        switch (type) {
        case District::Centre:
            return Range{18.0, 25.0, 1.5};
        case District::Suburb:
            return Range{4.0, 9.0, 2.5};
        case District::Industrial:
            return Range{6.0, 12.0, 2.5};
        default:
            return Range{8.0, 15.0, 1.5};
        }
    };
    std::vector<double> groupMean(m_groups.size());
    for (std::size_t g = 0; g < m_groups.size(); ++g) {
        const Range r = range(m_groups[g].type);
        groupMean[g] = random.uniform(r.low + 1.0, r.high - 1.0);
    }
    std::vector<std::vector<std::size_t>> members(m_groups.size());
    for (std::size_t b = 0; b < city.buildings.size(); ++b) {
        Building& building = city.buildings[b];
        const PlacedBuilding& placed = m_buildings[b];
        if (placed.globalLandmark >= 0) {
            building.height_m = kGlobalLandmarks[static_cast<std::size_t>(placed.globalLandmark)].height_m;
            building.name = kGlobalLandmarks[static_cast<std::size_t>(placed.globalLandmark)].name;
            continue;
        }
        const std::size_t g = static_cast<std::size_t>(placed.group);
        const Range r = range(m_groups[g].type);
        building.height_m = std::clamp(groupMean[g] + random.uniform(-r.jitter, r.jitter), r.low, r.high);
        members[g].push_back(b);
    }
    // Local landmarks: now and then one building of a block stands far above its neighbours (a
    // church tower, a chimney, a high-rise), so every cell can have one and the hierarchy has
    // candidates all over the city.
    int churches = 0;
    for (std::size_t g = 0; g < m_groups.size(); ++g) {
        if (members[g].size() < 6) continue;
        const District type = m_groups[g].type;
        const double chance = type == District::Industrial ? 0.12 : (type == District::Suburb ? 0.05 : 0.08);
        if (!random.chance(chance)) continue;
        const std::size_t b =
            members[g][static_cast<std::size_t>(random.uniformInt(0, static_cast<int>(members[g].size()) - 1))];
        Building& building = city.buildings[b];
        const double pick = random.uniform();
        if (type == District::Industrial) {
            building.height_m = random.uniform(35.0, 60.0);
            building.name = pick < 0.5 ? "Schornstein" : "Silo";
        } else if (pick < 0.5) {
            building.height_m = random.uniform(45.0, 75.0);
            building.name = kChurchNames[static_cast<std::size_t>(churches++) % kChurchNames.size()];
        } else {
            building.height_m = groupMean[g] * random.uniform(2.5, 4.0);
            building.name = "Hochhaus";
        }
    }
}

}  // namespace cw::generalization::synthetic
