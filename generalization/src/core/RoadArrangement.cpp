#include "core/RoadArrangement.h"

#include "ClipperConvert.h"

#include <CGAL/Arr_batched_point_location.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/exceptions.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <unordered_map>

namespace cw::generalization::core {

namespace {

// Exact constructions: road crossings are computed points, and an inexact kernel would let the
// sweep see inconsistent orders there (the classic arrangement failure on real road data).
using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Traits = CGAL::Arr_segment_traits_2<Kernel>;
// Face data: the index of the face's cell in cells(), -1 for the unbounded and degenerate faces.
using Dcel = CGAL::Arr_face_extended_dcel<Traits, int>;
using Arrangement = CGAL::Arrangement_2<Traits, Dcel>;
using LocationResult = CGAL::Arr_point_location_result<Arrangement>;

Point2 toPoint2(const Kernel::Point_2& point) { return {CGAL::to_double(point.x()), CGAL::to_double(point.y())}; }

// The cell index of a bounded face next to a located vertex or halfedge; -1 if none.
int cellOfFace(Arrangement::Face_const_handle face) { return face->is_unbounded() ? -1 : face->data(); }

int cellOfHalfedge(Arrangement::Halfedge_const_handle halfedge) {
    const int left = cellOfFace(halfedge->face());
    return left >= 0 ? left : cellOfFace(halfedge->twin()->face());
}

int cellOfVertex(Arrangement::Vertex_const_handle vertex) {
    if (vertex->is_isolated()) return cellOfFace(vertex->face());
    auto first = vertex->incident_halfedges();
    auto halfedge = first;
    do {
        const int cell = cellOfHalfedge(halfedge);
        if (cell >= 0) return cell;
    } while (++halfedge != first);
    return -1;
}

struct PointKey {
    std::uint64_t x;
    std::uint64_t y;
    bool operator==(const PointKey&) const = default;
};

struct PointKeyHash {
    std::size_t operator()(const PointKey& key) const { return std::hash<std::uint64_t>{}(key.x * 0x9E3779B97F4A7C15ull ^ key.y); }
};

PointKey keyOf(Point2 point) {
    PointKey key{};
    // +0.0 and -0.0 are the same query point.
    const double x = point.x == 0.0 ? 0.0 : point.x;
    const double y = point.y == 0.0 ? 0.0 : point.y;
    std::memcpy(&key.x, &x, sizeof x);
    std::memcpy(&key.y, &y, sizeof y);
    return key;
}

}  // namespace

struct RoadArrangement::Impl {
    Arrangement arrangement;
    std::vector<Polygon> cells;
};

Point2 snapToGrid(Point2 point) {
    return {std::round(point.x * kClipperUnitsPerMetre) / kClipperUnitsPerMetre,
            std::round(point.y * kClipperUnitsPerMetre) / kClipperUnitsPerMetre};
}

RoadArrangement::RoadArrangement(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
RoadArrangement::RoadArrangement(RoadArrangement&&) noexcept = default;
RoadArrangement& RoadArrangement::operator=(RoadArrangement&&) noexcept = default;
RoadArrangement::~RoadArrangement() = default;

const std::vector<Polygon>& RoadArrangement::cells() const { return m_impl->cells; }
std::size_t RoadArrangement::vertexCount() const { return m_impl->arrangement.number_of_vertices(); }
std::size_t RoadArrangement::edgeCount() const { return m_impl->arrangement.number_of_edges(); }

RoadArrangement RoadArrangement::build(const std::vector<Segment2>& segments, const Box2& frame) {
    auto impl = std::make_unique<Impl>();
    try {
        std::vector<Traits::Curve_2> curves;
        curves.reserve(segments.size() + 4);
        auto addSegment = [&](Point2 a, Point2 b) {
            if (!isFinite(a) || !isFinite(b)) return;
            a = snapToGrid(a);
            b = snapToGrid(b);
            if (a == b) return;  // a zero-length curve is not a valid segment for the traits
            curves.emplace_back(Kernel::Point_2(a.x, a.y), Kernel::Point_2(b.x, b.y));
        };
        for (const Segment2& segment : segments) addSegment(segment.a, segment.b);
        if (!frame.empty() && frame.min.x < frame.max.x && frame.min.y < frame.max.y) {
            const Point2 corners[4] = {frame.min, {frame.max.x, frame.min.y}, frame.max, {frame.min.x, frame.max.y}};
            for (int i = 0; i < 4; ++i) addSegment(corners[i], corners[(i + 1) % 4]);
        }
        // Aggregated insertion: one sweep over all curves, far faster than incremental insertion.
        CGAL::insert(impl->arrangement, curves.begin(), curves.end());

        for (auto face = impl->arrangement.faces_begin(); face != impl->arrangement.faces_end(); ++face) {
            face->set_data(-1);
            if (face->is_unbounded()) continue;
            ClipperLib::Paths paths;
            auto addCcb = [&](Arrangement::Ccb_halfedge_circulator first) {
                ClipperLib::Path path;
                auto halfedge = first;
                do {
                    // A halfedge with this face on both sides is an antenna (a dangling road) or a
                    // bridge: skipping it keeps the ring a closed walk, and the union below removes
                    // what zero-width parts remain.
                    if (halfedge->twin()->face() != halfedge->face())
                        path.push_back(toClipper(toPoint2(halfedge->target()->point())));
                } while (++halfedge != first);
                if (path.size() >= 3) paths.push_back(std::move(path));
            };
            addCcb(face->outer_ccb());
            for (auto inner = face->inner_ccbs_begin(); inner != face->inner_ccbs_end(); ++inner) addCcb(*inner);
            // Outer CCBs run counter-clockwise and inner ones clockwise, so non-zero filling makes the
            // inner ones holes.
            std::vector<Polygon> pieces = polygonsFromPaths(paths);
            if (pieces.empty()) continue;
            // A face is connected, so several pieces only appear where snapping pinched it: keep the largest.
            std::size_t largest = 0;
            double largestArea = -1.0;
            for (std::size_t i = 0; i < pieces.size(); ++i) {
                const double area = area_m2(pieces[i]);
                if (area > largestArea) {
                    largestArea = area;
                    largest = i;
                }
            }
            if (largestArea <= 0.0) continue;
            face->set_data(static_cast<int>(impl->cells.size()));
            impl->cells.push_back(std::move(pieces[largest]));
        }
    } catch (const CGAL::Failure_exception& error) {
        throw std::runtime_error("road arrangement failed in CGAL: " + error.message());
    }
    return RoadArrangement(std::move(impl));
}

std::vector<int> RoadArrangement::locate(const std::vector<Point2>& points) const {
    std::vector<int> cellOfPoint(points.size(), -1);
    // Batched location returns results in sweep order; map them back through the exact coordinates
    // (a double converts to the exact kernel and back unchanged). Equal points are queried once.
    std::unordered_map<PointKey, std::size_t, PointKeyHash> uniqueIndex;
    std::vector<Kernel::Point_2> queries;
    std::vector<std::size_t> uniqueOfPoint(points.size(), SIZE_MAX);
    queries.reserve(points.size());
    uniqueIndex.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (!isFinite(points[i])) continue;
        auto [it, inserted] = uniqueIndex.try_emplace(keyOf(points[i]), queries.size());
        if (inserted) queries.emplace_back(points[i].x, points[i].y);
        uniqueOfPoint[i] = it->second;
    }
    if (queries.empty()) return cellOfPoint;
    std::vector<int> cellOfUnique(queries.size(), -1);
    try {
        std::vector<std::pair<Kernel::Point_2, LocationResult::Type>> results;
        results.reserve(queries.size());
        CGAL::locate(m_impl->arrangement, queries.begin(), queries.end(), std::back_inserter(results));
        for (const auto& [point, location] : results) {
            const auto found = uniqueIndex.find(keyOf(toPoint2(point)));
            if (found == uniqueIndex.end()) continue;
            int cell = -1;
            if (const auto* face = boost::get<Arrangement::Face_const_handle>(&location))
                cell = cellOfFace(*face);
            else if (const auto* halfedge = boost::get<Arrangement::Halfedge_const_handle>(&location))
                cell = cellOfHalfedge(*halfedge);
            else if (const auto* vertex = boost::get<Arrangement::Vertex_const_handle>(&location))
                cell = cellOfVertex(*vertex);
            cellOfUnique[found->second] = cell;
        }
    } catch (const CGAL::Failure_exception& error) {
        throw std::runtime_error("point location failed in CGAL: " + error.message());
    }
    for (std::size_t i = 0; i < points.size(); ++i)
        if (uniqueOfPoint[i] != SIZE_MAX) cellOfPoint[i] = cellOfUnique[uniqueOfPoint[i]];
    return cellOfPoint;
}

}  // namespace cw::generalization::core
