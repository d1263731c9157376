#include "core/geometry.h"

#include "ClipperConvert.h"
#include "geometry/distance.h"
#include "geometry/predicates.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::generalization::core {

bool isFinite(Point2 point) { return std::isfinite(point.x) && std::isfinite(point.y); }

bool isFinite(const Polygon& polygon) {
    auto finiteRing = [](const Ring& ring) {
        return std::all_of(ring.begin(), ring.end(), [](Point2 p) { return isFinite(p); });
    };
    return finiteRing(polygon.outer) && std::all_of(polygon.holes.begin(), polygon.holes.end(), finiteRing);
}

namespace {

double squaredDistanceToRing(const Ring& ring, Point2 point) {
    double best = std::numeric_limits<double>::infinity();
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) best = std::min(best, geometry::squaredDistanceToSegment(point, ring[i], ring[(i + 1) % n]));
    return best;
}

}  // namespace

bool containsStrictly(const Polygon& polygon, Point2 point) {
    if (!geometry::ringContains(polygon.outer, point)) return false;
    for (const Ring& hole : polygon.holes)
        if (geometry::ringContains(hole, point)) return false;
    // The crossing test is ambiguous exactly on an edge: demand a small clearance.
    constexpr double kClearance_m = 1e-6;
    return squaredDistanceToBoundary(polygon, point) > kClearance_m * kClearance_m;
}

double squaredDistanceToBoundary(const Polygon& polygon, Point2 point) {
    double best = squaredDistanceToRing(polygon.outer, point);
    for (const Ring& hole : polygon.holes) best = std::min(best, squaredDistanceToRing(hole, point));
    return best;
}

std::optional<Point2> interiorPointOf(const Polygon& polygon) {
    if (polygon.outer.size() < 3) return std::nullopt;
    const Point2 centroid = centroidOf(polygon);
    if (containsStrictly(polygon, centroid)) return centroid;
    const Box2 box = boundsOf(polygon.outer);
    // Scanlines at irrational-ish fractions of the height avoid running exactly through vertices.
    constexpr double kFractions[] = {0.5, 0.3819660113, 0.6180339887, 0.2360679775, 0.7639320225, 0.1458980338};
    std::vector<double> crossings;
    for (double fraction : kFractions) {
        const double y = box.min.y + fraction * (box.max.y - box.min.y);
        crossings.clear();
        auto addCrossings = [&](const Ring& ring) {
            const std::size_t n = ring.size();
            for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
                const Point2& a = ring[i];
                const Point2& b = ring[j];
                if ((a.y > y) != (b.y > y)) crossings.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
            }
        };
        addCrossings(polygon.outer);
        for (const Ring& hole : polygon.holes) addCrossings(hole);
        std::sort(crossings.begin(), crossings.end());
        double bestWidth = 0.0;
        std::optional<Point2> best;
        for (std::size_t i = 0; i + 1 < crossings.size(); i += 2) {
            const double width = crossings[i + 1] - crossings[i];
            if (width > bestWidth) {
                bestWidth = width;
                best = Point2{0.5 * (crossings[i] + crossings[i + 1]), y};
            }
        }
        if (best && containsStrictly(polygon, *best)) return best;
    }
    return std::nullopt;
}

ClipperLib::Paths toOrientedClipperPaths(const Polygon& polygon) {
    ClipperLib::Paths paths;
    paths.reserve(1 + polygon.holes.size());
    auto add = [&](const Ring& ring, bool positive) {
        ClipperLib::Path path = toClipperPath(ring);
        if (path.size() < 3) return;
        if (ClipperLib::Orientation(path) != positive) std::reverse(path.begin(), path.end());
        paths.push_back(std::move(path));
    };
    add(polygon.outer, true);
    if (paths.empty()) return paths;
    for (const Ring& hole : polygon.holes) add(hole, false);
    return paths;
}

