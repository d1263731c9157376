#include "repair/SegmentGraph.h"

#include "geometry/predicates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace cw::generalization::repair {
namespace {

// Cell coordinates packed into one key for the snapping hash.
std::uint64_t cellKey(std::int64_t ix, std::int64_t iy) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
           static_cast<std::uint32_t>(iy);
}

// Open addressing from a cell key to its run [begin, end) in the sorted point order. A hand-made
// table because std::unordered_map allocates per node, which dominates at millions of cells.
class CellRuns {
public:
    explicit CellRuns(std::size_t cells) {
        std::size_t capacity = 16;
        while (capacity < cells * 2) capacity *= 2;
        m_mask = capacity - 1;
        m_keys.assign(capacity, kEmpty);
        m_runs.resize(capacity);
    }
    void insert(std::uint64_t key, std::uint32_t begin, std::uint32_t end) {
        std::size_t slot = hash(key) & m_mask;
        while (m_keys[slot] != kEmpty) slot = (slot + 1) & m_mask;
        m_keys[slot] = key;
        m_runs[slot] = {begin, end};
    }
    std::pair<std::uint32_t, std::uint32_t> find(std::uint64_t key) const {
        std::size_t slot = hash(key) & m_mask;
        while (m_keys[slot] != kEmpty) {
            if (m_keys[slot] == key) return m_runs[slot];
            slot = (slot + 1) & m_mask;
        }
        return {0, 0};
    }

private:
    static constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
    static std::size_t hash(std::uint64_t key) {
        key ^= key >> 33;
        key *= 0xff51afd7ed558ccdULL;
        key ^= key >> 33;
        return static_cast<std::size_t>(key);
    }
    std::size_t m_mask = 0;
    std::vector<std::uint64_t> m_keys;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> m_runs;
};

class UnionFind {
public:
    explicit UnionFind(std::size_t n) : m_parent(n) { std::iota(m_parent.begin(), m_parent.end(), 0u); }
    std::uint32_t find(std::uint32_t i) {
        while (m_parent[i] != i) i = m_parent[i] = m_parent[m_parent[i]];
        return i;
    }
    void unite(std::uint32_t a, std::uint32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) m_parent[std::max(a, b)] = std::min(a, b);  // the lower index leads: deterministic
    }

private:
    std::vector<std::uint32_t> m_parent;
};

Point2 midpoint(const SegmentGraph& graph, const GraphEdge& edge) {
    return 0.5 * (graph.vertices[edge.a] + graph.vertices[edge.b]);
}

}  // namespace

