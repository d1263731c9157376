// Stage 4, street features: the clipped grid streets become road features, split at junctions or
// merged across them so the road count lands on the target; service lanes (cul-de-sacs and through
// lanes) make up the rest. Clipped ends are then inserted into the roads they end on.

#include "CityBuilder.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

namespace cw::generalization::synthetic {

namespace {

/// Interior vertices of an interval that are junctions with the crossing family.
template <typename IsJunction>
std::vector<int> junctionVertices(const Interval& interval, int sub, IsJunction&& isJunction) {
    std::vector<int> result;
    const int first = static_cast<int>(std::floor(interval.start.param)) + 1;
    const int last = static_cast<int>(std::ceil(interval.end.param)) - 1;
    for (int k = first; k <= last; ++k)
        if (k % sub == 0 && isJunction(k / sub)) result.push_back(k);
    return result;
}

}  // namespace

std::vector<CityBuilder::Street> CityBuilder::collectStreets() const {
    // A U-line vertex at crossing i is a junction where V-line i reaches it (V-lines may end there,
    // after a dropped segment); a V-line vertex at crossing j is one where U-line j passes.
    std::vector<Street> streets;
    for (const Grid& grid : m_grids) {
        for (int j = 0; j < grid.nj(); ++j)
            for (const Interval& interval : grid.uLines[static_cast<std::size_t>(j)].intervals)
                streets.push_back({&grid.uLines[static_cast<std::size_t>(j)], &interval,
                                   junctionVertices(interval, grid.sub, [&](int i) {
                                       for (const Interval& other : grid.vLines[static_cast<std::size_t>(i)].intervals)
                                           if (other.start.param <= j * grid.sub && j * grid.sub <= other.end.param)
                                               return true;
                                       return false;
                                   })});
        for (int i = 0; i < grid.ni(); ++i)
            for (const Interval& interval : grid.vLines[static_cast<std::size_t>(i)].intervals)
                streets.push_back({&grid.vLines[static_cast<std::size_t>(i)], &interval,
                                   junctionVertices(interval, grid.sub, [&](int j) {
                                       for (const Interval& other : grid.uLines[static_cast<std::size_t>(j)].intervals)
                                           if (other.start.param < i * grid.sub && i * grid.sub < other.end.param)
                                               return true;
                                       return false;
                                   })});
    }
    return streets;
}

int CityBuilder::countGridFeatures() const {
    int count = 0;
    for (const Street& street : collectStreets()) count += 1 + static_cast<int>(street.junctions.size());
    return count;
}

void CityBuilder::emitStreets(int targetRoads) {
    Random random(streamSeed(m_spec.seed, 5));
    // Every street interval with its junctions; then decide which junctions split features.
    const std::vector<Street> streets = collectStreets();
    int features = m_skeletonRoads;
    std::vector<std::pair<int, int>> splits;  // (street, junction position)
    for (std::size_t n = 0; n < streets.size(); ++n) {
        features += 1 + static_cast<int>(streets[n].junctions.size());
        for (std::size_t k = 0; k < streets[n].junctions.size(); ++k)
            splits.push_back({static_cast<int>(n), static_cast<int>(k)});
    }
    // Service lanes (weight 1) make up about a quarter of a real city's road features; beyond
    // those, street segments are merged across junctions.
    std::vector<LaneSite> sites = laneSites(std::max(targetRoads / 4, targetRoads - features));
    const int laneCapacity = static_cast<int>(sites.size());
    const int minimumLanes = std::min(std::max(3, targetRoads / 4), laneCapacity);
    const int excess = features + minimumLanes - targetRoads;
    std::vector<std::vector<std::uint8_t>> keepSplit(streets.size());
    for (std::size_t n = 0; n < streets.size(); ++n) keepSplit[n].assign(streets[n].junctions.size(), 1);
    if (excess > 0) {
        random.shuffle(splits);
        const std::size_t merges = std::min(splits.size(), static_cast<std::size_t>(excess));
        for (std::size_t m = 0; m < merges; ++m)
            keepSplit[static_cast<std::size_t>(splits[m].first)][static_cast<std::size_t>(splits[m].second)] = 0;
        features -= static_cast<int>(merges);
    }
    for (std::size_t n = 0; n < streets.size(); ++n) {
        const Street& street = streets[n];
        const Interval& interval = *street.interval;
        const std::vector<Point2>& points = street.line->points;
        for (const ClipEnd* end : {&interval.start, &interval.end})
            if (end->ref.road >= 0)
                m_inserts[static_cast<std::size_t>(end->ref.road)].push_back({end->ref.segment, end->s, end->point});
        std::vector<Point2> line{interval.start.point};
        const int first = static_cast<int>(std::floor(interval.start.param)) + 1;
        const int last = static_cast<int>(std::ceil(interval.end.param)) - 1;
        std::size_t nextJunction = 0;
        for (int k = first; k <= last; ++k) {
            line.push_back(points[static_cast<std::size_t>(k)]);
            if (nextJunction < street.junctions.size() && street.junctions[nextJunction] == k) {
                if (keepSplit[n][nextJunction]) {
                    m_roads.push_back({line, street.line->weight, street.line->name});
                    line = {points[static_cast<std::size_t>(k)]};
                }
                ++nextJunction;
            }
        }
        line.push_back(interval.end.point);
        m_roads.push_back({std::move(line), street.line->weight, street.line->name});
    }
    addLanes(std::move(sites), std::max(minimumLanes, targetRoads - features));
}

std::vector<CityBuilder::LaneSite> CityBuilder::laneSites(int wanted) const {
    Random random(streamSeed(m_spec.seed, 6));
    std::vector<LaneSite> first;   // one lane per block
    std::vector<LaneSite> second;  // a cul-de-sac from the opposite street
    Box2 lake;
    for (const Point2& p : m_lakeShore) lake.add(p);
    lake = lake.expanded(20.0);
    auto notPerimeter = [&](const LaneSite& site) {
        return !m_grids[static_cast<std::size_t>(site.grid)].perimeterBlocks;
    };
    // Complete blocks first; blocks cut by the district boundary (which need a clearance test
    // against its roads) only where the complete ones do not give enough lanes.
    for (int round = 0; round < 2; ++round) {
        if (round == 1 && std::count_if(first.begin(), first.end(), notPerimeter) +
                                  std::count_if(second.begin(), second.end(), notPerimeter) >=
                              wanted)
            break;
        for (std::size_t g = 0; g < m_grids.size(); ++g) {
            const Grid& grid = m_grids[g];
            const Region& region = m_regions[static_cast<std::size_t>(grid.region)];
            // A lane in a block cut by the district boundary must stay clear of that boundary's roads.
            auto clearOfBoundary = [&](Point2 p) {
                if (!onLand(region, p)) return false;
                const Box2 near = Box2{p, p}.expanded(25.0);
                for (const std::vector<EdgeRef>* edges : {&region.edges, &region.extraEdges})
                    for (const EdgeRef& edge : *edges) {
                        const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(edge.road)].line;
                        const Point2 a = line[static_cast<std::size_t>(edge.segment)];
                        const Point2 b = line[static_cast<std::size_t>(edge.segment) + 1];
                        if (Box2::around(a, b).overlaps(near) && geometry::distanceToSegment(p, a, b) < 25.0) return false;
                    }
                return true;
            };
            // The street must exist at the mid-block vertex the lane starts from.
            auto covered = [&](const GridLine& line, int i) {
                const double mid = i * grid.sub + grid.sub / 2;
                for (const Interval& interval : line.intervals)
                    if (interval.start.param < mid && mid < interval.end.param) return true;
                return false;
            };
            for (int j = 0; j + 1 < grid.nj(); ++j)
                for (int i = 0; i + 1 < grid.ni(); ++i) {
                    const bool land = grid.blockLand[grid.blockIndex(i, j)] != 0;
                    if (land != (round == 0)) continue;
                    const double width =
                        grid.uOffsets[static_cast<std::size_t>(i) + 1] - grid.uOffsets[static_cast<std::size_t>(i)];
                    const double y0 = grid.vOffsets[static_cast<std::size_t>(j)];
                    const double y1 = grid.vOffsets[static_cast<std::size_t>(j) + 1];
                    if (width < 70.0 || y1 - y0 < 60.0) continue;
                    const double x = grid.subU(i, grid.sub / 2);
                    if (region.hasLake && lake.overlaps(Box2::around(grid.at(x, y0), grid.at(x, y1)))) continue;
                    const bool bottom = covered(grid.uLines[static_cast<std::size_t>(j)], i) &&
                                        (land || (clearOfBoundary(grid.at(x, y0 + 0.25 * (y1 - y0))) &&
                                                  clearOfBoundary(grid.at(x, y0 + 0.45 * (y1 - y0)))));
                    const bool top = covered(grid.uLines[static_cast<std::size_t>(j) + 1], i) &&
                                     (land || (clearOfBoundary(grid.at(x, y1 - 0.25 * (y1 - y0))) &&
                                               clearOfBoundary(grid.at(x, y1 - 0.4 * (y1 - y0)))));
                    if (bottom) first.push_back({static_cast<int>(g), i, j, false, land});
                    if (bottom && top) second.push_back({static_cast<int>(g), i, j, true, false});
                    if (!bottom && top) first.push_back({static_cast<int>(g), i, j, true, false});
                }
        }
    }
    random.shuffle(first);
    random.shuffle(second);
    // Perimeter blocks take lanes (courtyard drives) only once the other districts are used up,
    // and only a third of them, so that most keep their courtyards.
    std::vector<LaneSite> sites;
    std::vector<LaneSite> perimeter;
    for (const std::vector<LaneSite>* list : {&first, &second})
        for (const LaneSite& site : *list) (notPerimeter(site) ? sites : perimeter).push_back(site);
    perimeter.resize(perimeter.size() / 3);
    sites.insert(sites.end(), perimeter.begin(), perimeter.end());
    return sites;
}

