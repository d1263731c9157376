#pragma once
// Small 2D helpers for the synthetic city generator: random draws, oriented boxes, point-in-ring by
// strips. Boxes, predicates and the uniform grids are the generalization kernel's (src/geometry).
// Private to src/synthetic; nothing here is part of the public contract.

#include <cw/generalization/CityModel.h>

#include "geometry/Box2.h"
#include "geometry/UniformGrid.h"
#include "geometry/distance.h"
#include "geometry/predicates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numbers>
#include <random>
#include <vector>

namespace cw::generalization::synthetic {

using geometry::Box2;
using geometry::cross;
using geometry::GrowingGrid;
using geometry::GridCells;
using geometry::UniformGrid;

inline double dot(Point2 a, Point2 b) { return a.x * b.x + a.y * b.y; }
inline double length(Point2 a) { return std::sqrt(dot(a, a)); }
inline Point2 perpLeft(Point2 v) { return {-v.y, v.x}; }
inline Point2 normalized(Point2 v) {
    const double len = length(v);
    return len > 0.0 ? v / len : Point2{1.0, 0.0};
}
inline Point2 polar(double radius_m, double angle_rad) {
    return {radius_m * std::cos(angle_rad), radius_m * std::sin(angle_rad)};
}

/// Our own uniform and normal draws on top of mt19937_64, because the standard distributions are
/// implementation-defined: the same seed must give the same city with any standard library.
class Random {
public:
    explicit Random(std::uint64_t seed) : m_engine(seed) {}
    double uniform() { return static_cast<double>(m_engine() >> 11) * 0x1.0p-53; }
    double uniform(double low, double high) { return low + (high - low) * uniform(); }
    /// Inclusive on both ends.
    int uniformInt(int low, int high) {
        const auto span = static_cast<std::uint64_t>(high - low + 1);
        return low + static_cast<int>(m_engine() % span);
    }
    bool chance(double probability) { return uniform() < probability; }
    double normal() {
        // Box-Muller; 1 - uniform() keeps the logarithm's argument in (0, 1].
        const double radius = std::sqrt(-2.0 * std::log(1.0 - uniform()));
        return radius * std::cos(2.0 * std::numbers::pi * uniform());
    }
    template <typename T>
    void shuffle(std::vector<T>& items) {
        for (std::size_t i = items.size(); i > 1; --i) {
            const std::size_t j = static_cast<std::size_t>(m_engine() % i);
            std::swap(items[i - 1], items[j]);
        }
    }

private:
    std::mt19937_64 m_engine;
};

/// A seed for one independent stream (district, purpose) derived from the city seed (splitmix64),
/// so re-running one stage with other parameters leaves the other stages' draws unchanged.
inline std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/// Proper intersection of segments p0-p1 and q0-q1: parameters t on p, s on q. Parallel: none.
inline bool intersectSegments(Point2 p0, Point2 p1, Point2 q0, Point2 q1, double& t, double& s) {
    const Point2 r = p1 - p0;
    const Point2 d = q1 - q0;
    const double denominator = cross(r, d);
    if (std::abs(denominator) < 1e-12 * (length(r) * length(d) + 1e-30)) return false;
    const Point2 w = q0 - p0;
    t = cross(w, d) / denominator;
    s = cross(w, r) / denominator;
    return t >= 0.0 && t < 1.0 && s >= 0.0 && s <= 1.0;
}

/// An oriented rectangle: the conservative collision shape of (part of) a footprint.
struct Obb {
    Point2 centre{0.0};
    Point2 axis{1.0, 0.0};  ///< unit; the second axis is perpLeft(axis)
    double halfX_m = 0.0;
    double halfY_m = 0.0;