SegmentGraph snapEndpoints(std::span<const LineSegment> segments, double tolerance_m, RepairReport& report) {
    std::vector<Point2> points;
    points.reserve(segments.size() * 2);
    std::vector<std::int64_t> sources;
    sources.reserve(segments.size());
    for (const LineSegment& segment : segments) {
        if (!std::isfinite(segment.a.x) || !std::isfinite(segment.a.y) || !std::isfinite(segment.b.x) ||
            !std::isfinite(segment.b.y)) {
            continue;
        }
        points.push_back(segment.a);
        points.push_back(segment.b);
        sources.push_back(segment.sourceId);
    }
    const double cell_m = std::max(tolerance_m, 1e-9);
    const auto cellX = [&](const Point2& p) { return static_cast<std::int64_t>(std::floor(p.x / cell_m)); };
    const auto cellY = [&](const Point2& p) { return static_cast<std::int64_t>(std::floor(p.y / cell_m)); };

    std::vector<std::pair<std::uint64_t, std::uint32_t>> order(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        order[i] = {cellKey(cellX(points[i]), cellY(points[i])), static_cast<std::uint32_t>(i)};
    }
    std::sort(order.begin(), order.end());
    std::vector<std::uint32_t> runStarts;
    for (std::size_t i = 0; i < order.size(); ++i) {
        if (i == 0 || order[i].first != order[i - 1].first) runStarts.push_back(static_cast<std::uint32_t>(i));
    }
    CellRuns runs(runStarts.size());
    for (std::size_t r = 0; r < runStarts.size(); ++r) {
        const std::uint32_t end = r + 1 < runStarts.size() ? runStarts[r + 1] : static_cast<std::uint32_t>(order.size());
        runs.insert(order[runStarts[r]].first, runStarts[r], end);
    }

    // Each cell meets itself and four of its neighbours (the other four meet it), so every pair
    // closer than the cell size is tested once.
    UnionFind clusters(points.size());
    const double tolerance2 = tolerance_m * tolerance_m;
    constexpr int kForward[4][2] = {{1, -1}, {1, 0}, {1, 1}, {0, 1}};
    for (std::size_t r = 0; r < runStarts.size(); ++r) {
        const std::uint32_t begin = runStarts[r];
        const std::uint32_t end = r + 1 < runStarts.size() ? runStarts[r + 1] : static_cast<std::uint32_t>(order.size());
        for (std::uint32_t i = begin; i < end; ++i) {
            for (std::uint32_t j = i + 1; j < end; ++j) {
                const Point2 d = points[order[i].second] - points[order[j].second];
                if (d.x * d.x + d.y * d.y <= tolerance2) clusters.unite(order[i].second, order[j].second);
            }
        }
        const Point2& first = points[order[begin].second];
        const std::int64_t ix = cellX(first);
        const std::int64_t iy = cellY(first);
        for (const auto& step : kForward) {
            const auto [nb, ne] = runs.find(cellKey(ix + step[0], iy + step[1]));
            for (std::uint32_t i = begin; i < end; ++i) {
                for (std::uint32_t j = nb; j < ne; ++j) {
                    const Point2 d = points[order[i].second] - points[order[j].second];
                    if (d.x * d.x + d.y * d.y <= tolerance2) clusters.unite(order[i].second, order[j].second);
                }
            }
        }
    }

    SegmentGraph graph;
    std::vector<std::uint32_t> vertexOfRoot(points.size(), std::numeric_limits<std::uint32_t>::max());
    std::vector<std::uint32_t> vertexOfPoint(points.size());
    std::vector<std::uint32_t> members;
    // Vertices are numbered in grid order, so that neighbours in the plane are neighbours in memory
    // for every later step (loose data comes in any order).
    for (const auto& [cell, i] : order) {
        const std::uint32_t root = clusters.find(static_cast<std::uint32_t>(i));
        if (vertexOfRoot[root] == std::numeric_limits<std::uint32_t>::max()) {
            vertexOfRoot[root] = static_cast<std::uint32_t>(graph.vertices.size());
            graph.vertices.emplace_back(0.0);
            members.push_back(0);
        }
        const std::uint32_t vertex = vertexOfRoot[root];
        vertexOfPoint[i] = vertex;
        graph.vertices[vertex] += points[i];
        ++members[vertex];
    }
    for (std::size_t v = 0; v < graph.vertices.size(); ++v) graph.vertices[v] /= static_cast<double>(members[v]);
    // Two walls meeting at a corner with a gap or a little overshoot: the corner is where their
    // lines cross, not the mean of the two loose ends (which cuts the corner off).
    std::vector<std::uint32_t> firstPoint(graph.vertices.size(), std::numeric_limits<std::uint32_t>::max());
    std::vector<std::uint32_t> secondPoint(graph.vertices.size(), std::numeric_limits<std::uint32_t>::max());
    for (std::uint32_t i = 0; i < points.size(); ++i) {
        const std::uint32_t v = vertexOfPoint[i];
        if (members[v] != 2) continue;
        (firstPoint[v] == std::numeric_limits<std::uint32_t>::max() ? firstPoint[v] : secondPoint[v]) = i;
    }
    for (std::size_t v = 0; v < graph.vertices.size(); ++v) {
        if (members[v] != 2 || firstPoint[v] / 2 == secondPoint[v] / 2) continue;
        const Point2 p = points[firstPoint[v]];
        const Point2 q = points[secondPoint[v]];
        const Point2 r = points[firstPoint[v] ^ 1u] - p;  // along the first segment, away from p
        const Point2 s = points[secondPoint[v] ^ 1u] - q;
        const double cross = geometry::cross(r, s);
        if (std::abs(cross) < 0.2 * glm::length(r) * glm::length(s)) continue;  // nearly collinear: keep the mean
        const Point2 corner = p + r * (((q.x - p.x) * s.y - (q.y - p.y) * s.x) / cross);
        if (glm::length(corner - graph.vertices[v]) <= tolerance_m) graph.vertices[v] = corner;
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (points[i] != graph.vertices[vertexOfPoint[i]]) ++report.snappedEndpoints;
    }

    graph.edges.reserve(sources.size());
    for (std::size_t s = 0; s < sources.size(); ++s) {
        const std::uint32_t a = vertexOfPoint[2 * s];
        const std::uint32_t b = vertexOfPoint[2 * s + 1];
        if (a == b) {
            report.repairs.push_back({RepairKind::RemovedZeroLength, graph.vertices[a], {}});
            continue;
        }
        graph.edges.push_back({a, b, sources[s]});
    }
    return graph;
}

