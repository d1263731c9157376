// Stage 2, water: a winding river across the city with an embankment road on each bank, and a lake
// with a shore road in the outer district that has the most room. The bank and shore roads cut
// the districts they cross, so street grids are clipped against them too.

#include "CityBuilder.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace cw::generalization::synthetic {

void CityBuilder::buildRiver() {
    Random random(streamSeed(m_spec.seed, 2));
    const double cityRadius_m = m_layout.radius_m;
    const Point2 direction = polar(1.0, m_riverAngle_rad);
    const Point2 side = perpLeft(direction);
    const double wave1_m = std::max(0.7 * cityRadius_m, 1500.0);
    const double wave2_m = std::max(0.23 * cityRadius_m, 1200.0);
    const double amplitude1_m = 0.06 * cityRadius_m;
    const double amplitude2_m = 0.02 * cityRadius_m;
    const double phase1 = random.uniform(0.0, 2.0 * std::numbers::pi);
    const double phase2 = random.uniform(0.0, 2.0 * std::numbers::pi);
    const double shift_m = random.uniform(-0.04, 0.04) * cityRadius_m;
    const double extent_m = 1.2 * cityRadius_m;
    const double step_m = std::min(m_layout.sampleStep_m, 40.0);
    const int samples = static_cast<int>(std::ceil(2.0 * extent_m / step_m));
    for (int k = 0; k <= samples; ++k) {
        const double s = -extent_m + 2.0 * extent_m * k / samples;
        const double offset = shift_m + amplitude1_m * std::sin(2.0 * std::numbers::pi * s / wave1_m + phase1) +
                              amplitude2_m * std::sin(2.0 * std::numbers::pi * s / wave2_m + phase2);
        m_riverCentre.push_back(s * direction + offset * side);
    }
    // Offsets along the averaged vertex normals; the bends are far wider than the river.
    auto offsetLine = [&](double distance_m) {
        std::vector<Point2> line;
        for (std::size_t k = 0; k < m_riverCentre.size(); ++k) {
            const Point2 before = m_riverCentre[k > 0 ? k - 1 : k];
            const Point2 after = m_riverCentre[k + 1 < m_riverCentre.size() ? k + 1 : k];
            line.push_back(m_riverCentre[k] + distance_m * perpLeft(normalized(after - before)));
        }
        return line;
    };
    const double halfWidth_m = m_layout.riverHalfWidth_m;
    const std::vector<Point2> left = offsetLine(halfWidth_m);
    const std::vector<Point2> right = offsetLine(-halfWidth_m);
    m_riverArea.outer = right;
    m_riverArea.outer.insert(m_riverArea.outer.end(), left.rbegin(), left.rend());  // counter-clockwise
    const double bank_m = halfWidth_m + m_layout.bankGap_m;
    const std::vector<Point2> north = offsetLine(bank_m);
    const std::vector<Point2> south = offsetLine(-bank_m);
    m_riverCorridor = south;
    m_riverCorridor.insert(m_riverCorridor.end(), north.rbegin(), north.rend());
    m_corridorLocator = RingLocator(m_riverCorridor);

    // The bank roads inside the city, cut into pieces of about a kilometre; their ends are
    // inserted into the outer ring so they meet it exactly.
    Region cityRegion;
    cityRegion.polygon = m_cityRing;
    cityRegion.edges = m_cityEdges;
    for (const Point2& p : m_cityRing) cityRegion.bounds.add(p);
    cityRegion.locator = m_cityLocator;
    for (int bankSide = 0; bankSide < 2; ++bankSide) {
        const std::vector<Point2>& bank = bankSide == 0 ? north : south;
        for (const Interval& interval : clip(bank, cityRegion, false)) {
            std::vector<Point2> line{interval.start.point};
            for (int k = static_cast<int>(std::floor(interval.start.param)) + 1;
                 k <= static_cast<int>(std::floor(interval.end.param)); ++k)
                line.push_back(bank[static_cast<std::size_t>(k)]);
            line.push_back(interval.end.point);
            for (const ClipEnd* end : {&interval.start, &interval.end})
                if (end->ref.road >= 0)
                    m_inserts[static_cast<std::size_t>(end->ref.road)].push_back(
                        {end->ref.segment, end->s, end->point});
            const std::size_t perPiece = std::max<std::size_t>(4, static_cast<std::size_t>(1000.0 / step_m));
            for (std::size_t first = 0; first + 1 < line.size(); first += perPiece) {
                const std::size_t last = std::min(line.size() - 1, first + perPiece);
                std::vector<Point2> piece(line.begin() + static_cast<std::ptrdiff_t>(first),
                                          line.begin() + static_cast<std::ptrdiff_t>(last) + 1);
                m_bankRoads.push_back(addRoad(std::move(piece), 4, bankSide == 0 ? "Nordufer" : "Südufer"));
            }
        }
    }
}

