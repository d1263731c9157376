#pragma once
// The road segments near a point, binned once in a uniform grid: which street a building faces,
// for the ridge of its roof (roofs.cpp) and the door of its facade (facades.cpp).

#include <cw/generalization/CityModel.h>

#include "geometry/Box2.h"
#include "geometry/UniformGrid.h"
#include "geometry/distance.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>

namespace cw::generalization {

// Road segments are binned into cells of this size for the nearest-street query.
inline constexpr double kRoadCell_m = 50.0;

struct StreetSegment {
    Point2 a, b;
    std::uint32_t street = 0;  ///< roads of one name share it
};

// The road segments near each point, binned once.
class StreetIndex {
public:
    explicit StreetIndex(const std::vector<Road>& roads) {
        std::unordered_map<std::string, std::uint32_t> streetOfName;
        std::vector<geometry::Box2> boxes;
        geometry::Box2 extent;
        for (std::size_t r = 0; r < roads.size(); ++r) {
            const Road& road = roads[r];
            auto street = static_cast<std::uint32_t>(roads.size() + streetOfName.size());
            if (!road.name.empty()) street = streetOfName.emplace(road.name, street).first->second;
            else street = static_cast<std::uint32_t>(r);
            for (std::size_t i = 0; i + 1 < road.line.size(); ++i) {
                const StreetSegment segment{road.line[i], road.line[i + 1], street};
                if (!(glm::length(segment.b - segment.a) > 0.0)) continue;
                m_segments.push_back(segment);
                boxes.push_back(geometry::Box2::around(segment.a, segment.b));
                extent.add(boxes.back());
            }
        }
        m_grid = geometry::UniformGrid(geometry::GridCells::covering(extent, kRoadCell_m), boxes);
    }

    struct Near {
        const StreetSegment* segment = nullptr;
        double distance_m = 0.0;
    };

    /// The segments within distance_m of p, nearest first (ties by segment order).
    std::vector<Near> near(Point2 p, double distance_m) const {
        std::vector<Near> found;
        std::vector<std::uint32_t> indices;
        m_grid.query(geometry::Box2{p, p}.expanded(distance_m), indices);
        for (const std::uint32_t index : indices) {
            const StreetSegment& s = m_segments[index];
            const double d = geometry::distanceToSegment(p, s.a, s.b);
            if (d <= distance_m) found.push_back({&s, d});
        }
        std::stable_sort(found.begin(), found.end(), [](const Near& x, const Near& y) { return x.distance_m < y.distance_m; });
        return found;
    }

private:
    std::vector<StreetSegment> m_segments;
    geometry::UniformGrid m_grid;
};

}  // namespace cw::generalization
