#include "output/PolygonTriangulation.h"

#include "ClipperConvert.h"
#include "geometry/predicates.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace cw::generalization {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

constexpr std::uint32_t kUnassigned = std::numeric_limits<std::uint32_t>::max();

struct VertexInfo {
    std::uint32_t index = kUnassigned;  // CGAL leaves a plain integer info uninitialized
};
struct FaceInfo {
    int parity = -1;  ///< 1 inside, 0 outside, -1 not reached yet
    bool inDomain() const { return parity == 1; }
};

using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel>;
using FaceBaseWithInfo = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, FaceBaseWithInfo>;
using DataStructure = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Exact_predicates_tag: rings that cross (bad input, or rounding after the Boolean operations)
// get an approximate intersection vertex instead of an exception.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, DataStructure, CGAL::Exact_predicates_tag>;
// The "plus" hierarchy also remembers how many input edges cover each triangulation edge (see
// markDomains); it costs about twice the time, so it only runs where the plain one got the area wrong.
using CdtPlus = CGAL::Constrained_triangulation_plus_2<Cdt>;
using FaceHandle = Cdt::Face_handle;

std::size_t coverOf(const Cdt&, const Cdt::Edge&) { return 1; }
std::size_t coverOf(const CdtPlus& cdt, const Cdt::Edge& edge) {
    return cdt.number_of_enclosing_constraints(edge.first->vertex(Cdt::ccw(edge.second)),
                                               edge.first->vertex(Cdt::cw(edge.second)));
}

// Even-odd over the arrangement of all rings: walking from the outside, each constrained edge
// crossed flips inside/outside once per input ring edge that covers it. With CdtPlus, counting the
// cover (rather than flipping once per constrained edge, as the classic CGAL "mark domains" and the
// plain Cdt do) keeps a hole that runs along part of the outer ring right.
template <class Triangulation2>
void markDomains(const Triangulation2& cdt) {
    std::vector<FaceHandle> stack{cdt.infinite_face()};
    cdt.infinite_face()->info().parity = 0;
    while (!stack.empty()) {
        const FaceHandle face = stack.back();
        stack.pop_back();
        for (int i = 0; i < 3; ++i) {
            const FaceHandle neighbour = face->neighbor(i);
            if (neighbour->info().parity != -1) continue;
            std::size_t cover = 0;
            if (cdt.is_constrained(Cdt::Edge(face, i))) cover = coverOf(cdt, Cdt::Edge(face, i));
            neighbour->info().parity = face->info().parity ^ static_cast<int>(cover & 1u);
            stack.push_back(neighbour);
        }
    }
}

bool finite(const Point2& point) { return std::isfinite(point.x) && std::isfinite(point.y); }

double triangleArea_m2(const Triangulation& triangulation) {
    double twiceArea = 0.0;
    for (const auto& [a, b, c] : triangulation.triangles) {
        twiceArea += geometry::orientation(triangulation.points[a], triangulation.points[b], triangulation.points[c]);
    }
    return 0.5 * twiceArea;
}

template <class Triangulation2>
Triangulation triangulateWith(const std::vector<Kernel::Point_2>& cgalPoints,
                              const std::vector<std::pair<std::size_t, std::size_t>>& constraints, bool withBoundary) {
    Triangulation result;
    try {
        Triangulation2 cdt;
        cdt.insert_constraints(cgalPoints.begin(), cgalPoints.end(), constraints.begin(), constraints.end());
        if (cdt.dimension() != 2) return result;  // all points collinear
        markDomains(cdt);

        for (auto face = cdt.finite_faces_begin(); face != cdt.finite_faces_end(); ++face) {
            if (!face->info().inDomain()) continue;
            std::array<std::uint32_t, 3> triangle{};
            for (int i = 0; i < 3; ++i) {
                const auto vertex = face->vertex(i);
                if (vertex->info().index == kUnassigned) {
                    vertex->info().index = static_cast<std::uint32_t>(result.points.size());
                    result.points.emplace_back(vertex->point().x(), vertex->point().y());
                }
                triangle[static_cast<std::size_t>(i)] = vertex->info().index;
            }
            result.triangles.push_back(triangle);
            if (!withBoundary) continue;
            for (int i = 0; i < 3; ++i) {
                const FaceHandle neighbour = face->neighbor(i);
                if (!cdt.is_infinite(neighbour) && neighbour->info().inDomain()) continue;
                // Opposite vertex i runs from vertex ccw(i) to cw(i); the face, being counter-clockwise,
                // lies on its left. The indices of both ends are already assigned above.
                result.boundary.emplace_back(face->vertex(Cdt::ccw(i))->info().index,
                                             face->vertex(Cdt::cw(i))->info().index);
            }
        }
    } catch (const std::exception&) {
        // A CGAL precondition on numerically hopeless input: treat as degenerate.
        result = Triangulation{};
    }
    return result;
}

}  // namespace

