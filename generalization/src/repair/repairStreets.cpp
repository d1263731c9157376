// Street repair (seed 001 §2: "extending disconnected line segments and computing proper line
// intersections", plus "simple manual intervention for joining street segments").
//
// The rules, in order:
//  1. Manual joins first: each end moves to a street end within 1 m, else to the nearest point of
//     a street within streetExtension_m (an end with no street that near is reported and kept).
//  2. Ends within snapTolerance_m are one node; duplicates and collinear overlaps merge; a street
//     is cut where another one ends on it (T-junction) and where two cross (a new node).
//  3. A dead end (a node of one street piece) is extended along its last piece to the first street
//     the ray meets within streetExtension_m: it is cut there and the gap filled. "Meets" means the
//     ray crosses a street or passes within snapTolerance_m of a street's end.
//  4. A dead end whose ray meets a street only between one and two times streetExtension_m is
//     reported (DeadEndNearStreet) and left; one meeting nothing within twice it is a dead end.
//  5. The network comes out as lines between junctions, each keeping its source street.

#include <cw/generalization/import.h>
#include <cw/generalization/repair.h>

#include "geometry/Box2.h"
#include "geometry/predicates.h"
#include "repair/SegmentGraph.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace cw::generalization {
namespace {

using repair::GraphEdge;
using repair::SegmentGraph;

constexpr std::uint32_t kNone = 0xffffffffu;

std::string metres(double value_m) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f m", value_m);
    return text;
}

using geometry::cross;

struct NearestPoint {
    Point2 point{0.0};
    double distance_m = std::numeric_limits<double>::max();
    std::int64_t street = -1;
};

// Joins are drawn by hand at map scale to connect dead ends: a street end within this distance
// wins over any nearer point inside a street.
constexpr double kJoinEndReach_m = 1.0;

NearestPoint nearestOnStreets(Point2 p, std::span<const Road> streets) {
    NearestPoint best;
    for (std::size_t s = 0; s < streets.size(); ++s) {
        if (streets[s].line.empty()) continue;
        for (const Point2 end : {streets[s].line.front(), streets[s].line.back()}) {
            const double distance_m = glm::length(p - end);
            if (distance_m <= kJoinEndReach_m && distance_m < best.distance_m) best = {end, distance_m, static_cast<std::int64_t>(s)};
        }
    }
    if (best.street >= 0) return best;
    for (std::size_t s = 0; s < streets.size(); ++s) {
        const auto& line = streets[s].line;
        for (std::size_t i = 0; i + 1 < line.size(); ++i) {
            const Point2 d = line[i + 1] - line[i];
            const double length2 = glm::dot(d, d);
            const double t = length2 > 0.0 ? std::clamp(glm::dot(p - line[i], d) / length2, 0.0, 1.0) : 0.0;
            const Point2 q = line[i] + t * d;
            const double distance_m = glm::length(p - q);
            if (distance_m < best.distance_m) best = {q, distance_m, static_cast<std::int64_t>(s)};
        }
    }
    return best;
}

// The first street a ray from a dead end meets: its distance, the point and the node there (or
// kNone when the street has to be cut at a new node).
struct RayHit {
    double distance_m = std::numeric_limits<double>::max();
    Point2 point{0.0};
    std::uint32_t edge = kNone;
    double t = 0.0;
    std::uint32_t vertex = kNone;
};

RayHit castRay(const SegmentGraph& graph, const geometry::UniformGrid& grid, std::uint32_t from, std::uint32_t ownEdge,
               Point2 direction, double reach_m, double tolerance_m) {
    const Point2 p = graph.vertices[from];
    const Point2 end = p + direction * reach_m;
    const Point2 r = end - p;
    RayHit best;
    const geometry::Box2 reach = geometry::Box2::around(p, end).expanded(tolerance_m);
    grid.visit(reach, [&](std::uint32_t f) {
        const GraphEdge& edge = graph.edges[f];
        if (f == ownEdge || edge.a == from || edge.b == from) return true;
        const Point2 c = graph.vertices[edge.a];
        const Point2 q = graph.vertices[edge.b] - c;
        const double denominator = cross(r, q);
        if (std::abs(denominator) > 1e-12 * glm::length(r) * glm::length(q)) {
            const double t = cross(c - p, q) / denominator;
            const double w = cross(c - p, r) / denominator;
            if (t > 0.0 && t <= 1.0 && w >= 0.0 && w <= 1.0 && t * reach_m < best.distance_m) {
                const double length_m = glm::length(q);
                best = {t * reach_m, p + t * r, f, w, kNone};
                if (w * length_m <= tolerance_m) best.vertex = edge.a;
                else if ((1.0 - w) * length_m <= tolerance_m) best.vertex = edge.b;
                if (best.vertex != kNone) best.point = graph.vertices[best.vertex];
            }
        }
        for (const std::uint32_t v : {edge.a, edge.b}) {
            const Point2 offset = graph.vertices[v] - p;
            const double along_m = glm::dot(offset, direction);
            if (along_m <= 0.0 || along_m > reach_m || along_m >= best.distance_m) continue;
            if (std::abs(cross(direction, offset)) > tolerance_m) continue;
            best = {along_m, graph.vertices[v], f, 0.0, v};
        }
        return true;
    });
    return best;
}