void mergeDuplicates(SegmentGraph& graph, RepairReport& report, const DescribeSource& describe) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(graph.edges.size());
    for (std::size_t e = 0; e < graph.edges.size(); ++e) {
        const GraphEdge& edge = graph.edges[e];
        keys[e] = {(static_cast<std::uint64_t>(std::min(edge.a, edge.b)) << 32) | std::max(edge.a, edge.b),
                   static_cast<std::uint32_t>(e)};
    }
    std::sort(keys.begin(), keys.end());
    // The first of each key stays, and the edges come out in vertex order (locality again).
    std::vector<GraphEdge> kept;
    kept.reserve(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const GraphEdge& edge = graph.edges[keys[i].second];
        if (i == 0 || keys[i].first != keys[i - 1].first) {
            kept.push_back(edge);
            continue;
        }
        std::string what;
        if (describe) what = "merged a duplicate piece of " + describe(edge.source);
        report.repairs.push_back({RepairKind::MergedDuplicate, midpoint(graph, edge), std::move(what)});
    }
    graph.edges = std::move(kept);
}

void applyCuts(SegmentGraph& graph, std::vector<EdgeCut> cuts) {
    if (cuts.empty()) return;
    std::sort(cuts.begin(), cuts.end(), [](const EdgeCut& l, const EdgeCut& r) {
        return l.edge != r.edge ? l.edge < r.edge : l.t < r.t;
    });
    std::vector<GraphEdge> pieces;
    std::size_t c = 0;
    for (std::uint32_t e = 0; e < graph.edges.size(); ++e) {
        const GraphEdge edge = graph.edges[e];
        if (c >= cuts.size() || cuts[c].edge != e) {
            pieces.push_back(edge);
            continue;
        }
        std::uint32_t from = edge.a;
        for (; c < cuts.size() && cuts[c].edge == e; ++c) {
            if (cuts[c].vertex == from || cuts[c].vertex == edge.b) continue;
            pieces.push_back({from, cuts[c].vertex, edge.source});
            from = cuts[c].vertex;
        }
        pieces.push_back({from, edge.b, edge.source});
    }
    graph.edges = std::move(pieces);
}

