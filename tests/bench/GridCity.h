#pragma once
// A deterministic grid city of Berlin's size (seed §6.1: ~62k buildings, ~13k road features) for
// the benchmarks: street blocks of 100 m, a weight hierarchy of streets, a dead-end service road
// into every block, a ring of buildings along each block's edge and one CAD-like tall landmark
// per 40 blocks.

#include <cw/generalization/CityModel.h>

#include <random>
#include <string>

namespace cw::bench {

inline generalization::CityModel makeGridCity(int blocksPerSide = 62, int buildingsPerSide = 4) {
    using namespace cw::generalization;
    constexpr double kBlock_m = 100.0;
    CityModel city;
    std::mt19937 random(12345);
    std::uniform_real_distribution<double> height(8.0, 22.0);
    std::uniform_real_distribution<double> jitter(-1.5, 1.5);
    const double origin = -0.5 * blocksPerSide * kBlock_m;
    auto weightOfLine = [](int line) { return line % 10 == 0 ? 5 : line % 5 == 0 ? 4 : line % 2 == 0 ? 3 : 2; };
    for (int line = 0; line <= blocksPerSide; ++line)
        for (int step = 0; step < blocksPerSide; ++step) {
            const double fixed = origin + line * kBlock_m;
            const double a = origin + step * kBlock_m;
            const double b = a + kBlock_m;
            // Each street edge is its own feature with a midpoint, as OSM ways split at junctions.
            city.roads.push_back({"h" + std::to_string(line) + "_" + std::to_string(step), "",
                                  {{a, fixed}, {0.5 * (a + b), fixed + 0.3}, {b, fixed}}, weightOfLine(line)});
            city.roads.push_back({"v" + std::to_string(line) + "_" + std::to_string(step), "",
                                  {{fixed, a}, {fixed - 0.3, 0.5 * (a + b)}, {fixed, b}}, weightOfLine(line)});
        }
    for (int by = 0; by < blocksPerSide; ++by)
        for (int bx = 0; bx < blocksPerSide; ++bx) {
            const double x0 = origin + bx * kBlock_m;
            const double y0 = origin + by * kBlock_m;
            city.roads.push_back({"s" + std::to_string(bx) + "_" + std::to_string(by), "",
                                  {{x0 + 50.0, y0}, {x0 + 50.0, y0 + 30.0}}, 1});
            // buildingsPerSide buildings on each of the block's four sides, 10 m in from the kerb.
            const double step = (kBlock_m - 30.0) / buildingsPerSide;
            for (int side = 0; side < 4; ++side)
                for (int i = 0; i < buildingsPerSide; ++i) {
                    const double along = 15.0 + i * step + jitter(random);
                    double cx = 0.0, cy = 0.0;
                    switch (side) {
                        case 0: cx = x0 + along; cy = y0 + 18.0; break;
                        case 1: cx = x0 + 82.0; cy = y0 + along; break;
                        case 2: cx = x0 + kBlock_m - along; cy = y0 + 82.0; break;
                        default: cx = x0 + 18.0; cy = y0 + kBlock_m - along; break;
                    }
                    if (side == 0 && std::abs(cx - (x0 + 50.0)) < 8.0) cx += 10.0;  // keep off the service road
                    const double hw = 0.45 * step, hd = 6.0;
                    Building building;
                    building.sourceId = std::to_string(city.buildings.size());
                    building.sourceId.insert(0, 1, 'b');  // not "b" + ...: GCC 12 warns falsely (-Wrestrict)
                    building.footprint.outer = {{cx - hw, cy - hd}, {cx + hw, cy - hd}, {cx + hw, cy + hd}, {cx - hw, cy + hd}};
                    building.height_m = height(random);
                    if ((bx * 7 + by * 13) % 40 == 0 && side == 1 && i == 1) building.height_m = 60.0 + bx + by;
                    city.buildings.push_back(std::move(building));
                }
        }
    WaterArea lake;
    lake.sourceId = "lake";
    lake.area.outer = {{origin + 310.0, origin + 310.0}, {origin + 690.0, origin + 320.0}, {origin + 650.0, origin + 580.0}, {origin + 330.0, origin + 620.0}};
    city.water.push_back(lake);
    return city;
}

}  // namespace cw::bench