void CityBuilder::addLanes(std::vector<LaneSite> sites, int count) {
    Random random(streamSeed(m_spec.seed, 10));
    // Cul-de-sacs from the mid-block vertex of a street (so they start exactly on it), or through
    // lanes that end on the mid-block vertex of the opposite street and split the block.
    std::vector<std::vector<std::uint8_t>> through(m_grids.size());
    for (std::size_t g = 0; g < m_grids.size(); ++g) through[g].assign(m_grids[g].blockLand.size(), 0);
    constexpr int kPieces = 6;
    for (const LaneSite& site : sites) {
        if (count <= 0) break;
        const Grid& grid = m_grids[static_cast<std::size_t>(site.grid)];
        const District type = m_regions[static_cast<std::size_t>(grid.region)].type;
        const std::size_t block = grid.blockIndex(site.i, site.j);
        if (through[static_cast<std::size_t>(site.grid)][block]) continue;
        const double x = grid.subU(site.i, grid.sub / 2);
        const double y0 = grid.vOffsets[static_cast<std::size_t>(site.j)];
        const double y1 = grid.vOffsets[static_cast<std::size_t>(site.j) + 1];
        std::vector<Point2> line;
        if (!site.fromTop) {
            const bool isThrough = site.throughAllowed && random.chance(type == District::Industrial ? 0.5 : 0.3);
            const double end = isThrough ? y1 : y0 + (y1 - y0) * random.uniform(0.4, 0.45);
            line.push_back(grid.at(x, y0));
            for (int p = 1; p < kPieces; ++p) line.push_back(grid.at(x, y0 + (end - y0) * p / kPieces));
            line.push_back(grid.at(x, end));
            if (isThrough) through[static_cast<std::size_t>(site.grid)][block] = 1;
        } else {
            const double end = y1 - (y1 - y0) * random.uniform(0.35, 0.4);
            line.push_back(grid.at(x, y1));
            for (int p = 1; p < kPieces; ++p) line.push_back(grid.at(x, y1 + (end - y1) * p / kPieces));
            line.push_back(grid.at(x, end));
        }
        m_lanes.push_back({site.grid, site.i, site.j, line});
        m_roads.push_back({std::move(line), 1, ""});
        --count;
    }
}