void splitAtTouches(SegmentGraph& graph, double tolerance_m, RepairReport& report, const DescribeSource& describe) {
    const geometry::UniformGrid grid = segmentGrid(graph, tolerance_m);
    // Vertices that are endpoints, so that a crossing vertex from an earlier step counts too.
    std::vector<bool> used(graph.vertices.size(), false);
    for (const GraphEdge& edge : graph.edges) used[edge.a] = used[edge.b] = true;
    const double tolerance2 = tolerance_m * tolerance_m;
    std::vector<EdgeCut> cuts;
    for (std::uint32_t v = 0; v < graph.vertices.size(); ++v) {
        if (!used[v]) continue;
        const Point2 p = graph.vertices[v];
        double nearest2 = std::numeric_limits<double>::max();
        Point2 onEdge = p;
        for (const std::uint32_t e : grid.itemsAt(p)) {
            const GraphEdge& edge = graph.edges[e];
            if (edge.a == v || edge.b == v) continue;
            const Point2 a = graph.vertices[edge.a];
            const Point2 d = graph.vertices[edge.b] - a;
            const double length2 = d.x * d.x + d.y * d.y;
            const double t = glm::dot(p - a, d) / length2;
            if (t <= 0.0 || t >= 1.0) continue;
            const Point2 offset = p - (a + t * d);
            if (offset.x * offset.x + offset.y * offset.y > tolerance2) continue;
            const double distance2 = offset.x * offset.x + offset.y * offset.y;
            if (distance2 < nearest2) {
                nearest2 = distance2;
                onEdge = a + t * d;
            }
            cuts.push_back({e, t, v});
            std::string what;
            if (describe) {
                // Which line ends here is only known to the caller's graph; name the cut one.
                what = "cut " + describe(edge.source) + " where another line touches it";
            }
            report.repairs.push_back({RepairKind::SplitAtTouch, p, std::move(what)});
        }
        // The end that stopped short (or ran a little past) now lies on the wall it meets.
        graph.vertices[v] = onEdge;
    }
    applyCuts(graph, std::move(cuts));
}

void splitAtCrossings(SegmentGraph& graph, double tolerance_m, RepairReport& report, const DescribeSource& describe) {
    const geometry::UniformGrid grid = segmentGrid(graph, 0.0);
    const double tolerance2 = tolerance_m * tolerance_m;
    std::vector<EdgeCut> cuts;
    for (std::size_t cell = 0; cell < grid.cells().cellCount(); ++cell) {
        const std::span<const std::uint32_t> edges = grid.itemsIn(cell);
        for (std::size_t i = 0; i < edges.size(); ++i) {
            const GraphEdge& e = graph.edges[edges[i]];
            const Point2 a = graph.vertices[e.a];
            const Point2 b = graph.vertices[e.b];
            for (std::size_t j = i + 1; j < edges.size(); ++j) {
                const GraphEdge& f = graph.edges[edges[j]];
                if (f.a == e.a || f.a == e.b || f.b == e.a || f.b == e.b) continue;
                const Point2 c = graph.vertices[f.a];
                const Point2 d = graph.vertices[f.b];
                if (std::max(c.x, d.x) < std::min(a.x, b.x) || std::min(c.x, d.x) > std::max(a.x, b.x) ||
                    std::max(c.y, d.y) < std::min(a.y, b.y) || std::min(c.y, d.y) > std::max(a.y, b.y)) {
                    continue;
                }
                // Whether they cross decides the topology: exactly. Where they cut each other is a
                // construction, in doubles.
                if (!geometry::segmentsCrossProperly(a, b, c, d)) continue;
                using geometry::orientation;
                const double t = geometry::crossingParameter(orientation(c, d, a), orientation(c, d, b));  // along a -> b
                const double u = geometry::crossingParameter(orientation(a, b, c), orientation(a, b, d));  // along c -> d
                const Point2 p = a + t * (b - a);
                if (grid.cells().cellOf(p) != cell) continue;  // the pair shares several cells: cut it in one
                std::uint32_t vertex = std::numeric_limits<std::uint32_t>::max();
                for (const std::uint32_t end : {e.a, e.b, f.a, f.b}) {
                    const Point2 offset = graph.vertices[end] - p;
                    if (offset.x * offset.x + offset.y * offset.y <= tolerance2) {
                        vertex = end;
                        break;
                    }
                }
                if (vertex == std::numeric_limits<std::uint32_t>::max()) {
                    vertex = static_cast<std::uint32_t>(graph.vertices.size());
                    graph.vertices.push_back(p);
                }
                cuts.push_back({edges[i], t, vertex});
                cuts.push_back({edges[j], u, vertex});
                std::string what;
                if (describe) {
                    what = "cut " + describe(std::min(e.source, f.source)) + " and " + describe(std::max(e.source, f.source)) +
                           " where they cross";
                }
                report.repairs.push_back({RepairKind::SplitAtCrossing, p, std::move(what)});
            }
        }
    }
    applyCuts(graph, std::move(cuts));
}

