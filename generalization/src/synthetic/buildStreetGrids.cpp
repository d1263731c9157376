// Stage 3, street grids: each built-up district gets its own rotated, sometimes warped grid, clipped
// to the district and to dry land. Clipped ends are computed on the boundary road they end on (and
// later inserted there as vertices), so every street end lies exactly on another road.

#include "CityBuilder.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <utility>
#include <vector>

namespace cw::generalization::synthetic {

bool CityBuilder::onLand(const Region& region, Point2 p) const {
    if (!region.locator.contains(p)) return false;
    if (m_corridorLocator.contains(p)) return false;
    if (region.hasLake && m_lakeShoreLocator.contains(p)) return false;
    return true;
}

std::vector<Interval> CityBuilder::clip(const std::vector<Point2>& points, const Region& region, bool landOnly) const {
    struct Hit {
        double param;
        Point2 point;
        EdgeRef ref;
        double s;
    };
    std::vector<Hit> hits;
    Box2 lineBox;
    for (const Point2& p : points) lineBox.add(p);
    std::vector<EdgeRef> candidates;
    auto consider = [&](const EdgeRef& edge) {
        const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(edge.road)].line;
        if (Box2::around(line[static_cast<std::size_t>(edge.segment)], line[static_cast<std::size_t>(edge.segment) + 1])
                .overlaps(lineBox))
            candidates.push_back(edge);
    };
    for (const EdgeRef& edge : region.edges) consider(edge);
    for (const EdgeRef& edge : region.extraEdges) consider(edge);
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
        const Box2 box = Box2::around(points[k], points[k + 1]);
        for (const EdgeRef& edge : candidates) {
            const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(edge.road)].line;
            const Point2 q0 = line[static_cast<std::size_t>(edge.segment)];
            const Point2 q1 = line[static_cast<std::size_t>(edge.segment) + 1];
            if (!Box2::around(q0, q1).overlaps(box)) continue;
            double t, s;
            if (!intersectSegments(points[k], points[k + 1], q0, q1, t, s)) continue;
            // The end point is computed on the boundary road, where it will become a vertex.
            hits.push_back({static_cast<double>(k) + t, q0 + s * (q1 - q0), edge, s});
        }
    }
    std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.param < b.param; });
    auto pointAt = [&](double param) {
        const std::size_t k = std::min(static_cast<std::size_t>(param), points.size() - 2);
        const double t = param - static_cast<double>(k);
        return points[k] + t * (points[k + 1] - points[k]);
    };
    std::vector<Interval> intervals;
    const double lastParam = static_cast<double>(points.size() - 1);
    ClipEnd previous{0.0, points.front(), {}, 0.0};
    bool open = false;
    ClipEnd start;
    for (std::size_t h = 0; h <= hits.size(); ++h) {
        const ClipEnd next = h < hits.size() ? ClipEnd{hits[h].param, hits[h].point, hits[h].ref, hits[h].s}
                                             : ClipEnd{lastParam, points.back(), {}, 0.0};
        if (next.param - previous.param > 1e-9) {
            const Point2 middle = pointAt(0.5 * (previous.param + next.param));
            const bool inside = landOnly ? onLand(region, middle) : region.locator.contains(middle);
            if (inside && !open) {
                start = previous;
                open = true;
            } else if (!inside && open) {
                intervals.push_back({start, previous});
                open = false;
            }
        }
        previous = next;
    }
    if (open) intervals.push_back({start, previous});
    return intervals;
}

void CityBuilder::buildGrids(double blockScale) {
    m_grids.clear();
    m_lanes.clear();
    for (std::size_t r = 0; r < m_regions.size(); ++r) {
        m_regions[r].grid = -1;
        const District type = m_regions[r].type;
        if (type == District::Park || type == District::Forest) continue;
        buildGrid(static_cast<int>(r), blockScale);
    }
}

