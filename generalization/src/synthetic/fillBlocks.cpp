// Stage 5, buildings: every district block is filled with rows along its streets (or a perimeter
// block of corner buildings and a courtyard), parks keep one frontage, and houses line the lanes.
// Each region and lane draws from its own stream, so one region's draws never depend on how many
// lots another one took.

#include "CityBuilder.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace cw::generalization::synthetic {

void CityBuilder::fillPerimeterBlock(const Grid& grid, int i, int j, Random& random, double lotScale, int group,
                                     const Region* membership) {
    const std::size_t ui = static_cast<std::size_t>(i);
    const std::size_t vj = static_cast<std::size_t>(j);
    const double x0 = grid.uOffsets[ui] + roadSetback_m(grid.vLines[ui].weight);
    const double x1 = grid.uOffsets[ui + 1] - roadSetback_m(grid.vLines[ui + 1].weight);
    const double y0 = grid.vOffsets[vj] + roadSetback_m(grid.uLines[vj].weight);
    const double y1 = grid.vOffsets[vj + 1] - roadSetback_m(grid.uLines[vj + 1].weight);
    const double W = x1 - x0;
    const double H = y1 - y0;
    const Point2 o = grid.at(x0, y0);
    const double depth = random.uniform(12.0, 16.0);
    if (W < 2.0 * depth + 12.0 || H < 2.0 * depth + 12.0) {
        if (W > 10.0 && H > 10.0) tryPlace(rectShape(0.0, 0.0, W, H), {o, grid.u, grid.v}, group, membership);
        return;
    }
    // A single courtyard building, unless a lane runs into the block.
    if (random.chance(0.4) && tryPlace(courtyardShape(W, H, depth), {o, grid.u, grid.v}, group, membership)) return;
    // Corner buildings, then lots between them; frames turn 90 degrees at each corner.
    const std::array<Frame, 4> frames{Frame{o, grid.u, grid.v}, Frame{o + W * grid.u, grid.v, -grid.u},
                                      Frame{o + W * grid.u + H * grid.v, -grid.u, -grid.v},
                                      Frame{o + H * grid.v, -grid.v, grid.u}};
    const std::array<double, 4> edgeLength{W, H, W, H};
    std::array<double, 4> armOut{};  // along the edge that leaves the corner
    std::array<double, 4> armIn{};   // along the edge that arrives at the corner
    for (std::size_t c = 0; c < 4; ++c) {
        armOut[c] = random.uniform(depth + 4.0, depth + 12.0);
        armIn[c] = random.uniform(depth + 4.0, depth + 12.0);
        tryPlace(cornerShape(armOut[c], armIn[c], depth), frames[c], group, membership);
    }
    const RowStyle style = rowStyle(District::Centre, lotScale);
    for (std::size_t e = 0; e < 4; ++e) {
        const Frame& frame = frames[e];
        const double from = armOut[e] + 0.8;
        const double to = edgeLength[e] - armIn[(e + 1) % 4] - 0.8;
        if (to - from < 8.0) continue;
        placeRow({frame.origin, frame.origin + edgeLength[e] * frame.a}, from, edgeLength[e] - to, 0.0, style, random,
                 group, membership);
    }
}

void CityBuilder::fillBlock(const Grid& grid, int i, int j, Random& random, double lotScale) {
    const Region& region = m_regions[static_cast<std::size_t>(grid.region)];
    const bool land = grid.blockLand[grid.blockIndex(i, j)] != 0;
    // Blocks cut by the district boundary only keep lots whose middle lies in the district.
    const Region* membership = land ? nullptr : &region;
    if (!land) {
        int inside = 0;
        for (int c = 0; c < 4; ++c) {
            const Point2 corner = grid.at(grid.uOffsets[static_cast<std::size_t>(i + (c & 1))],
                                          grid.vOffsets[static_cast<std::size_t>(j + (c >> 1))]);
            inside += onLand(region, corner);
        }
        const Point2 middle = grid.at(
            0.5 * (grid.uOffsets[static_cast<std::size_t>(i)] + grid.uOffsets[static_cast<std::size_t>(i) + 1]),
            0.5 * (grid.vOffsets[static_cast<std::size_t>(j)] + grid.vOffsets[static_cast<std::size_t>(j) + 1]));
        inside += onLand(region, middle);
        if (inside == 0) return;
    }
    const int group = newGroup(region.type, grid.region);
    if (grid.perimeterBlocks && !random.chance(0.04)) {
        fillPerimeterBlock(grid, i, j, random, lotScale, group, membership);
        return;
    }
    const RowStyle style = rowStyle(region.type, lotScale);
    const GridLine& bottom = grid.uLines[static_cast<std::size_t>(j)];
    const GridLine& top = grid.uLines[static_cast<std::size_t>(j) + 1];
    const GridLine& left = grid.vLines[static_cast<std::size_t>(i)];
    const GridLine& right = grid.vLines[static_cast<std::size_t>(i) + 1];
    auto span = [&](const GridLine& line, int from, bool reversed) {
        std::vector<Point2> points(line.points.begin() + from * grid.sub,
                                   line.points.begin() + (from + 1) * grid.sub + 1);
        if (reversed) std::reverse(points.begin(), points.end());
        return points;
    };
    // A yard: buildings along one street only, the rest of the block empty.
    const double sparseChance = region.type == District::Industrial ? 0.3 : 0.04;
    const bool sparse = random.chance(sparseChance);
    const double cornerGap = 2.0;
    placeRow(span(bottom, i, false), roadSetback_m(left.weight) + cornerGap, roadSetback_m(right.weight) + cornerGap,
             roadSetback_m(bottom.weight), style, random, group, membership);
    if (sparse) return;
    placeRow(span(top, i, true), roadSetback_m(right.weight) + cornerGap, roadSetback_m(left.weight) + cornerGap,
             roadSetback_m(top.weight), style, random, group, membership);
    // Side streets where the block is deep enough to leave room behind the rows above.
    const double depth = grid.vOffsets[static_cast<std::size_t>(j) + 1] - grid.vOffsets[static_cast<std::size_t>(j)];
    const double rowDepth =
        region.type == District::Industrial ? 60.0 : (region.type == District::Suburb ? 20.0 : 26.0);
    if (depth > 2.0 * rowDepth + 40.0) {
        const double skip = rowDepth + 12.0;
        placeRow(span(right, j, false), skip, skip, roadSetback_m(right.weight), style, random, group, membership);
        placeRow(span(left, j, true), skip, skip, roadSetback_m(left.weight), style, random, group, membership);
    }
}

