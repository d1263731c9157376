#include "terrain/PolygonIndex.h"

#include "geometry/predicates.h"

#include <algorithm>

namespace cw::generalization::detail {

PolygonIndex::PolygonIndex(std::vector<const Polygon*> polygons, double cellSize_m) : m_polygons(std::move(polygons)) {
    m_boxes.reserve(m_polygons.size());
    for (const Polygon* polygon : m_polygons) {
        m_boxes.push_back(polygon->outer.size() < 3 ? geometry::Box2{} : geometry::boundsOf(polygon->outer));
        m_extent.add(m_boxes.back());
    }
    m_grid = geometry::UniformGrid(geometry::GridCells::covering(m_extent, cellSize_m), m_boxes);
}

bool PolygonIndex::contains(std::uint32_t index, Point2 point) const {
    if (!m_boxes[index].contains(point)) return false;
    const Polygon& polygon = *m_polygons[index];
    if (!geometry::ringContains(polygon.outer, point)) return false;
    return std::none_of(polygon.holes.begin(), polygon.holes.end(),
                        [&](const Ring& hole) { return geometry::ringContains(hole, point); });
}

void PolygonIndex::containing(Point2 point, std::vector<std::uint32_t>& result) const {
    result.clear();
    if (!m_extent.contains(point)) return;
    for (std::uint32_t index : m_grid.itemsAt(point))
        if (contains(index, point)) result.push_back(index);
}

bool PolygonIndex::containsAny(Point2 point) const {
    if (!m_extent.contains(point)) return false;
    const auto candidates = m_grid.itemsAt(point);
    return std::any_of(candidates.begin(), candidates.end(), [&](std::uint32_t index) { return contains(index, point); });
}

}  // namespace cw::generalization::detail
