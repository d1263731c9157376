#pragma once
// Which polygons contain a point: the kernel's uniform grid over the polygons' bounding boxes, so
// that classifying every terrain triangle costs a few ring tests each rather than one per polygon.

#include <cw/generalization/CityModel.h>

#include "geometry/Box2.h"
#include "geometry/UniformGrid.h"

#include <cstdint>
#include <vector>

namespace cw::generalization::detail {

class PolygonIndex {
public:
    /// Keeps pointers into polygons: they must outlive the index.
    explicit PolygonIndex(std::vector<const Polygon*> polygons, double cellSize_m = 50.0);

    /// Indices (into the constructor's list) of the polygons whose area (outer minus holes) contains
    /// point, ascending; points on an edge may go either way.
    void containing(Point2 point, std::vector<std::uint32_t>& result) const;
    bool containsAny(Point2 point) const;

private:
    bool contains(std::uint32_t polygon, Point2 point) const;

    std::vector<const Polygon*> m_polygons;
    std::vector<geometry::Box2> m_boxes;  ///< of the outer rings; empty for rings of fewer than 3 points
    geometry::Box2 m_extent;              ///< of all boxes: a point outside is in no polygon
    geometry::UniformGrid m_grid;
};

}  // namespace cw::generalization::detail