PathsLocator::PathsLocator(const ClipperLib::Paths& paths) {
    std::size_t edgeCount = 0;
    ClipperLib::cInt minY = std::numeric_limits<ClipperLib::cInt>::max(), maxY = std::numeric_limits<ClipperLib::cInt>::min();
    for (const ClipperLib::Path& path : paths) {
        edgeCount += path.size() >= 2 ? path.size() : 0;
        for (const ClipperLib::IntPoint& point : path) minY = std::min(minY, point.Y), maxY = std::max(maxY, point.Y);
    }
    if (edgeCount == 0) return;
    const std::size_t bands = std::max<std::size_t>(1, edgeCount / kEdgesPerBand);
    m_minY = minY;
    m_bandsPerUnit = static_cast<double>(bands) / (static_cast<double>(maxY - minY) + 1.0);
    auto bandOf = [&](ClipperLib::cInt y) {
        return std::min(bands - 1, static_cast<std::size_t>(static_cast<double>(y - minY) * m_bandsPerUnit));
    };
    // Two passes over the edges (count, then fill) file each edge under every band it spans.
    m_start.assign(bands + 1, 0);
    auto forEachEdge = [&](auto&& visit) {
        for (const ClipperLib::Path& path : paths)
            if (path.size() >= 2)
                for (std::size_t i = 0; i < path.size(); ++i) visit(path[i], path[(i + 1) % path.size()]);
    };
    forEachEdge([&](const ClipperLib::IntPoint& a, const ClipperLib::IntPoint& b) {
        for (std::size_t band = bandOf(std::min(a.Y, b.Y)); band <= bandOf(std::max(a.Y, b.Y)); ++band) ++m_start[band + 1];
    });
    for (std::size_t band = 1; band <= bands; ++band) m_start[band] += m_start[band - 1];
    m_edges.resize(m_start.back());
    std::vector<std::uint32_t> fill(m_start.begin(), m_start.end() - 1);
    forEachEdge([&](const ClipperLib::IntPoint& a, const ClipperLib::IntPoint& b) {
        for (std::size_t band = bandOf(std::min(a.Y, b.Y)); band <= bandOf(std::max(a.Y, b.Y)); ++band) m_edges[fill[band]++] = {a, b};
    });
}

int PathsLocator::locate(const ClipperLib::IntPoint& point) const {
    if (m_start.empty()) return 0;
    const double offset = static_cast<double>(point.Y - m_minY) * m_bandsPerUnit;
    if (!(offset >= 0.0) || offset >= static_cast<double>(m_start.size() - 1)) return 0;  // above or below every edge
    const std::size_t band = static_cast<std::size_t>(offset);
    int winding = 0;
    for (std::uint32_t k = m_start[band]; k < m_start[band + 1]; ++k) {
        const Edge& edge = m_edges[k];
        // Exact in integers: Clipper's coordinates stay below 2^62 / 2, their differences' products
        // are taken in 128 bits.
        const __int128 cross = static_cast<__int128>(edge.b.X - edge.a.X) * (point.Y - edge.a.Y) -
                               static_cast<__int128>(point.X - edge.a.X) * (edge.b.Y - edge.a.Y);
        if (cross == 0 && std::min(edge.a.X, edge.b.X) <= point.X && point.X <= std::max(edge.a.X, edge.b.X) &&
            std::min(edge.a.Y, edge.b.Y) <= point.Y && point.Y <= std::max(edge.a.Y, edge.b.Y))
            return -1;
        if (edge.a.Y <= point.Y) {
            if (edge.b.Y > point.Y && cross > 0) ++winding;  // upward, the point left of it
        } else if (edge.b.Y <= point.Y && cross < 0) {
            --winding;  // downward, the point right of it
        }
    }
    return winding != 0 ? 1 : 0;
}

namespace {

// Equal up to the vertex each starts at; a ring that passes a vertex twice may be called different
// (the first occurrence is tried only), which only costs a reuse.
bool sameRing(const std::vector<Point2>& a, const std::vector<Point2>& b) {
    if (a.size() != b.size()) return false;
    if (a.empty()) return true;
    const auto start = std::find(b.begin(), b.end(), a.front());
    if (start == b.end()) return false;
    const std::size_t offset = static_cast<std::size_t>(start - b.begin());
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i] != b[(i + offset) % b.size()]) return false;
    return true;
}

}  // namespace

bool samePolygon(const Polygon& a, const Polygon& b) {
    if (!sameRing(a.outer, b.outer) || a.holes.size() != b.holes.size()) return false;
    for (std::size_t h = 0; h < a.holes.size(); ++h)
        if (!sameRing(a.holes[h], b.holes[h])) return false;
    return true;
}

double pathsArea_m2(const ClipperLib::Paths& paths) {
    double area = 0.0;
    for (const ClipperLib::Path& path : paths) area += ClipperLib::Area(path);
    return std::abs(area) / (kClipperUnitsPerMetre * kClipperUnitsPerMetre);
}

}  // namespace cw::generalization::core