void CityBuilder::placeRegionFrontage(int regionIndex, Random& random, double lotScale, bool singleEdge) {
    const Region& region = m_regions[static_cast<std::size_t>(regionIndex)];
    const RowStyle style = rowStyle(region.type == District::Park ? District::Residential : region.type, lotScale);
    const int group = newGroup(region.type == District::Park ? District::Residential : region.type, regionIndex);
    // Runs of consecutive edges along the same road.
    std::size_t start = 0;
    const std::size_t n = region.edges.size();
    while (start < n && region.edges[start].road == region.edges[(start + n - 1) % n].road) ++start;
    if (start == n) start = 0;
    struct Run {
        std::vector<Point2> points;
        int weight;
        double length_m;
    };
    std::vector<Run> runs;
    std::size_t k = 0;
    while (k < n) {
        const int road = region.edges[(start + k) % n].road;
        Run run{{region.polygon[(start + k) % n]}, m_roads[static_cast<std::size_t>(road)].weight, 0.0};
        while (k < n && region.edges[(start + k) % n].road == road) {
            run.points.push_back(region.polygon[(start + k + 1) % n]);
            run.length_m += length(run.points.back() - run.points[run.points.size() - 2]);
            ++k;
        }
        runs.push_back(std::move(run));
    }
    // A park keeps buildings along one edge only: the longest one that takes some.
    if (singleEdge)
        std::stable_sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.length_m > b.length_m; });
    const double corner = 30.0;
    for (const Run& run : runs) {
        const std::size_t before = m_buildings.size();
        placeRow(run.points, corner, corner, roadSetback_m(run.weight), style, random, group, &region);
        if (singleEdge && m_buildings.size() >= before + 3) return;
    }
}

void CityBuilder::placeBuildings(double lotScale) {
    m_buildings.clear();
    m_buildingParts.clear();
    m_points.clear();
    m_groups.clear();
    m_buildingIndex.emplace(GridCells::covering(m_indexExtent, kIndexCell_m));
    m_buildings.reserve(static_cast<std::size_t>(1.3 * m_spec.buildings) + 64);
    m_buildingParts.reserve(static_cast<std::size_t>(2.0 * m_spec.buildings) + 64);
    m_points.reserve(static_cast<std::size_t>(9.0 * m_spec.buildings) + 64);
    placeGlobalLandmarks();
    for (std::size_t r = 0; r < m_regions.size(); ++r) {
        const Region& region = m_regions[r];
        Random random(streamSeed(m_spec.seed, 20000 + r));
        if (region.type == District::Forest) continue;
        if (region.type == District::Park) {
            placeRegionFrontage(static_cast<int>(r), random, lotScale, true);
            continue;
        }
        if (region.grid < 0) continue;
        const Grid& grid = m_grids[static_cast<std::size_t>(region.grid)];
        for (int j = 0; j + 1 < grid.nj(); ++j)
            for (int i = 0; i + 1 < grid.ni(); ++i) fillBlock(grid, i, j, random, lotScale);
        if (region.type != District::Industrial) placeRegionFrontage(static_cast<int>(r), random, lotScale, false);
    }
    // Houses along the cul-de-sacs and through lanes, behind the street rows.
    for (const Lane& lane : m_lanes) {
        const Grid& grid = m_grids[static_cast<std::size_t>(lane.grid)];
        const Region& region = m_regions[static_cast<std::size_t>(grid.region)];
        if (region.type == District::Industrial) continue;
        Random random(streamSeed(m_spec.seed, 40000 + static_cast<std::uint64_t>(&lane - m_lanes.data())));
        const RowStyle style = rowStyle(region.type, lotScale);
        const int group = newGroup(region.type, grid.region);
        const double skip = 28.0;
        std::vector<Point2> reversed(lane.line.rbegin(), lane.line.rend());
        placeRow(lane.line, skip, 4.0, roadSetback_m(1), style, random, group, nullptr);
        placeRow(reversed, 4.0, skip, roadSetback_m(1), style, random, group, nullptr);
    }
}

}  // namespace cw::generalization::synthetic
