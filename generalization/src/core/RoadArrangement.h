#pragma once
// The planar subdivision of the road network (seed §4.2): a CGAL arrangement of the road segments
// plus a bounding frame, whose bounded faces are the cells. CGAL stays behind the pimpl so the
// rest of the core and the tests compile without it.
//
//     RoadArrangement arrangement = RoadArrangement::build(segments, frame);
//     std::vector<int> cellOfPoint = arrangement.locate(points);   // index into cells(), or -1

#include <cw/generalization/CityModel.h>

#include "core/geometry.h"

#include <memory>
#include <vector>

namespace cw::generalization::core {

struct Segment2 {
    Point2 a;
    Point2 b;
};

class RoadArrangement {
public:
    /// Inserts the segments (finite, non-degenerate: callers filter) and the rectangle `frame`
    /// with one sweep. Coordinates are snapped to Clipper's 1 mm grid first, so nearly shared road
    /// nodes meet and cells agree with the Boolean operations that follow. Throws std::runtime_error
    /// with a one-line message if CGAL fails.
    static RoadArrangement build(const std::vector<Segment2>& segments, const Box2& frame);

    RoadArrangement(RoadArrangement&&) noexcept;
    RoadArrangement& operator=(RoadArrangement&&) noexcept;
    ~RoadArrangement();

    /// Bounded faces as polygons (outer ring counter-clockwise, holes clockwise), in a stable order
    /// (CGAL's face order). Dangling roads ("antennas") and roads ending inside a face do not show.
    const std::vector<Polygon>& cells() const;

    /// For each point the index of the cell containing it, or -1 (outside the frame, non-finite,
    /// or in a face too thin to survive the 1 mm snapping). A point on a road or node goes to one
    /// of the incident cells. Batched: one sweep over all points.
    std::vector<int> locate(const std::vector<Point2>& points) const;

    std::size_t vertexCount() const;
    std::size_t edgeCount() const;

private:
    struct Impl;
    explicit RoadArrangement(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

/// Snaps a coordinate to the 1 mm Clipper grid (keeps the arrangement and Clipper consistent).
Point2 snapToGrid(Point2 point);

}  // namespace cw::generalization::core
