#include "salience/structuralSalience.h"

#include "core/geometry.h"
#include "geometry/Box2.h"
#include "geometry/UniformGrid.h"
#include "geometry/predicates.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace cw::generalization::salience {

namespace {

using geometry::Box2;

// Footprints binned once: which buildings lie near a point, a ray or a square.
class FootprintIndex {
public:
    explicit FootprintIndex(const std::vector<Building>& buildings) : m_buildings(buildings) {
        std::vector<Box2> boxes(buildings.size());
        Box2 extent;
        for (std::size_t b = 0; b < buildings.size(); ++b) {
            boxes[b] = geometry::boundsOf(buildings[b].footprint.outer);
            extent.add(boxes[b]);
        }
        m_grid = geometry::UniformGrid(geometry::GridCells::covering(extent, 50.0), boxes);
    }

    /// The buildings whose footprint lies within distance_m of `point` (or holds it).
    template <typename Visit>
    void near(Point2 point, double distance_m, Visit&& visit) const {
        m_grid.query(Box2{point, point}.expanded(distance_m), m_candidates);
        for (std::uint32_t b : m_candidates) {
            const Polygon& footprint = m_buildings[b].footprint;
            if (core::containsStrictly(footprint, point) ||
                core::squaredDistanceToBoundary(footprint, point) <= distance_m * distance_m)
                visit(b);
        }
    }

    /// The buildings whose boxes may overlap `box` (each once, ascending).
    const std::vector<std::uint32_t>& candidates(const Box2& box) const {
        m_grid.query(box, m_candidates);
        return m_candidates;
    }

    /// The building whose outer ring the segment from -> to meets first, or -1.
    std::int64_t firstHit(Point2 from, Point2 to) const {
        m_grid.query(Box2::around(from, to), m_candidates);
        std::int64_t first = -1;
        double nearest = std::numeric_limits<double>::infinity();
        for (std::uint32_t b : m_candidates) {
            const Ring& ring = m_buildings[b].footprint.outer;
            if (geometry::ringContains(ring, from)) return b;  // the street ends inside it
            for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
                const double along = crossing(from, to, ring[j], ring[i]);
                if (along < nearest) nearest = along, first = b;
            }
        }
        return first;
    }

private:
    // Where segment p-q crosses segment a-b, as a fraction of p-q; infinity when it does not.
    static double crossing(Point2 p, Point2 q, Point2 a, Point2 b) {
        if (!geometry::segmentsIntersect(p, q, a, b)) return std::numeric_limits<double>::infinity();
        return geometry::crossingParameter(geometry::orientation(a, b, p), geometry::orientation(a, b, q));
    }

    const std::vector<Building>& m_buildings;
    geometry::UniformGrid m_grid;
    mutable std::vector<std::uint32_t> m_candidates;
};

// Road vertices by their exact coordinates: OSM ways that share a node meet in the same doubles.
struct PointHash {
    std::size_t operator()(Point2 p) const noexcept {
        const auto x = std::bit_cast<std::uint64_t>(p.x + 0.0), y = std::bit_cast<std::uint64_t>(p.y + 0.0);
        return std::hash<std::uint64_t>{}(x ^ (y * 0x9E3779B97F4A7C15ull));
    }
};

template <typename Value>
using PointMap = std::unordered_map<Point2, Value, PointHash>;

void markSquares(const CityModel& city, const FootprintIndex& index, const SalienceWeights& weights,
                 std::vector<char>& onSquare) {
    const double d2 = weights.squareDistance_m * weights.squareDistance_m;
    for (const Square& square : city.squares) {
        const Box2 box = geometry::boundsOf(square.area.outer).expanded(weights.squareDistance_m);
        for (std::uint32_t b : index.candidates(box)) {
            if (onSquare[b]) continue;
            for (const Point2& vertex : city.buildings[b].footprint.outer) {
                if (geometry::ringContains(square.area.outer, vertex) || core::squaredDistanceToBoundary(square.area, vertex) <= d2) {
                    onSquare[b] = 1;
                    break;
                }
            }
        }
    }
}