Triangulation triangulateDomain(const Polygon& polygon, bool withBoundary) {
    Triangulation result;

    // Gather every ring's points, then merge equal points so that an edge two rings share exactly
    // (a hole touching the outer ring along an edge) can be recognised and cancelled below.
    std::vector<Point2> points;
    std::vector<std::pair<std::size_t, std::size_t>> edges;
    const auto addRing = [&](const Ring& ring) {
        const std::size_t first = points.size();
        for (const Point2& point : ring) {
            if (finite(point)) points.push_back(point);
        }
        const std::size_t count = points.size() - first;
        if (count < 3) {
            points.resize(first);
            return;
        }
        for (std::size_t i = 0; i < count; ++i) edges.emplace_back(first + i, first + (i + 1) % count);
    };
    addRing(polygon.outer);
    if (edges.empty()) return result;
    for (const Ring& hole : polygon.holes) addRing(hole);

    std::vector<std::size_t> order(points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto lexLess = [&](std::size_t a, std::size_t b) {
        return points[a].x < points[b].x || (points[a].x == points[b].x && points[a].y < points[b].y);
    };
    std::sort(order.begin(), order.end(), lexLess);
    std::vector<std::size_t> unique(points.size());
    std::vector<Kernel::Point_2> cgalPoints;
    cgalPoints.reserve(points.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
        if (k == 0 || points[order[k]] != points[order[k - 1]]) {
            cgalPoints.emplace_back(points[order[k]].x, points[order[k]].y);
        }
        unique[order[k]] = cgalPoints.size() - 1;
    }
    if (cgalPoints.size() < 3) return result;

    // Even-odd: an edge given twice bounds nothing, so pairs cancel; zero-length edges vanish.
    std::vector<std::pair<std::size_t, std::size_t>> constraints;
    constraints.reserve(edges.size());
    for (const auto& [a, b] : edges) {
        const std::size_t u = unique[a], v = unique[b];
        if (u != v) constraints.emplace_back(std::min(u, v), std::max(u, v));
    }
    std::sort(constraints.begin(), constraints.end());
    std::size_t kept = 0;
    for (std::size_t i = 0; i < constraints.size();) {
        std::size_t j = i;
        while (j < constraints.size() && constraints[j] == constraints[i]) ++j;
        if ((j - i) % 2 == 1) constraints[kept++] = constraints[i];
        i = j;
    }
    constraints.resize(kept);
    if (constraints.size() < 3) return result;

    const double expected_m2 = area_m2(polygon);
    result = triangulateWith<Cdt>(cgalPoints, constraints, withBoundary);
    // A valid polygon's triangles add up to its area. Where they don't (rings overlapping along
    // part of an edge, crossing rings), redo it counting how often each edge is covered.
    const double scale_m2 = std::max(std::abs(expected_m2), 1e-6);
    if (std::abs(triangleArea_m2(result) - expected_m2) > 1e-9 * scale_m2) {
        result = triangulateWith<CdtPlus>(cgalPoints, constraints, withBoundary);
    }
    return result;
}

}  // namespace cw::generalization