geometry::UniformGrid segmentGrid(const SegmentGraph& graph, double pad_m) {
    if (graph.edges.empty()) return {};
    Point2 lo(std::numeric_limits<double>::max());
    Point2 hi(std::numeric_limits<double>::lowest());
    double totalLength_m = 0.0;
    for (const GraphEdge& edge : graph.edges) {
        const Point2 a = graph.vertices[edge.a];
        const Point2 b = graph.vertices[edge.b];
        lo = glm::min(lo, glm::min(a, b));
        hi = glm::max(hi, glm::max(a, b));
        totalLength_m += glm::length(b - a);
    }
    lo -= Point2(pad_m);
    hi += Point2(pad_m);
    // About one edge length per cell keeps each cell to a handful of edges; the floor on the cell
    // keeps the grid within a few cells per edge when edges are tiny against the extent (so no cap).
    const double meanLength_m = totalLength_m / static_cast<double>(graph.edges.size());
    const Point2 extent = glm::max(hi - lo, Point2(1e-6));
    const double minCell_m = std::sqrt(extent.x * extent.y / (4.0 * static_cast<double>(graph.edges.size()) + 16.0));
    const double cell_m = std::max({meanLength_m + 2.0 * pad_m, minCell_m, 1e-6});
    const geometry::GridCells cells(lo, extent, cell_m, geometry::GridCells::kUncapped);

    return geometry::UniformGrid::build(cells, graph.edges.size(), [&](std::size_t e, auto&& file) {
        const Point2 a = graph.vertices[graph.edges[e].a];
        const Point2 b = graph.vertices[graph.edges[e].b];
        const Point2 boxLo = glm::min(a, b) - Point2(pad_m);
        const Point2 boxHi = glm::max(a, b) + Point2(pad_m);
        const std::int64_t x0 = cells.column(boxLo.x), x1 = cells.column(boxHi.x);
        const std::int64_t y0 = cells.row(boxLo.y), y1 = cells.row(boxHi.y);
        for (std::int64_t y = y0; y <= y1; ++y) {
            // Only the columns the segment's padded band crosses in this row.
            std::int64_t cx0 = x0;
            std::int64_t cx1 = x1;
            if (a.y != b.y) {
                const double bandLo = cells.origin().y + static_cast<double>(y) * cell_m - pad_m;
                const double bandHi = bandLo + cell_m + 2.0 * pad_m;
                const double t0 = std::clamp((bandLo - a.y) / (b.y - a.y), 0.0, 1.0);
                const double t1 = std::clamp((bandHi - a.y) / (b.y - a.y), 0.0, 1.0);
                const double xa = a.x + t0 * (b.x - a.x);
                const double xb = a.x + t1 * (b.x - a.x);
                cx0 = std::clamp(cells.column(std::min(xa, xb) - pad_m), x0, x1);
                cx1 = std::clamp(cells.column(std::max(xa, xb) + pad_m), x0, x1);
            }
            for (std::int64_t x = cx0; x <= cx1; ++x) file(cells.index(x, y));
        }
    });
}

}  // namespace cw::generalization::repair