void CityBuilder::buildGrid(int regionIndex, double blockScale) {
    Region& region = m_regions[static_cast<std::size_t>(regionIndex)];
    Random random(streamSeed(m_spec.seed, 1000 + static_cast<std::uint64_t>(regionIndex)));
    Grid grid;
    grid.region = regionIndex;
    double su = 0.0;
    double sv = 0.0;
    double angle = region.midAngle_rad;
    bool warped = false;
    double dropChance = 0.0;
    switch (region.type) {
    case District::Centre:
        su = random.uniform(205.0, 265.0);
        sv = random.uniform(140.0, 185.0);
        angle += random.uniform(-0.35, 0.35);
        grid.perimeterBlocks = true;
        dropChance = 0.03;
        break;
    case District::Residential:
        su = random.uniform(240.0, 335.0);
        sv = random.uniform(150.0, 200.0);
        angle += std::numbers::pi / 2.0 + random.uniform(-0.6, 0.6);
        warped = random.chance(0.35);
        grid.perimeterBlocks = !warped && random.chance(0.35);
        dropChance = 0.08;
        break;
    case District::Suburb:
        su = random.uniform(300.0, 400.0);
        sv = random.uniform(120.0, 155.0);
        angle += random.uniform(0.0, std::numbers::pi);
        warped = random.chance(0.7);
        dropChance = 0.15;
        break;
    default:  // Industrial
        su = random.uniform(400.0, 540.0);
        sv = random.uniform(260.0, 360.0);
        angle += random.uniform(-0.8, 0.8);
        dropChance = 0.25;
        break;
    }
    if (regionIndex == 0) angle = m_riverAngle_rad + random.uniform(-0.2, 0.2);
    // Towns have smaller blocks than a metropolis.
    const double townScale = std::clamp(std::sqrt(m_layout.radius_m / 4000.0), 0.5, 1.0);
    su *= blockScale * townScale;
    sv *= blockScale * townScale;
    grid.u = polar(1.0, angle);
    grid.v = perpLeft(grid.u);
    grid.origin = polar(region.midRadius_m, region.midAngle_rad);
    if (warped) {
        grid.waveU_m = random.uniform(500.0, 900.0) * blockScale;
        grid.waveV_m = random.uniform(500.0, 900.0) * blockScale;
        grid.warp_m = random.uniform(0.025, 0.04) * std::min(grid.waveU_m, grid.waveV_m);
        grid.phaseU = random.uniform(0.0, 2.0 * std::numbers::pi);
        grid.phaseV = random.uniform(0.0, 2.0 * std::numbers::pi);
        grid.sub = 4;
    }
    double uMin = 1e18, uMax = -1e18, vMin = 1e18, vMax = -1e18;
    for (const Point2& p : region.polygon) {
        const Point2 local{dot(p - grid.origin, grid.u), dot(p - grid.origin, grid.v)};
        uMin = std::min(uMin, local.x);
        uMax = std::max(uMax, local.x);
        vMin = std::min(vMin, local.y);
        vMax = std::max(vMax, local.y);
    }
    const double margin_m = grid.warp_m + 20.0;
    auto offsets = [&](double from, double to, double spacing) {
        std::vector<double> result;
        const double start = std::floor((from - margin_m) / spacing) * spacing;
        for (double x = start; result.size() < 2 || result.back() < to + margin_m; x += spacing)
            result.push_back(x + random.uniform(-0.12, 0.12) * spacing);
        return result;
    };
    grid.uOffsets = offsets(uMin, uMax, su);
    grid.vOffsets = offsets(vMin, vMax, sv);
    const int ni = grid.ni();
    const int nj = grid.nj();

    const int tertiaryEvery = region.type == District::Suburb ? 4 : 3;
    const int phaseJ = random.uniformInt(0, tertiaryEvery - 1);
    const int phaseI = random.uniformInt(0, tertiaryEvery - 1);
    auto lineWeight = [&](int index, int phase) {
        if (region.type == District::Industrial) return 3;
        if ((index + phase) % (3 * tertiaryEvery) == 0) return 4;
        return (index + phase) % tertiaryEvery == 0 ? 3 : 2;
    };
    for (int j = 0; j < nj; ++j) {
        GridLine line;
        for (int i = 0; i + 1 < ni; ++i)
            for (int k = 0; k < grid.sub; ++k)
                line.points.push_back(grid.at(grid.subU(i, k), grid.vOffsets[static_cast<std::size_t>(j)]));
        line.points.push_back(grid.at(grid.uOffsets.back(), grid.vOffsets[static_cast<std::size_t>(j)]));
        line.weight = lineWeight(j, phaseJ);
        line.name = streetName(random);
        grid.uLines.push_back(std::move(line));
    }
    for (int i = 0; i < ni; ++i) {
        GridLine line;
        for (int j = 0; j + 1 < nj; ++j)
            for (int k = 0; k < grid.sub; ++k)
                line.points.push_back(grid.at(grid.uOffsets[static_cast<std::size_t>(i)], grid.subV(j, k)));
        line.points.push_back(grid.at(grid.uOffsets[static_cast<std::size_t>(i)], grid.vOffsets.back()));
        line.weight = lineWeight(i, phaseI);
        line.name = streetName(random);
        grid.vLines.push_back(std::move(line));
    }
    // Clip, dropping slivers: a street shorter than this only makes needle cells.
    const double minLength_m = 0.3 * std::min(su, sv);
    auto clipLine = [&](GridLine& line) {
        for (Interval& interval : clip(line.points, region)) {
            if (length(interval.end.point - interval.start.point) >= minLength_m) line.intervals.push_back(interval);
        }
    };
    for (GridLine& line : grid.uLines) clipLine(line);
    for (GridLine& line : grid.vLines) clipLine(line);

    auto covers = [](const GridLine& line, double p0, double p1) {
        for (const Interval& interval : line.intervals)
            if (interval.start.param <= p0 && p1 <= interval.end.param) return true;
        return false;
    };
    auto strictlyInside = [](const GridLine& line, double p) {
        for (const Interval& interval : line.intervals)
            if (interval.start.param < p && p < interval.end.param) return true;
        return false;
    };
    const double sub = grid.sub;
    grid.blockLand.assign(static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj), 0);
    grid.vDropped.assign(static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj), 0);
    for (int j = 0; j + 1 < nj; ++j)
        for (int i = 0; i + 1 < ni; ++i) {
            const bool land = covers(grid.uLines[static_cast<std::size_t>(j)], i * sub, (i + 1) * sub) &&
                              covers(grid.uLines[static_cast<std::size_t>(j) + 1], i * sub, (i + 1) * sub) &&
                              covers(grid.vLines[static_cast<std::size_t>(i)], j * sub, (j + 1) * sub) &&
                              covers(grid.vLines[static_cast<std::size_t>(i) + 1], j * sub, (j + 1) * sub);
            grid.blockLand[grid.blockIndex(i, j)] = land ? 1 : 0;
        }
    // Remove some V-line segments: T junctions and merged blocks. Both ends stay on U-lines.
    for (int i = 0; i < ni; ++i) {
        GridLine& line = grid.vLines[static_cast<std::size_t>(i)];
        for (int j = 0; j + 1 < nj; ++j) {
            const double p0 = j * sub;
            const double p1 = (j + 1) * sub;
            if (!random.chance(dropChance)) continue;
            if (i > 0 && grid.vDropped[grid.blockIndex(i - 1, j)]) continue;
            if (!strictlyInside(grid.uLines[static_cast<std::size_t>(j)], i * sub) ||
                !strictlyInside(grid.uLines[static_cast<std::size_t>(j) + 1], i * sub))
                continue;
            for (std::size_t n = 0; n < line.intervals.size(); ++n) {
                Interval interval = line.intervals[n];
                if (!(interval.start.param <= p0 && p1 <= interval.end.param)) continue;
                Interval before{interval.start, {p0, line.points[static_cast<std::size_t>(j * grid.sub)], {}, 0.0}};
                Interval after{{p1, line.points[static_cast<std::size_t>((j + 1) * grid.sub)], {}, 0.0}, interval.end};
                line.intervals.erase(line.intervals.begin() + static_cast<std::ptrdiff_t>(n));
                if (after.end.param - after.start.param > 1e-9)
                    line.intervals.insert(line.intervals.begin() + static_cast<std::ptrdiff_t>(n), after);
                if (before.end.param - before.start.param > 1e-9)
                    line.intervals.insert(line.intervals.begin() + static_cast<std::ptrdiff_t>(n), before);
                grid.vDropped[grid.blockIndex(i, j)] = 1;
                break;
            }
        }
    }
    region.grid = static_cast<int>(m_grids.size());
    m_grids.push_back(std::move(grid));
}

}  // namespace cw::generalization::synthetic