void CityBuilder::buildLake() {
    Random random(streamSeed(m_spec.seed, 3));
    // The outer-annulus district farthest from the river, the lake centred at its middle.
    const double cityRadius_m = m_layout.radius_m;
    const double outerRadius_m = m_layout.rings[m_layout.rings.size() - 2].fraction * cityRadius_m;
    int best = -1;
    double bestRoom = 0.0;
    Point2 bestCentre{0.0};
    for (std::size_t r = 1; r < m_regions.size(); ++r) {
        const Region& region = m_regions[r];
        if (region.midRadius_m < outerRadius_m) continue;
        const Point2 centre = polar(region.midRadius_m, region.midAngle_rad);
        double room = 1e18;
        for (std::size_t k = 0; k < region.polygon.size(); ++k)
            room = std::min(
                room, geometry::distanceToSegment(centre, region.polygon[k], region.polygon[(k + 1) % region.polygon.size()]));
        for (const EdgeRef& edge : region.extraEdges) {
            const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(edge.road)].line;
            room = std::min(room, geometry::distanceToSegment(centre, line[static_cast<std::size_t>(edge.segment)],
                                                       line[static_cast<std::size_t>(edge.segment) + 1]));
        }
        if (!region.locator.contains(centre)) continue;
        if (room > bestRoom) {
            bestRoom = room;
            best = static_cast<int>(r);
            bestCentre = centre;
        }
    }
    if (best < 0) return;
    constexpr double kShapeFactor = 1.22;  // 1 + the harmonics' amplitudes below
    const double shoreGap_m = 18.0;
    const double radius_m = std::min((bestRoom - shoreGap_m - 60.0) / kShapeFactor, 0.12 * cityRadius_m);
    if (radius_m < 30.0) return;
    const double phase2 = random.uniform(0.0, 2.0 * std::numbers::pi);
    const double phase3 = random.uniform(0.0, 2.0 * std::numbers::pi);
    auto lakeRadius = [&](double angle) {
        return radius_m * (1.0 + 0.15 * std::sin(2.0 * angle + phase2) + 0.07 * std::sin(3.0 * angle + phase3));
    };
    constexpr int kVertices = 64;
    for (int k = 0; k < kVertices; ++k) {
        const double angle = 2.0 * std::numbers::pi * k / kVertices;
        m_lakeArea.outer.push_back(bestCentre + polar(lakeRadius(angle), angle));
        m_lakeShore.push_back(bestCentre + polar(lakeRadius(angle) + shoreGap_m, angle));
    }
    m_lakeCentre = bestCentre;
    m_lakeLocator = RingLocator(m_lakeArea.outer);
    m_lakeShoreLocator = RingLocator(m_lakeShore);
    m_lakeMaxRadius_m = radius_m * kShapeFactor;
    Region& region = m_regions[static_cast<std::size_t>(best)];
    region.hasLake = true;
    region.type = District::Suburb;
    constexpr int kPieces = 4;
    for (int piece = 0; piece < kPieces; ++piece) {
        std::vector<Point2> line;
        for (int k = piece * kVertices / kPieces; k <= (piece + 1) * kVertices / kPieces; ++k)
            line.push_back(m_lakeShore[static_cast<std::size_t>(k % kVertices)]);
        const int road = addRoad(std::move(line), 3, "Seeufer");
        m_shoreRoads.push_back(road);
        for (int segment = 0; segment < kVertices / kPieces; ++segment) region.extraEdges.push_back({road, segment});
    }
}

}  // namespace cw::generalization::synthetic
