// The generalization's geometry kernel (src/geometry): boxes, predicates, the uniform grid and the
// convex hull, checked by their invariants and against brute force on seeded random input.
#include "geometry/Box2.h"
#include "geometry/UniformGrid.h"
#include "geometry/convexHull.h"
#include "geometry/distance.h"
#include "geometry/predicates.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <boost/multiprecision/cpp_int.hpp>

namespace cw::generalization::geometry {
namespace {

// mt19937_64's sequence is fixed by the standard; the standard distributions are not, so draw
// uniforms from the raw bits: the same seed gives the same cases with any library.
class Draw {
public:
    explicit Draw(std::uint64_t seed) : m_engine(seed) {}
    double uniform(double low, double high) {
        return low + (high - low) * (static_cast<double>(m_engine() >> 11) * 0x1.0p-53);
    }
    Point2 point(double low, double high) { return {uniform(low, high), uniform(low, high)}; }
    Box2 box(double low, double high, double maxSide) {
        Box2 box;
        box.add(point(low, high));
        box.add(box.min + Point2{uniform(0.0, maxSide), uniform(0.0, maxSide)});
        return box;
    }

private:
    std::mt19937_64 m_engine;
};

// The sign of orientation(a, b, c) in exact rational arithmetic (every double is a rational).
int exactSign(Point2 a, Point2 b, Point2 c) {
    using boost::multiprecision::cpp_rational;
    const cpp_rational value = (cpp_rational(b.x) - cpp_rational(a.x)) * (cpp_rational(c.y) - cpp_rational(a.y)) -
                               (cpp_rational(b.y) - cpp_rational(a.y)) * (cpp_rational(c.x) - cpp_rational(a.x));
    return value > 0 ? 1 : value < 0 ? -1 : 0;
}

int sign(double value) { return value > 0.0 ? 1 : value < 0.0 ? -1 : 0; }

// ---- Box2 -------------------------------------------------------------------------------------

TEST(GeometryBox, DefaultIsEmptyAndAddingMakesItThePoint) {
    Box2 box;
    EXPECT_TRUE(box.empty());
    EXPECT_FALSE(box.contains({0.0, 0.0}));
    EXPECT_FALSE(box.overlaps(box));
    EXPECT_TRUE(box.expanded(5.0).empty());
    box.add({2.0, -1.0});
    EXPECT_FALSE(box.empty());
    EXPECT_EQ(box.min, (Point2{2.0, -1.0}));
    EXPECT_EQ(box.max, (Point2{2.0, -1.0}));
    EXPECT_TRUE(box.contains({2.0, -1.0}));
    EXPECT_TRUE(box.overlaps(box));
}

TEST(GeometryBox, UnionHoldsBothAndIsTheSmallestSuch) {
    Draw draw(11);
    for (int i = 0; i < 1000; ++i) {
        const Box2 a = draw.box(-100.0, 100.0, 50.0);
        const Box2 b = draw.box(-100.0, 100.0, 50.0);
        Box2 both = a;
        both.add(b);
        EXPECT_EQ(both.min, glm::min(a.min, b.min));
        EXPECT_EQ(both.max, glm::max(a.max, b.max));
        for (const Point2 corner : {a.min, a.max, b.min, b.max}) EXPECT_TRUE(both.contains(corner));
        Box2 same = a;
        same.add(Box2{});  // the empty box adds nothing
        EXPECT_EQ(same.min, a.min);
        EXPECT_EQ(same.max, a.max);
    }
}

TEST(GeometryBox, OverlapIsANonEmptyIntersection) {
    Draw draw(12);
    int overlapping = 0;
    for (int i = 0; i < 5000; ++i) {
        const Box2 a = draw.box(-100.0, 100.0, 60.0);
        const Box2 b = draw.box(-100.0, 100.0, 60.0);
        const Box2 intersection{glm::max(a.min, b.min), glm::min(a.max, b.max)};
        EXPECT_EQ(a.overlaps(b), !intersection.empty());
        EXPECT_EQ(a.overlaps(b), b.overlaps(a));
        if (!intersection.empty()) {
            ++overlapping;
            // Any point of the intersection lies in both.
            const Point2 inside = 0.5 * (intersection.min + intersection.max);
            EXPECT_TRUE(a.contains(inside) && b.contains(inside));
        }
    }
    EXPECT_GT(overlapping, 200);  // both outcomes are exercised (386 of 5000 with this seed)
    EXPECT_LT(overlapping, 4500);
    // Touching edges count: the boxes are closed.
    EXPECT_TRUE((Box2{{0.0, 0.0}, {1.0, 1.0}}).overlaps(Box2{{1.0, 0.5}, {2.0, 2.0}}));
}

TEST(GeometryBox, DistanceIsZeroExactlyOnTheBox) {
    const Box2 box{{0.0, 0.0}, {10.0, 4.0}};
    EXPECT_EQ(box.squaredDistanceTo({5.0, 2.0}), 0.0);
    EXPECT_EQ(box.squaredDistanceTo({10.0, 4.0}), 0.0);
    EXPECT_DOUBLE_EQ(box.squaredDistanceTo({13.0, 8.0}), 25.0);
    EXPECT_DOUBLE_EQ(box.squaredDistanceTo({-2.0, 1.0}), 4.0);
    EXPECT_EQ(box.expanded(1.0).min, (Point2{-1.0, -1.0}));
    EXPECT_EQ(boundsOf(Ring{{3.0, 1.0}, {-1.0, 2.0}, {0.0, -4.0}}).max, (Point2{3.0, 2.0}));
}

// ---- predicates -------------------------------------------------------------------------------

// Kettner et al., "Classroom examples of robustness problems in geometric computations": points a
// few ulps from the line through (12, 12) and (24, 24), where the double orientation errs.
TEST(GeometryPredicates, OrientationSignIsExactNearDegenerateInput) {
    const Point2 q{12.0, 12.0};
    const Point2 r{24.0, 24.0};
    const double ulp = 0x1p-53;
    int wrongInDoubles = 0;
    int collinear = 0;
    for (int x = 0; x < 256; ++x) {
        for (int y = 0; y < 256; ++y) {
            const Point2 p{0.5 + x * ulp, 0.5 + y * ulp};
            const int exact = exactSign(p, q, r);
            ASSERT_EQ(orientationSign(p, q, r), exact) << x << ", " << y;
            // The sign is a property of the triangle: it survives a cyclic shift and flips with a swap.
            ASSERT_EQ(orientationSign(q, r, p), exact) << x << ", " << y;
            ASSERT_EQ(orientationSign(r, p, q), exact) << x << ", " << y;
            ASSERT_EQ(orientationSign(q, p, r), -exact) << x << ", " << y;
            wrongInDoubles += sign(orientation(p, q, r)) != exact ? 1 : 0;
            collinear += exact == 0 ? 1 : 0;
        }
    }
    EXPECT_GT(wrongInDoubles, 0);  // the input is degenerate enough that the fast path alone would fail
    EXPECT_EQ(collinear, 256);     // exactly the points with x == y lie on the line
}

TEST(GeometryPredicates, OrientationSignAgreesWithDoublesWhereTheyAreClear) {
    Draw draw(13);
    for (int i = 0; i < 10000; ++i) {
        const Point2 a = draw.point(-1e4, 1e4), b = draw.point(-1e4, 1e4), c = draw.point(-1e4, 1e4);
        EXPECT_EQ(orientationSign(a, b, c), exactSign(a, b, c));
    }
    EXPECT_EQ(orientationSign({0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}), 1);
    EXPECT_EQ(orientationSign({0.0, 0.0}, {1.0, 0.0}, {0.0, -1.0}), -1);
    EXPECT_EQ(orientationSign({0.0, 0.0}, {1.0, 1.0}, {3.0, 3.0}), 0);
    EXPECT_DOUBLE_EQ(orientation({0.0, 0.0}, {2.0, 0.0}, {0.0, 3.0}), 6.0);  // twice the area
    EXPECT_DOUBLE_EQ(cross({2.0, 0.0}, {0.0, 3.0}), 6.0);
}

TEST(GeometryPredicates, SegmentTestsTellCrossingsFromTouches) {
    // A proper crossing.
    EXPECT_TRUE(segmentsCrossProperly({0.0, 0.0}, {2.0, 2.0}, {0.0, 2.0}, {2.0, 0.0}));
    EXPECT_TRUE(segmentsIntersect({0.0, 0.0}, {2.0, 2.0}, {0.0, 2.0}, {2.0, 0.0}));
    // A T: the end of one lies on the other.
    EXPECT_FALSE(segmentsCrossProperly({0.0, 0.0}, {2.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}));
    EXPECT_TRUE(segmentsIntersect({0.0, 0.0}, {2.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}));
    // Collinear: overlapping, touching at an end, apart.
    EXPECT_TRUE(segmentsIntersect({0.0, 0.0}, {2.0, 0.0}, {1.0, 0.0}, {3.0, 0.0}));
    EXPECT_TRUE(segmentsIntersect({0.0, 0.0}, {2.0, 0.0}, {2.0, 0.0}, {3.0, 0.0}));
    EXPECT_FALSE(segmentsIntersect({0.0, 0.0}, {2.0, 0.0}, {2.5, 0.0}, {3.0, 0.0}));
    EXPECT_FALSE(segmentsCrossProperly({0.0, 0.0}, {2.0, 0.0}, {1.0, 0.0}, {3.0, 0.0}));
    // Parallel and apart.
    EXPECT_FALSE(segmentsIntersect({0.0, 0.0}, {2.0, 0.0}, {0.0, 1.0}, {2.0, 1.0}));
}

TEST(GeometryPredicates, SegmentEndingOnAnotherWithinUlpsIsDecidedExactly) {
    // c-d ends within ulps of a-b (the line y = x, running down-left); d is clearly left of it. In
    // doubles, c - a loses the ulps and c looks collinear; only the exact sign tells the sides apart.
    const Point2 a{24.0, 24.0}, b{-12.0, -12.0}, d{1.0, 0.5};
    const double ulp = 0x1p-53;
    int wrongInDoubles = 0;
    for (int k = -8; k <= 8; ++k) {
        const Point2 c{0.5 + k * ulp, 0.5};  // right of a -> b for k < 0, left for k > 0, on it for 0
        EXPECT_EQ(segmentsCrossProperly(a, b, c, d), k < 0) << k;
        EXPECT_EQ(segmentsIntersect(a, b, c, d), k <= 0) << k;
        EXPECT_EQ(segmentsIntersect(c, d, a, b), k <= 0) << k;
        wrongInDoubles += sign(orientation(a, b, c)) != exactSign(a, b, c) ? 1 : 0;
    }
    EXPECT_GT(wrongInDoubles, 0);
}

TEST(GeometryPredicates, CrossingParameterStaysOnTheSegment) {
    EXPECT_DOUBLE_EQ(crossingParameter(1.0, -3.0), 0.25);
    EXPECT_EQ(crossingParameter(0.0, 0.0), 0.5);
    EXPECT_EQ(crossingParameter(1e-300, 1e-300), 0.5);
    EXPECT_EQ(crossingParameter(2.0, 1.0), 1.0);  // same signs (an exact crossing the doubles missed)
}

TEST(GeometryPredicates, RingContainmentIsEvenOdd) {
    const Ring square{{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}};
    EXPECT_TRUE(ringContains(square, {5.0, 5.0}));
    EXPECT_FALSE(ringContains(square, {15.0, 5.0}));
    EXPECT_FALSE(ringContains(square, {5.0, -1.0}));
    // A bow-tie: the two lobes are inside, the point where they cross is not decided by parity.
    const Ring bowTie{{0.0, 0.0}, {10.0, 10.0}, {10.0, 0.0}, {0.0, 10.0}};
    EXPECT_TRUE(ringContains(bowTie, {1.0, 5.0}));
    EXPECT_FALSE(ringContains(bowTie, {5.0, 1.0}));
    EXPECT_FALSE(ringContains(Ring{}, {0.0, 0.0}));
}

TEST(GeometryDistance, PointToSegment) {
    EXPECT_DOUBLE_EQ(distanceToSegment({5.0, 3.0}, {0.0, 0.0}, {10.0, 0.0}), 3.0);   // to the foot
    EXPECT_DOUBLE_EQ(distanceToSegment({13.0, 4.0}, {0.0, 0.0}, {10.0, 0.0}), 5.0);  // to an end
    EXPECT_DOUBLE_EQ(squaredDistanceToSegment({3.0, 4.0}, {0.0, 0.0}, {0.0, 0.0}), 25.0);  // degenerate
}

// ---- the uniform grid -------------------------------------------------------------------------

std::vector<std::uint32_t> bruteForce(const std::vector<Box2>& boxes, const Box2& query) {
    std::vector<std::uint32_t> found;
    for (std::uint32_t i = 0; i < boxes.size(); ++i)
        if (boxes[i].overlaps(query)) found.push_back(i);
    return found;
}

std::vector<std::uint32_t> overlapping(const std::vector<std::uint32_t>& candidates, const std::vector<Box2>& boxes,
                                       const Box2& query) {
    std::vector<std::uint32_t> found;
    for (std::uint32_t i : candidates)
        if (boxes[i].overlaps(query)) found.push_back(i);
    return found;
}

TEST(GeometryGrid, CellsClampWhatLiesOutside) {
    const GridCells cells = GridCells::covering({{0.0, 0.0}, {100.0, 50.0}}, 10.0);
    EXPECT_EQ(cells.columns(), 11);  // floor(100 / 10) + 1: the far edge has its own cell
    EXPECT_EQ(cells.rows(), 6);
    EXPECT_EQ(cells.cellOf({-5.0, -5.0}), 0u);
    EXPECT_EQ(cells.cellOf({1e300, 1e300}), cells.cellCount() - 1);
    EXPECT_EQ(cells.column(std::numeric_limits<double>::quiet_NaN()), 0);
    EXPECT_EQ(cells.cellOf({25.0, 15.0}), cells.index(2, 1));
    // The cap grows the cells instead of the count.
    const GridCells capped = GridCells::covering({{0.0, 0.0}, {1e6, 10.0}}, 1.0, 100);
    EXPECT_LE(capped.columns(), 100);
    EXPECT_EQ(GridCells::covering(Box2{}, 10.0).cellCount(), 1u);
}

TEST(GeometryGrid, QueryFindsOverlappingItemsOnce) {
    const std::vector<Box2> boxes{{{10.0, 10.0}, {20.0, 20.0}},
                                  {{50.0, 50.0}, {450.0, 60.0}},  // spans five cells
                                  {{900.0, 900.0}, {950.0, 950.0}}};
    const UniformGrid grid(GridCells::covering({{0.0, 0.0}, {1000.0, 1000.0}}, 100.0), boxes);
    std::vector<std::uint32_t> items;
    grid.query({{0.0, 0.0}, {500.0, 90.0}}, items);
    EXPECT_EQ(items, (std::vector<std::uint32_t>{0, 1}));
    grid.query({{800.0, 800.0}, {1200.0, 1200.0}}, items);
    EXPECT_EQ(items, (std::vector<std::uint32_t>{2}));
    grid.query({{500.0, 500.0}, {600.0, 600.0}}, items);
    EXPECT_TRUE(items.empty());
    grid.query(Box2{}, items);
    EXPECT_TRUE(items.empty());
}

TEST(GeometryGrid, QueriesEqualBruteForceOnRandomBoxes) {
    Draw draw(14);
    std::vector<Box2> boxes;
    for (int i = 0; i < 2000; ++i) boxes.push_back(draw.box(0.0, 1000.0, 40.0));
    boxes.push_back(Box2{});  // an empty box is never found
    const std::vector<double> cellSizes{7.0, 50.0, 333.0, 5000.0};
    for (const double cell_m : cellSizes) {
        const GridCells cells = GridCells::covering({{0.0, 0.0}, {1000.0, 1000.0}}, cell_m);
        const UniformGrid grid(cells, boxes);
        GrowingGrid growing(cells);
        for (std::uint32_t i = 0; i < boxes.size(); ++i) growing.insert(boxes[i], i);
        std::vector<std::uint32_t> candidates;
        for (int q = 0; q < 300; ++q) {
            // Some queries reach beyond the extent: clamping must still find the items there.
            const Box2 query = draw.box(-200.0, 1100.0, 150.0);
            const std::vector<std::uint32_t> expected = bruteForce(boxes, query);
            grid.query(query, candidates);
            EXPECT_TRUE(std::is_sorted(candidates.begin(), candidates.end()));
            EXPECT_EQ(std::adjacent_find(candidates.begin(), candidates.end()), candidates.end());
            EXPECT_EQ(overlapping(candidates, boxes, query), expected) << "cell " << cell_m;
            std::vector<std::uint32_t> visited;
            growing.visit(query, [&](std::uint32_t id) { return visited.push_back(id), true; });
            std::sort(visited.begin(), visited.end());
            visited.erase(std::unique(visited.begin(), visited.end()), visited.end());
            EXPECT_EQ(overlapping(visited, boxes, query), expected) << "cell " << cell_m;
        }
    }
}

TEST(GeometryGrid, PointQueriesEqualBruteForce) {
    Draw draw(15);
    std::vector<Box2> boxes;
    for (int i = 0; i < 1000; ++i) boxes.push_back(draw.box(0.0, 500.0, 30.0));
    const UniformGrid grid(GridCells::covering({{0.0, 0.0}, {530.0, 530.0}}, 20.0), boxes);
    for (int q = 0; q < 2000; ++q) {
        const Point2 point = draw.point(-50.0, 600.0);
        std::vector<std::uint32_t> found;
        for (std::uint32_t i : grid.itemsAt(point))
            if (boxes[i].contains(point)) found.push_back(i);
        EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
        std::vector<std::uint32_t> expected;
        for (std::uint32_t i = 0; i < boxes.size(); ++i)
            if (boxes[i].contains(point)) expected.push_back(i);
        EXPECT_EQ(found, expected);
    }
}

TEST(GeometryGrid, VisitStopsWhenAskedAndRasterizedItemsStayInTheirCells) {
    const std::vector<Box2> boxes{{{0.0, 0.0}, {100.0, 100.0}}, {{0.0, 0.0}, {100.0, 100.0}}};
    const UniformGrid grid(GridCells::covering({{0.0, 0.0}, {100.0, 100.0}}, 10.0), boxes);
    int calls = 0;
    EXPECT_FALSE(grid.visit({{0.0, 0.0}, {100.0, 100.0}}, [&](std::uint32_t) { return ++calls < 3; }));
    EXPECT_EQ(calls, 3);
    // A rasterizer files an item under the cells it names only (here: the diagonal).
    const GridCells cells = GridCells::covering({{0.0, 0.0}, {99.0, 99.0}}, 10.0);
    const UniformGrid diagonal = UniformGrid::build(cells, 1, [&](std::size_t, auto&& file) {
        for (std::int64_t i = 0; i < cells.columns(); ++i) file(cells.index(i, i));
    });
    EXPECT_EQ(diagonal.itemsAt({55.0, 55.0}).size(), 1u);
    EXPECT_TRUE(diagonal.itemsAt({55.0, 15.0}).empty());
}

// ---- the convex hull --------------------------------------------------------------------------

TEST(GeometryHull, EveryPointLiesInsideTheStrictlyConvexHull) {
    Draw draw(16);
    const auto less = [](Point2 a, Point2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
    const auto orient = [](Point2 o, Point2 a, Point2 b) { return orientation(o, a, b); };
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<Point2> points;
        for (int i = 0; i < 200; ++i) points.push_back(draw.point(-100.0, 100.0));
        const std::vector<Point2> hull = convexHull(points, less, orient);
        ASSERT_GE(hull.size(), 3u);
        for (std::size_t i = 0; i < hull.size(); ++i) {
            const Point2 a = hull[i], b = hull[(i + 1) % hull.size()], c = hull[(i + 2) % hull.size()];
            EXPECT_GT(orientationSign(a, b, c), 0);  // counter-clockwise, no collinear vertex
            for (const Point2& p : points) EXPECT_GE(orientationSign(a, b, p), 0);
            EXPECT_NE(std::find(points.begin(), points.end(), a), points.end());
        }
    }
    // Fewer than three distinct points come back as they are, sorted.
    EXPECT_EQ(convexHull(std::vector<Point2>{{1.0, 0.0}, {0.0, 0.0}, {1.0, 0.0}}, less, orient),
              (std::vector<Point2>{{0.0, 0.0}, {1.0, 0.0}}));
}

}  // namespace
}  // namespace cw::generalization::geometry