void extendDeadEnds(SegmentGraph& graph, const RepairOptions& options, RepairReport& report,
                    const repair::DescribeSource& describe) {
    std::vector<std::uint32_t> degree(graph.vertices.size(), 0);
    std::vector<std::uint32_t> lastEdge(graph.vertices.size(), kNone);
    for (std::uint32_t e = 0; e < graph.edges.size(); ++e) {
        ++degree[graph.edges[e].a];
        ++degree[graph.edges[e].b];
        lastEdge[graph.edges[e].a] = lastEdge[graph.edges[e].b] = e;
    }
    const geometry::UniformGrid grid = repair::segmentGrid(graph, 0.0);
    const std::size_t originalVertices = graph.vertices.size();
    std::vector<repair::EdgeCut> cuts;
    std::vector<GraphEdge> added;
    for (std::uint32_t v = 0; v < originalVertices; ++v) {
        if (degree[v] != 1) continue;
        const GraphEdge own = graph.edges[lastEdge[v]];
        const std::uint32_t other = own.a == v ? own.b : own.a;
        const Point2 direction = glm::normalize(graph.vertices[v] - graph.vertices[other]);
        const RayHit hit = castRay(graph, grid, v, lastEdge[v], direction, 2.0 * options.streetExtension_m,
                                   options.snapTolerance_m);
        if (hit.edge == kNone) continue;
        const std::string street = describe(own.source);
        const std::string met = describe(graph.edges[hit.edge].source);
        if (hit.distance_m > options.streetExtension_m) {
            report.ambiguities.push_back({AmbiguityKind::DeadEndNearStreet,
                                          {graph.vertices[v], hit.point},
                                          false,
                                          street + " ends " + metres(hit.distance_m) + " short of " + met +
                                              ", beyond the extension tolerance of " + metres(options.streetExtension_m)});
            continue;
        }
        std::uint32_t target = hit.vertex;
        if (target == kNone) {
            target = static_cast<std::uint32_t>(graph.vertices.size());
            graph.vertices.push_back(hit.point);
            cuts.push_back({hit.edge, hit.t, target});
        }
        added.push_back({v, target, own.source});
        ++degree[v];
        if (target < originalVertices) ++degree[target];
        report.repairs.push_back({RepairKind::ExtendedStreet, graph.vertices[v],
                                  "extended " + street + " by " + metres(hit.distance_m) + " to meet " + met});
    }
    repair::applyCuts(graph, std::move(cuts));
    graph.edges.insert(graph.edges.end(), added.begin(), added.end());
}

// Lines between junctions: a walk stops at nodes that are not plain continuations of one street.
std::vector<std::vector<std::uint32_t>> chainLines(const SegmentGraph& graph, std::vector<std::int64_t>& sources) {
    const std::size_t vertexCount = graph.vertices.size();
    std::vector<std::uint32_t> start(vertexCount + 1, 0);
    for (const GraphEdge& edge : graph.edges) {
        ++start[edge.a + 1];
        ++start[edge.b + 1];
    }
    for (std::size_t v = 1; v <= vertexCount; ++v) start[v] += start[v - 1];
    std::vector<std::uint32_t> incident(start[vertexCount]);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t e = 0; e < graph.edges.size(); ++e) {
        incident[fill[graph.edges[e].a]++] = e;
        incident[fill[graph.edges[e].b]++] = e;
    }
    const auto isBreak = [&](std::uint32_t v) {
        if (start[v + 1] - start[v] != 2) return true;
        return graph.edges[incident[start[v]]].source != graph.edges[incident[start[v] + 1]].source;
    };
    std::vector<bool> visited(graph.edges.size(), false);
    std::vector<std::vector<std::uint32_t>> lines;
    const auto walk = [&](std::uint32_t from, std::uint32_t e) {
        std::vector<std::uint32_t> line{from};
        std::uint32_t v = from;
        while (true) {
            visited[e] = true;
            v = graph.edges[e].a == v ? graph.edges[e].b : graph.edges[e].a;
            line.push_back(v);
            if (v == from || isBreak(v)) break;
            const std::uint32_t next = incident[start[v]] == e ? incident[start[v] + 1] : incident[start[v]];
            if (visited[next]) break;
            e = next;
        }
        sources.push_back(graph.edges[e].source);
        lines.push_back(std::move(line));
    };
    for (std::uint32_t v = 0; v < vertexCount; ++v) {
        if (!isBreak(v)) continue;
        for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
            if (!visited[incident[i]]) walk(v, incident[i]);
        }
    }
    for (std::uint32_t e = 0; e < graph.edges.size(); ++e) {
        if (!visited[e]) walk(graph.edges[e].a, e);  // closed streets with no junction
    }
    return lines;
}

