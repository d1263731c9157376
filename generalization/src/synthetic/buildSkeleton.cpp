// Stage 1, the skeleton: noisy concentric rings crossed by radials. Every ring/radial crossing is
// one shared vertex, so arterial pieces meet exactly; the faces between them become the districts,
// each given a type (centre, residential, suburb, industrial, park, forest) by its distance out.

#include <cw/core/Angles.h>
#include "CityBuilder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace cw::generalization::synthetic {

namespace {

constexpr std::array<const char*, 8> kTrunkNames{"Frankfurter Allee", "Prenzlauer Allee", "Schönhauser Allee",
                                                 "Müllerstraße",      "Heerstraße",       "Potsdamer Straße",
                                                 "Karl-Marx-Straße",  "Adlergestell"};
constexpr std::array<const char*, 8> kPrimaryRadialNames{
    "Landsberger Allee", "Greifswalder Straße",   "Seestraße",      "Kaiserdamm", "Hauptstraße",
    "Hermannstraße",     "Köpenicker Landstraße", "Bernauer Straße"};

}  // namespace

// ------------------------------------------------------------------------------------------------
// Skeleton: rings and radials

void CityBuilder::buildSkeleton() {
    Random random(streamSeed(m_spec.seed, 1));
    const double cityRadius_m = m_layout.radius_m;
    m_riverAngle_rad = random.uniform(-0.3, 0.3);

    struct RingShape {
        double radius_m;
        std::array<double, 3> amplitude;
        std::array<double, 3> phase;
    };
    struct Radial {
        double angle_rad;
        double wiggle_rad;
        double wave_m;
        double phase;
        int startRing;
        int weight;
        std::string name;
    };
    const std::vector<RingPlan>& plans = m_layout.rings;
    const int ringCount = static_cast<int>(plans.size());
    std::vector<RingShape> rings;
    for (const RingPlan& plan : plans) {
        RingShape ring{plan.fraction * cityRadius_m, {}, {}};
        for (int h = 0; h < 3; ++h) {
            ring.amplitude[static_cast<std::size_t>(h)] = random.uniform(0.005, 0.025);
            ring.phase[static_cast<std::size_t>(h)] = random.uniform(0.0, 2.0 * std::numbers::pi);
        }
        rings.push_back(ring);
    }
    auto ringRadius = [&](int k, double angle) {
        const RingShape& ring = rings[static_cast<std::size_t>(k)];
        constexpr std::array<double, 3> kHarmonics{2.0, 3.0, 5.0};
        double factor = 1.0;
        for (std::size_t h = 0; h < 3; ++h)
            factor += ring.amplitude[h] * std::sin(kHarmonics[h] * angle + ring.phase[h]);
        return ring.radius_m * factor;
    };

    // Radials, sorted by angle; later rings insert new radials into the gaps.
    std::vector<Radial> radials;
    int trunkNames = 0;
    int primaryNames = 0;
    for (int k = 0; k < ringCount; ++k) {
        const RingPlan& plan = plans[static_cast<std::size_t>(k)];
        if (plan.newRadials == 0) continue;
        std::vector<double> angles;
        if (radials.empty()) {
            const double step = 2.0 * std::numbers::pi / plan.newRadials;
            // Offset half a step from the river so that no radial runs along it.
            for (int n = 0; n < plan.newRadials; ++n)
                angles.push_back(m_riverAngle_rad + step * (n + 0.5) + random.uniform(-0.12, 0.12) * step);
        } else {
            const int perGap = std::max(1, plan.newRadials / static_cast<int>(radials.size()));
            for (std::size_t n = 0; n < radials.size(); ++n) {
                const double from = radials[n].angle_rad;
                const double to = n + 1 < radials.size() ? radials[n + 1].angle_rad : radials[0].angle_rad + 2.0 * std::numbers::pi;
                for (int m = 0; m < perGap; ++m)
                    angles.push_back(from + (to - from) * ((m + 1.0) / (perGap + 1.0) + random.uniform(-0.08, 0.08)));
            }
        }
        for (double angle : angles) {
            Radial radial{angle, 0.0, 0.0, 0.0, k, plan.newRadialWeight, {}};
            if (plan.newRadialWeight == 6)
                radial.name = kTrunkNames[static_cast<std::size_t>(trunkNames++) % kTrunkNames.size()];
            else if (plan.newRadialWeight == 5)
                radial.name =
                    kPrimaryRadialNames[static_cast<std::size_t>(primaryNames++) % kPrimaryRadialNames.size()];
            else
                radial.name = streetName(random);
            radials.push_back(radial);
        }
        std::sort(radials.begin(), radials.end(),
                  [](const Radial& a, const Radial& b) { return a.angle_rad < b.angle_rad; });
    }
    // Gentle bends: far less than the gap to the neighbouring radials, over long wavelengths.
    const double wiggle = std::min(0.1 * 2.0 * std::numbers::pi / static_cast<double>(radials.size()), 0.04);
    for (Radial& radial : radials) {
        radial.wiggle_rad = random.uniform(0.3, 1.0) * wiggle;
        radial.wave_m = random.uniform(0.5, 0.9) * cityRadius_m;
        radial.phase = random.uniform(0.0, 2.0 * std::numbers::pi);
    }
    auto radialAngle = [&](const Radial& radial, double radius_m) {
        return radial.angle_rad + radial.wiggle_rad * std::sin(2.0 * std::numbers::pi * radius_m / radial.wave_m + radial.phase);
    };
    // The motorway ring and one trunk radial that continues as a motorway out of town (an A115).
    int motorwayRing = -1;
    for (int k = 0; k < ringCount; ++k)
        if (plans[static_cast<std::size_t>(k)].weight == 7) motorwayRing = k;
    int motorwaySpur = -1;
    double bestSpur = 1e9;
    for (std::size_t n = 0; n < radials.size(); ++n) {
        if (radials[n].weight != 6) continue;
        const double off = std::abs(std::remainder(radials[n].angle_rad - radiansFromDegrees(225.0), 2.0 * std::numbers::pi));
        if (off < bestSpur) {
            bestSpur = off;
            motorwaySpur = static_cast<int>(n);
        }
    }

    // Crossings: ring k meets radial n (when the radial reaches that ring) at one shared point.
    const std::size_t radialCount = radials.size();
    std::vector<std::vector<Point2>> crossing(static_cast<std::size_t>(ringCount), std::vector<Point2>(radialCount));
    std::vector<std::vector<double>> crossingAngle(static_cast<std::size_t>(ringCount),
                                                   std::vector<double>(radialCount));
    for (int k = 0; k < ringCount; ++k)
        for (std::size_t n = 0; n < radialCount; ++n) {
            if (radials[n].startRing > k) continue;
            double radius = rings[static_cast<std::size_t>(k)].radius_m;
            for (int iteration = 0; iteration < 30; ++iteration)
                radius = ringRadius(k, radialAngle(radials[n], radius));
            const double angle = radialAngle(radials[n], radius);
            crossingAngle[static_cast<std::size_t>(k)][n] = angle;
            crossing[static_cast<std::size_t>(k)][n] = polar(radius, angle);
        }

    const double step_m = m_layout.sampleStep_m;
    // Ring arcs: ringArc[k][m] runs from the m-th radial touching ring k to the next one.
    std::vector<std::vector<int>> touching(static_cast<std::size_t>(ringCount));
    std::vector<std::vector<int>> ringArc(static_cast<std::size_t>(ringCount));
    for (int k = 0; k < ringCount; ++k) {
        for (std::size_t n = 0; n < radialCount; ++n)
            if (radials[n].startRing <= k) touching[static_cast<std::size_t>(k)].push_back(static_cast<int>(n));
        const std::vector<int>& touch = touching[static_cast<std::size_t>(k)];
        const RingPlan& plan = plans[static_cast<std::size_t>(k)];
        for (std::size_t m = 0; m < touch.size(); ++m) {
            const std::size_t from = static_cast<std::size_t>(touch[m]);
            const std::size_t to = static_cast<std::size_t>(touch[(m + 1) % touch.size()]);
            const double a0 = crossingAngle[static_cast<std::size_t>(k)][from];
            double a1 = crossingAngle[static_cast<std::size_t>(k)][to];
            if (m + 1 == touch.size()) a1 += 2.0 * std::numbers::pi;
            const double arc_m = (a1 - a0) * rings[static_cast<std::size_t>(k)].radius_m;
            const int pieces = std::max(2, static_cast<int>(std::ceil(arc_m / step_m)));
            std::vector<Point2> line{crossing[static_cast<std::size_t>(k)][from]};
            for (int p = 1; p < pieces; ++p) {
                const double angle = a0 + (a1 - a0) * p / pieces;
                line.push_back(polar(ringRadius(k, angle), angle));
            }
            line.push_back(crossing[static_cast<std::size_t>(k)][to]);
            ringArc[static_cast<std::size_t>(k)].push_back(addRoad(std::move(line), plan.weight, plan.name));
        }
    }
    // Radial pieces between consecutive rings, plus the exits beyond the outer ring for trunk roads.
    std::vector<std::vector<int>> radialPiece(radialCount, std::vector<int>(static_cast<std::size_t>(ringCount), -1));
    for (std::size_t n = 0; n < radialCount; ++n) {
        const Radial& radial = radials[n];
        for (int k = radial.startRing; k < ringCount; ++k) {
            const bool exit = k + 1 == ringCount;
            if (exit && radial.weight != 6) continue;
            const Point2 from = crossing[static_cast<std::size_t>(k)][n];
            const double r0 = length(from);
            const double r1 = exit ? cityRadius_m * 1.08 : length(crossing[static_cast<std::size_t>(k) + 1][n]);
            const int pieces = std::max(2, static_cast<int>(std::ceil((r1 - r0) / step_m)));
            std::vector<Point2> line{from};
            for (int p = 1; p < pieces; ++p) {
                const double radius = r0 + (r1 - r0) * p / pieces;
                line.push_back(polar(radius, radialAngle(radial, radius)));
            }
            line.push_back(exit ? polar(r1, radialAngle(radial, r1)) : crossing[static_cast<std::size_t>(k) + 1][n]);
            const bool motorway = static_cast<int>(n) == motorwaySpur && motorwayRing >= 0 && k >= motorwayRing;
            radialPiece[n][static_cast<std::size_t>(k)] =
                addRoad(std::move(line), motorway ? 7 : radial.weight, motorway ? "A115" : radial.name);
        }
    }

    // Regions: the disc inside the first ring, then the sectors of each annulus.
    auto append = [&](Region& region, int road, bool reversed) {
        const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(road)].line;
        const int segments = static_cast<int>(line.size()) - 1;
        if (region.polygon.empty()) region.polygon.push_back(reversed ? line.back() : line.front());
        for (int m = 1; m <= segments; ++m) {
            const int index = reversed ? segments - m : m;
            region.polygon.push_back(line[static_cast<std::size_t>(index)]);
            region.edges.push_back({road, reversed ? segments - m : m - 1});
        }
    };
    auto finish = [&](Region& region) {
        region.polygon.pop_back();  // equal to the first vertex: the ring closes itself
        for (const Point2& p : region.polygon) region.bounds.add(p);
        region.locator = RingLocator(region.polygon);
        m_regions.push_back(std::move(region));
    };
    {
        Region centre;
        for (int road : ringArc[0]) append(centre, road, false);
        centre.type = District::Centre;
        centre.midRadius_m = 0.0;
        finish(centre);
    }
    for (int k = 0; k + 1 < ringCount; ++k) {
        const std::vector<int>& inner = touching[static_cast<std::size_t>(k)];
        const std::vector<int>& outer = touching[static_cast<std::size_t>(k) + 1];
        for (std::size_t m = 0; m < inner.size(); ++m) {
            const int from = inner[m];
            const int to = inner[(m + 1) % inner.size()];
            Region region;
            append(region, ringArc[static_cast<std::size_t>(k)][m], false);
            append(region, radialPiece[static_cast<std::size_t>(to)][static_cast<std::size_t>(k)], false);
            // Outer arcs from `to` back to `from`, walking the outer ring's touching radials backwards.
            const auto toPosition = static_cast<std::size_t>(std::find(outer.begin(), outer.end(), to) - outer.begin());
            const auto fromPosition =
                static_cast<std::size_t>(std::find(outer.begin(), outer.end(), from) - outer.begin());
            std::size_t position = toPosition;
            while (position != fromPosition) {
                position = (position + outer.size() - 1) % outer.size();
                append(region, ringArc[static_cast<std::size_t>(k) + 1][position], true);
            }
            append(region, radialPiece[static_cast<std::size_t>(from)][static_cast<std::size_t>(k)], true);
            double a0 = crossingAngle[static_cast<std::size_t>(k)][static_cast<std::size_t>(from)];
            double a1 = crossingAngle[static_cast<std::size_t>(k)][static_cast<std::size_t>(to)];
            if (a1 < a0) a1 += 2.0 * std::numbers::pi;
            region.midAngle_rad = (a0 + a1) / 2.0;
            region.midRadius_m =
                0.5 * (rings[static_cast<std::size_t>(k)].radius_m + rings[static_cast<std::size_t>(k) + 1].radius_m);
            finish(region);
        }
    }
    // The city outline: the outer ring.
    Region city;
    for (int road : ringArc[static_cast<std::size_t>(ringCount) - 1]) append(city, road, false);
    city.polygon.pop_back();
    m_cityRing = city.polygon;
    m_cityEdges = city.edges;
    m_cityLocator = RingLocator(m_cityRing);
}