void CityBuilder::splitRoadsToReach(int targetRoads) {
    // Few blocks take lanes (a small target city): split the roads with the most vertices instead.
    while (static_cast<int>(m_roads.size()) < targetRoads) {
        std::size_t longest = m_roads.size();
        std::size_t mostVertices = 2;
        for (std::size_t r = 0; r < m_roads.size(); ++r)
            if (m_roads[r].line.size() > mostVertices) {
                mostVertices = m_roads[r].line.size();
                longest = r;
            }
        if (longest == m_roads.size()) break;
        RoadLine& road = m_roads[longest];
        const std::size_t middle = road.line.size() / 2;
        RoadLine second{std::vector<Point2>(road.line.begin() + static_cast<std::ptrdiff_t>(middle), road.line.end()),
                        road.weight, road.name};
        road.line.resize(middle + 1);
        m_roads.push_back(std::move(second));
    }
}

void CityBuilder::applyInserts() {
    for (std::size_t r = 0; r < m_inserts.size(); ++r) {
        std::vector<Insert>& inserts = m_inserts[r];
        if (inserts.empty()) continue;
        std::sort(inserts.begin(), inserts.end(), [](const Insert& a, const Insert& b) {
            return a.segment != b.segment ? a.segment < b.segment : a.s < b.s;
        });
        const std::vector<Point2>& old = m_roads[r].line;
        std::vector<Point2> line;
        std::size_t next = 0;
        for (std::size_t k = 0; k < old.size(); ++k) {
            if (line.empty() || line.back() != old[k]) line.push_back(old[k]);
            while (next < inserts.size() && inserts[next].segment == static_cast<int>(k)) {
                const Point2 p = inserts[next].point;
                const bool atEnd = k + 1 < old.size() && p == old[k + 1];
                if (line.back() != p && !atEnd) line.push_back(p);
                ++next;
            }
        }
        m_roads[r].line = std::move(line);
    }
}

}  // namespace cw::generalization::synthetic