    Box2 bounds() const {
        const double ex = std::abs(axis.x) * halfX_m + std::abs(axis.y) * halfY_m;
        const double ey = std::abs(axis.y) * halfX_m + std::abs(axis.x) * halfY_m;
        return {centre - Point2{ex, ey}, centre + Point2{ex, ey}};
    }
    double circumradius() const { return std::sqrt(halfX_m * halfX_m + halfY_m * halfY_m); }
};

/// Distance between segment a-b and the box (0 where they touch or cross).
inline double segmentObbDistance(const Obb& box, Point2 a, Point2 b) {
    const Point2 axisY = perpLeft(box.axis);
    const Point2 la{dot(a - box.centre, box.axis), dot(a - box.centre, axisY)};
    const Point2 lb{dot(b - box.centre, box.axis), dot(b - box.centre, axisY)};
    const Point2 half{box.halfX_m, box.halfY_m};
    // Liang-Barsky: does the segment enter the box?
    double t0 = 0.0;
    double t1 = 1.0;
    const Point2 d = lb - la;
    bool crosses = true;
    for (int k = 0; k < 2 && crosses; ++k) {
        const double origin = k == 0 ? la.x : la.y;
        const double direction = k == 0 ? d.x : d.y;
        const double extent = k == 0 ? half.x : half.y;
        if (std::abs(direction) < 1e-15) {
            if (std::abs(origin) > extent) crosses = false;
            continue;
        }
        double enter = (-extent - origin) / direction;
        double leave = (extent - origin) / direction;
        if (enter > leave) std::swap(enter, leave);
        t0 = std::max(t0, enter);
        t1 = std::min(t1, leave);
        if (t0 > t1) crosses = false;
    }
    if (crosses) return 0.0;
    auto pointBox = [&](Point2 p) {
        const Point2 outside{std::max(std::abs(p.x) - half.x, 0.0), std::max(std::abs(p.y) - half.y, 0.0)};
        return length(outside);
    };
    double best = std::min(pointBox(la), pointBox(lb));
    for (int corner = 0; corner < 4; ++corner) {
        const Point2 c{(corner & 1) ? half.x : -half.x, (corner & 2) ? half.y : -half.y};
        best = std::min(best, geometry::distanceToSegment(c, la, lb));
    }
    return best;
}

/// Separating-axis test; boxes closer than gap_m count as overlapping.
inline bool obbsOverlap(const Obb& a, const Obb& b, double gap_m) {
    const Point2 axes[4] = {a.axis, perpLeft(a.axis), b.axis, perpLeft(b.axis)};
    const Point2 between = b.centre - a.centre;
    for (const Point2& n : axes) {
        auto radius = [&](const Obb& box) {
            return box.halfX_m * std::abs(dot(box.axis, n)) + box.halfY_m * std::abs(dot(perpLeft(box.axis), n));
        };
        if (std::abs(dot(between, n)) >= radius(a) + radius(b) + gap_m) return false;
    }
    return true;
}

/// A vector with fixed capacity on the stack: footprints are built per lot without allocating.
template <typename T, std::size_t N>
class FixedVector {
public:
    FixedVector() = default;
    FixedVector(std::initializer_list<T> items) { *this = items; }
    FixedVector& operator=(std::initializer_list<T> items) {
        m_size = 0;
        for (const T& item : items) push_back(item);
        return *this;
    }
    void push_back(const T& item) {
        if (m_size < N) m_items[m_size++] = item;
    }
    std::size_t size() const { return m_size; }
    bool empty() const { return m_size == 0; }
    T& operator[](std::size_t i) { return m_items[i]; }
    const T& operator[](std::size_t i) const { return m_items[i]; }
    T& front() { return m_items[0]; }
    const T& front() const { return m_items[0]; }
    T* begin() { return m_items.data(); }
    T* end() { return m_items.data() + m_size; }
    const T* begin() const { return m_items.data(); }
    const T* end() const { return m_items.data() + m_size; }

private:
    std::array<T, N> m_items{};
    std::size_t m_size = 0;
};

}  // namespace cw::generalization::synthetic

namespace cw::generalization::synthetic {

/// Point-in-ring by ray casting over horizontal strips: only the edges that span the point's
/// strip are visited (even-odd rule; points exactly on the boundary may go either way).
class RingLocator {
public:
    RingLocator() = default;
    explicit RingLocator(const Ring& ring) : m_ring(ring) {
        if (m_ring.size() < 3) return;
        for (const Point2& p : m_ring) m_bounds.add(p);
        const int strips = std::clamp(static_cast<int>(m_ring.size() / 4), 1, 512);
        m_stripHeight_m = std::max((m_bounds.max.y - m_bounds.min.y) / strips, 1e-9);
        m_strips.resize(static_cast<std::size_t>(strips));
        for (std::size_t i = 0; i < m_ring.size(); ++i) {
            const Point2 a = m_ring[i];
            const Point2 b = m_ring[(i + 1) % m_ring.size()];
            const int s0 = strip(std::min(a.y, b.y));
            const int s1 = strip(std::max(a.y, b.y));
            for (int s = s0; s <= s1; ++s)
                m_strips[static_cast<std::size_t>(s)].push_back(static_cast<std::uint32_t>(i));
        }
    }
    bool contains(Point2 p) const {
        if (m_strips.empty() || !m_bounds.contains(p)) return false;
        bool inside = false;
        for (const std::uint32_t i : m_strips[static_cast<std::size_t>(strip(p.y))]) {
            if (geometry::rayCrossesEdge(p, m_ring[i], m_ring[(i + 1) % m_ring.size()])) inside = !inside;
        }
        return inside;
    }

private:
    int strip(double y) const {
        return std::clamp(static_cast<int>((y - m_bounds.min.y) / m_stripHeight_m), 0,
                          static_cast<int>(m_strips.size()) - 1);
    }
    Ring m_ring;
    Box2 m_bounds;
    double m_stripHeight_m = 1.0;
    std::vector<std::vector<std::uint32_t>> m_strips;
};

}  // namespace cw::generalization::synthetic