// ------------------------------------------------------------------------------------------------
// Districts

void CityBuilder::assignDistrictTypes() {
    Random random(streamSeed(m_spec.seed, 4));
    const double cityRadius_m = m_layout.radius_m;
    int parks = 0;
    int industrial = 0;
    for (std::size_t r = 1; r < m_regions.size(); ++r) {
        Region& region = m_regions[r];
        const double draw = random.uniform();
        if (region.hasLake) continue;
        // Position on the urban gradient; a small town is all inner city and first suburbs.
        const double f = region.midRadius_m / cityRadius_m * std::sqrt(std::min(1.0, cityRadius_m / 3000.0));
        auto pick = [&](std::initializer_list<std::pair<District, double>> table) {
            double sum = 0.0;
            for (const auto& [type, share] : table) {
                sum += share;
                if (draw < sum) return type;
            }
            return table.begin()->first;
        };
        if (f < 0.15)
            region.type = pick({{District::Centre, 0.85}, {District::Park, 0.15}});
        else if (f < 0.3)
            region.type = pick({{District::Residential, 0.45},
                                {District::Centre, 0.35},
                                {District::Industrial, 0.1},
                                {District::Park, 0.1}});
        else if (f < 0.55)
            region.type = pick({{District::Residential, 0.5},
                                {District::Suburb, 0.2},
                                {District::Industrial, 0.2},
                                {District::Park, 0.1}});
        else
            region.type = pick({{District::Suburb, 0.45},
                                {District::Forest, 0.25},
                                {District::Industrial, 0.12},
                                {District::Park, 0.1},
                                {District::Residential, 0.08}});
        parks += region.type == District::Park;
        industrial += region.type == District::Industrial;
    }
    // Every city gets at least one park edge and one industrial estate: the sparse cells that the
    // generalization has to handle (buildings along one edge of a big cell).
    auto convert = [&](District type) {
        for (std::size_t r = m_regions.size() - 1; r >= 1; --r) {
            Region& region = m_regions[r];
            if (!region.hasLake && (region.type == District::Suburb || region.type == District::Residential)) {
                region.type = type;
                return;
            }
        }
    };
    if (parks == 0) convert(District::Park);
    if (industrial == 0) convert(District::Industrial);
}

}  // namespace cw::generalization::synthetic