// Interior vertices within `tolerance_m` of the chord of their neighbours carry no shape (an
// extension continues its street in a straight line, a merged overlap leaves its cut point).
void removeRedundantVertices(std::vector<Point2>& line, double tolerance_m, RepairReport& report) {
    std::vector<Point2> kept{line.front()};
    for (std::size_t i = 1; i + 1 < line.size(); ++i) {
        const Point2 prev = kept.back();
        const Point2 chord = line[i + 1] - prev;
        const double length = glm::length(chord);
        const double along = glm::dot(line[i] - prev, chord);
        if (length > 0.0 && along > 0.0 && along < length * length &&
            std::abs(cross(chord, line[i] - prev)) / length <= tolerance_m) {
            report.repairs.push_back({RepairKind::RemovedRedundantVertex, line[i], {}});
            continue;
        }
        kept.push_back(line[i]);
    }
    kept.push_back(line.back());
    line = std::move(kept);
}

}  // namespace

StreetRepair repairStreets(std::span<const Road> streets, std::span<const ManualJoin> joins, const RepairOptions& options) {
    StreetRepair result;
    RepairReport& report = result.report;
    const auto streetCount = static_cast<std::int64_t>(streets.size());
    const auto describe = [&](std::int64_t source) -> std::string {
        if (source >= streetCount) return "join#" + std::to_string(source - streetCount + 1);
        const Road& road = streets[static_cast<std::size_t>(source)];
        std::string label = "street " + (road.sourceId.empty() ? "#" + std::to_string(source + 1) : road.sourceId);
        if (!road.name.empty()) label += " (" + road.name + ")";
        return label;
    };

    std::vector<LineSegment> segments;
    for (std::size_t s = 0; s < streets.size(); ++s) {
        const auto& line = streets[s].line;
        for (std::size_t i = 0; i + 1 < line.size(); ++i) segments.push_back({line[i], line[i + 1], static_cast<std::int64_t>(s)});
    }
    std::vector<int> joinWeights;
    for (std::size_t j = 0; j < joins.size(); ++j) {
        const std::int64_t source = streetCount + static_cast<std::int64_t>(j);
        Point2 ends[2] = {joins[j].from, joins[j].to};
        int weight = 0;
        std::string joined[2];
        for (int k = 0; k < 2; ++k) {
            const NearestPoint nearest = nearestOnStreets(ends[k], streets);
            if (nearest.street >= 0 && nearest.distance_m <= options.streetExtension_m) {
                ends[k] = nearest.point;
                joined[k] = describe(nearest.street);
                weight = std::max(weight, streets[static_cast<std::size_t>(nearest.street)].weight);
            } else {
                joined[k] = "nothing";
                report.ambiguities.push_back({AmbiguityKind::UnmatchedJoin, {ends[k]}, false,
                                              describe(source) + " ends " + metres(nearest.distance_m) +
                                                  " from the nearest street, beyond " + metres(options.streetExtension_m)});
            }
        }
        joinWeights.push_back(weight > 0 ? weight : 2);
        segments.push_back({ends[0], ends[1], source});
        report.repairs.push_back({RepairKind::ManualJoin, ends[0],
                                  describe(source) + " joins " + joined[0] + " to " + joined[1] + " (" +
                                      metres(glm::length(ends[1] - ends[0])) + ")"});
    }
    report.inputEdges = segments.size();

    const double tolerance_m = options.snapTolerance_m;
    SegmentGraph graph = repair::snapEndpoints(segments, tolerance_m, report);
    repair::mergeDuplicates(graph, report, describe);
    repair::splitAtTouches(graph, tolerance_m, report, describe);
    repair::mergeDuplicates(graph, report, describe);
    repair::splitAtCrossings(graph, tolerance_m, report, describe);
    repair::mergeDuplicates(graph, report, describe);
    extendDeadEnds(graph, options, report, describe);
    repair::mergeDuplicates(graph, report, describe);

    std::vector<std::int64_t> sources;
    const auto lines = chainLines(graph, sources);
    for (std::size_t i = 0; i < lines.size(); ++i) {
        Road road;
        if (sources[i] >= streetCount) {
            road.sourceId = describe(sources[i]);
            road.weight = joinWeights[static_cast<std::size_t>(sources[i] - streetCount)];
        } else {
            const Road& from = streets[static_cast<std::size_t>(sources[i])];
            road.sourceId = from.sourceId;
            road.name = from.name;
            road.weight = from.weight;
        }
        for (const std::uint32_t v : lines[i]) road.line.push_back(graph.vertices[v]);
        removeRedundantVertices(road.line, 0.5 * tolerance_m, report);
        result.streets.push_back(std::move(road));
    }
    return result;
}

}  // namespace cw::generalization