void markJunctions(const CityModel& city, const FootprintIndex& index, const SalienceWeights& weights,
                   std::vector<char>& atJunction) {
    PointMap<int> arms;  // road arms of major roads meeting at a vertex
    for (const Road& road : city.roads) {
        if (road.weight < weights.majorRoadWeight) continue;
        for (std::size_t i = 0; i < road.line.size(); ++i) arms[road.line[i]] += (i == 0 || i + 1 == road.line.size()) ? 1 : 2;
    }
    std::vector<Point2> junctions;
    for (const auto& [point, count] : arms)
        if (count >= 3) junctions.push_back(point);
    std::sort(junctions.begin(), junctions.end(), [](Point2 a, Point2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
    for (const Point2& junction : junctions) index.near(junction, weights.junctionDistance_m, [&](std::uint32_t b) { atJunction[b] = 1; });
}

struct Segment {
    Point2 a, b;
    double length_m;
};

// The straight runs of streets and the buildings their ends look at.
void markVistas(const CityModel& city, const FootprintIndex& index, const SalienceWeights& weights,
                std::vector<double>& vistaLength_m) {
    std::vector<Segment> segments;
    PointMap<std::vector<std::uint32_t>> incident;  // segments touching a vertex
    for (const Road& road : city.roads) {
        if (road.weight < 2) continue;
        for (std::size_t i = 0; i + 1 < road.line.size(); ++i) {
            const double length_m = glm::length(road.line[i + 1] - road.line[i]);
            if (!(length_m > 0.0)) continue;
            const auto id = static_cast<std::uint32_t>(segments.size());
            segments.push_back({road.line[i], road.line[i + 1], length_m});
            incident[road.line[i]].push_back(id);
            incident[road.line[i + 1]].push_back(id);
        }
    }
    const double straight = std::cos(weights.vistaTolerance_deg * std::numbers::pi / 180.0);
    const double longest_m = 4.0 * weights.vistaFullLength_m;  // longer runs add nothing; stop walking
    // Leaving `vertex` along segment s: the direction away from it and the far end.
    const auto away = [&](std::uint32_t s, Point2 vertex, Point2& far) {
        far = segments[s].a == vertex ? segments[s].b : segments[s].a;
        return (far - vertex) / segments[s].length_m;
    };
    // The segment at `vertex` other than `from` that goes on most nearly along `direction`, or -1.
    const auto onward = [&](std::uint32_t from, Point2 vertex, Point2 direction) {
        std::int64_t best = -1;
        double bestDot = straight;
        const auto at = incident.find(vertex);
        if (at == incident.end()) return best;
        for (std::uint32_t s : at->second) {
            if (s == from) continue;
            Point2 far;
            const double dot = glm::dot(away(s, vertex, far), direction);
            if (dot >= bestDot) bestDot = dot, best = s;
        }
        return best;
    };
    for (std::uint32_t s = 0; s < segments.size(); ++s) {
        for (const bool forward : {true, false}) {
            const Point2 from = forward ? segments[s].a : segments[s].b, to = forward ? segments[s].b : segments[s].a;
            const Point2 direction = (to - from) / segments[s].length_m;
            if (onward(s, to, direction) >= 0) continue;  // the street goes on straight: not its end
            double run_m = segments[s].length_m;
            std::uint32_t current = s;
            Point2 vertex = from;
            while (run_m < longest_m) {
                const std::int64_t previous = onward(current, vertex, -direction);
                if (previous < 0) break;
                current = static_cast<std::uint32_t>(previous);
                run_m += segments[current].length_m;
                Point2 far;
                away(current, vertex, far);
                vertex = far;
            }
            if (run_m < weights.vistaMinLength_m) continue;
            const std::int64_t building = index.firstHit(to, to + direction * weights.vistaReach_m);
            if (building >= 0) vistaLength_m[building] = std::max(vistaLength_m[building], run_m);
        }
    }
}

}  // namespace

StructuralSalience structuralSalience(const CityModel& city, const SalienceWeights& weights) {
    StructuralSalience result;
    const std::size_t count = city.buildings.size();
    result.onSquare.assign(count, 0);
    result.atMajorJunction.assign(count, 0);
    result.vistaLength_m.assign(count, 0.0);
    if (count == 0) return result;
    const FootprintIndex index(city.buildings);
    if (weights.square > 0.0) markSquares(city, index, weights, result.onSquare);
    if (weights.junction > 0.0) markJunctions(city, index, weights, result.atMajorJunction);
    if (weights.vista > 0.0) markVistas(city, index, weights, result.vistaLength_m);
    return result;
}

}  // namespace cw::generalization::salience
