#include "FootprintNeighbours.h"

#include "geometry/Box2.h"
#include "geometry/UniformGrid.h"
#include "geometry/distance.h"
#include "geometry/predicates.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::generalization {
namespace {

using geometry::Box2;
using geometry::distanceToSegment;

// Grid cells of a typical house's size: a house touches a few cells, a query looks at a few more.
constexpr double kCell_m = 25.0;

// A ring's box, empty when a vertex is not finite (such a footprint takes no part).
Box2 boxOf(const Ring& ring) {
    const Box2 box = geometry::boundsOf(ring);
    return box.finite() ? box : Box2{};
}

geometry::GridCells cellsOver(const std::vector<Box2>& boxes) {
    Box2 extent;
    for (const Box2& box : boxes) extent.add(box);
    return geometry::GridCells::covering(extent, kCell_m);
}

double segmentDistance(Point2 a, Point2 b, Point2 c, Point2 d) {
    if (geometry::segmentsCrossProperly(a, b, c, d)) return 0.0;
    return std::min({distanceToSegment(a, c, d), distanceToSegment(b, c, d), distanceToSegment(c, a, b),
                     distanceToSegment(d, a, b)});
}

}  // namespace

double ringDistance_m(const Ring& a, const Ring& b) {
    if (a.size() < 2 || b.size() < 2) return std::numeric_limits<double>::infinity();
    if (geometry::ringContains(b, a.front()) || geometry::ringContains(a, b.front())) return 0.0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Point2 p = a[i], q = a[(i + 1) % a.size()];
        for (std::size_t j = 0; j < b.size(); ++j) {
            best = std::min(best, segmentDistance(p, q, b[j], b[(j + 1) % b.size()]));
            if (best == 0.0) return 0.0;
        }
    }
    return best;
}

std::vector<std::vector<std::uint32_t>> neighbouringFootprints(const std::vector<Building>& buildings,
                                                               const std::vector<bool>& considered,
                                                               double maxGap_m) {
    const std::size_t count = buildings.size();
    std::vector<std::vector<std::uint32_t>> neighbours(count);
    std::vector<Box2> boxes(count);  // empty for the buildings that take no part
    for (std::size_t i = 0; i < count; ++i)
        if (i < considered.size() && considered[i]) boxes[i] = boxOf(buildings[i].footprint.outer);
    const geometry::UniformGrid grid(cellsOver(boxes), boxes);
    // seen[j] == i + 1 once j was tested against i: a pair sharing several cells is tested once.
    std::vector<std::uint32_t> seen(count, 0);
    for (std::size_t i = 0; i < count; ++i) {
        if (boxes[i].empty()) continue;
        const Box2 reach = boxes[i].expanded(maxGap_m);
        grid.visit(reach, [&](std::uint32_t j) {
            if (j <= i || seen[j] == i + 1) return true;
            seen[j] = static_cast<std::uint32_t>(i + 1);
            if (!boxes[j].overlaps(reach)) return true;
            if (ringDistance_m(buildings[i].footprint.outer, buildings[j].footprint.outer) > maxGap_m) return true;
            neighbours[i].push_back(j);
            neighbours[j].push_back(static_cast<std::uint32_t>(i));
            return true;
        });
    }
    for (auto& list : neighbours) std::sort(list.begin(), list.end());
    return neighbours;
}

std::vector<bool> withPossibleNeighbours(const std::vector<Building>& buildings, const std::vector<bool>& marked,
                                         double maxGap_m) {
    std::vector<bool> result(buildings.size(), false);
    std::vector<Box2> grown(buildings.size());  // the marked boxes, grown by the gap
    bool anyGrown = false;
    for (std::size_t i = 0; i < buildings.size() && i < marked.size(); ++i) {
        if (!marked[i]) continue;
        result[i] = true;
        grown[i] = boxOf(buildings[i].footprint.outer).expanded(maxGap_m);
        anyGrown |= !grown[i].empty();
    }
    if (!anyGrown) return result;
    const geometry::UniformGrid grid(cellsOver(grown), grown);
    for (std::size_t j = 0; j < buildings.size(); ++j) {
        if (result[j]) continue;
        const Box2 box = boxOf(buildings[j].footprint.outer);
        if (box.empty()) continue;
        result[j] = !grid.visit(box, [&](std::uint32_t i) { return !grown[i].overlaps(box); });
    }
    return result;
}

}  // namespace cw::generalization
