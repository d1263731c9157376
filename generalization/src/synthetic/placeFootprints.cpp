// The clearance test behind every footprint: a candidate is accepted only where it clears every road
// by its buffer width, stays out of the river and the lake, and overlaps no placed building.
// Uniform grids over road/water segments and over placed parts keep each test local.

#include "CityBuilder.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace cw::generalization::synthetic {

void CityBuilder::buildIndexes() {
    const double half = 1.15 * m_layout.radius_m + 200.0;
    m_indexExtent = {};
    m_indexExtent.add({-half, -half});
    m_indexExtent.add({half, half});
    m_segments.clear();
    std::vector<Box2> boxes;
    std::size_t segmentCount = m_riverCentre.size() + m_lakeArea.outer.size();
    for (const RoadLine& road : m_roads) segmentCount += road.line.size();
    m_segments.reserve(segmentCount);
    boxes.reserve(segmentCount);
    auto addSegment = [&](Point2 a, Point2 b, double clearance_m) {
        m_segments.push_back({a, b, clearance_m});
        boxes.push_back(Box2::around(a, b).expanded(clearance_m));
    };
    for (const RoadLine& road : m_roads)
        for (std::size_t k = 0; k + 1 < road.line.size(); ++k)
            addSegment(road.line[k], road.line[k + 1], roadClearance_m(road.weight));
    // The river centre line with the half width: a box clear of it is clear of the river band.
    for (std::size_t k = 0; k + 1 < m_riverCentre.size(); ++k)
        addSegment(m_riverCentre[k], m_riverCentre[k + 1], m_layout.riverHalfWidth_m + kWaterClearance_m);
    const Ring& lake = m_lakeArea.outer;
    for (std::size_t k = 0; k < lake.size(); ++k) addSegment(lake[k], lake[(k + 1) % lake.size()], kWaterClearance_m);
    m_segmentIndex.emplace(GridCells::covering(m_indexExtent, kIndexCell_m), boxes);
}

bool CityBuilder::tryPlace(const Shape& shape, const Frame& frame, int group, const Region* membership,
                           std::int32_t globalLandmark) {
    std::array<Obb, 4> parts;
    const std::size_t partCount = std::min<std::size_t>(shape.parts.size(), parts.size());
    Box2 bounds;
    for (std::size_t p = 0; p < partCount; ++p) {
        const LocalRect& rect = shape.parts[p];
        Obb& box = parts[p];
        box.centre = frame.map(0.5 * (rect.x0 + rect.x1), 0.5 * (rect.y0 + rect.y1));
        box.axis = frame.a;
        box.halfX_m = 0.5 * (rect.x1 - rect.x0);
        box.halfY_m = 0.5 * (rect.y1 - rect.y0);
        const Box2 partBounds = box.bounds();
        bounds.add(partBounds);
    }
    if (membership && !membership->locator.contains(parts[0].centre)) return false;
    // The outer ring stays within a few percent of the city radius: test the ring only near it.
    if (length(parts[0].centre) > 0.9 * m_layout.radius_m && !m_cityLocator.contains(parts[0].centre)) return false;
    // Overlap with placed buildings.
    bool clear = m_buildingIndex->visit(bounds.expanded(kBuildingGap_m), [&](std::uint32_t id) {
        const Obb& other = m_buildingParts[id];
        for (std::size_t p = 0; p < partCount; ++p)
            if (obbsOverlap(parts[p], other, kBuildingGap_m)) return false;
        return true;
    });
    if (!clear) return false;
    // Roads (by weight) and water.
    for (std::size_t p = 0; p < partCount && clear; ++p) {
        const Obb& box = parts[p];
        const double radius = box.circumradius();
        // Segments are indexed by their box grown by their clearance, so the part's own box suffices.
        clear = m_segmentIndex->visit(box.bounds(), [&](std::uint32_t id) {
            const IndexedSegment& segment = m_segments[id];
            if (geometry::distanceToSegment(box.centre, segment.a, segment.b) > radius + segment.clearance_m) return true;
            return segmentObbDistance(box, segment.a, segment.b) >= segment.clearance_m;
        });
    }
    if (!clear) return false;
    if (m_lakeMaxRadius_m > 0.0 && length(parts[0].centre - m_lakeCentre) < m_lakeMaxRadius_m + 5.0 &&
        m_lakeLocator.contains(parts[0].centre))
        return false;

    PlacedBuilding building;
    building.first = static_cast<std::uint32_t>(m_points.size());
    building.outerCount = static_cast<std::uint16_t>(shape.outer.size());
    building.holeCount = static_cast<std::uint16_t>(shape.hole.size());
    // Outer rings counter-clockwise, holes clockwise, whatever the frame's handedness.
    auto appendRing = [&](const auto& ring, bool counterClockwise) {
        const std::size_t begin = m_points.size();
        double twiceArea = 0.0;
        for (std::size_t k = 0; k < ring.size(); ++k) {
            m_points.push_back(frame.map(ring[k].x, ring[k].y));
            const Point2 a = frame.map(ring[k].x, ring[k].y);
            const Point2 b = frame.map(ring[(k + 1) % ring.size()].x, ring[(k + 1) % ring.size()].y);
            twiceArea += cross(a, b);
        }
        if ((twiceArea > 0.0) != counterClockwise)
            std::reverse(m_points.begin() + static_cast<std::ptrdiff_t>(begin), m_points.end());
    };
    appendRing(shape.outer, true);
    if (!shape.hole.empty()) appendRing(shape.hole, false);
    building.group = group;
    building.globalLandmark = globalLandmark;
    m_buildings.push_back(std::move(building));
    for (std::size_t p = 0; p < partCount; ++p) {
        m_buildingParts.push_back(parts[p]);
        m_buildingIndex->insert(parts[p].bounds(), static_cast<std::uint32_t>(m_buildingParts.size() - 1));
    }
    return true;
}

}  // namespace cw::generalization::synthetic
