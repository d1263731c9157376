// appendSea(): coastline ways joined into chains, chains closed into land along the extract's
// bounds, the bounds minus the land cut into sea tiles.
//
// The work happens in a local metric frame, an affine map of lon/lat (equirectangular about the
// bounds' centre): straight lines, sides and orientation are those of lon/lat, and Clipper's
// millimetre grid (ClipperConvert.h) fits the coordinates. The tiles go back to lon/lat, and the
// merge step projects them like every other water area.

#include "Coastline.h"

#include "ClipperConvert.h"
#include "cutIntoTiles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <unordered_map>

namespace cw::generalization::detail {

namespace {

using ClipperLib::IntPoint;
using ClipperLib::Path;
using ClipperLib::Paths;
using geometry::Box2;

// The working frame needs no geodetic precision, only a metric scale for the gap and tile sizes.
constexpr double kMetresPerDegreeLat = 111'320.0;
// How far beyond the bounds a carried-on chain end goes, so that Clipper sees a proper crossing.
constexpr double kBeyondBounds_m = 1.0;
// Clipped ends lie on the bounds up to Clipper's rounding of the intersection point.
constexpr double kOnBounds_m = 0.01;
// Pieces of the sea this small are rounding slivers along a tile edge, not sea.
constexpr double kMinSeaPiece_m2 = 1.0;

struct LocalFrame {
    Point2 centre_deg;
    Point2 metresPerDegree;

    explicit LocalFrame(const Box2& bounds_deg)
        : centre_deg(0.5 * (bounds_deg.min + bounds_deg.max)),
          metresPerDegree(kMetresPerDegreeLat * std::cos(centre_deg.y * std::numbers::pi / 180.0), kMetresPerDegreeLat) {}

    Point2 toLocal_m(Point2 lonLat_deg) const { return (lonLat_deg - centre_deg) * metresPerDegree; }
    Point2 toLonLat_deg(Point2 local_m) const { return local_m / metresPerDegree + centre_deg; }
};

/// Coastline ways joined end to end, land on the left.
struct Chain {
    std::vector<std::int64_t> wayIds;
    std::vector<Point2> points_m;  // local frame; a closed chain does not repeat its first point
    bool closed = false;
};

std::string wayList(std::vector<std::int64_t> ids) {
    std::string list;
    for (const std::int64_t id : ids) list += (list.empty() ? "osm:w" : ",osm:w") + std::to_string(id);
    return list;
}

// Chains by shared end node ids, in order of their first way (the input order is by way id). Two
// ways that start (or end) at one node make the joining ambiguous: nullopt, with a warning.
std::optional<std::vector<Chain>> joinChains(std::span<const CoastlineWay> ways, const LocalFrame& frame, SourceData& data) {
    std::unordered_map<std::int64_t, std::size_t> byStart, byEnd;
    bool forked = false;
    for (std::size_t i = 0; i < ways.size(); ++i) {
        const auto [start, freshStart] = byStart.emplace(ways[i].nodeIds.front(), i);
        const auto [end, freshEnd] = byEnd.emplace(ways[i].nodeIds.back(), i);
        if (freshStart && freshEnd) continue;
        const std::size_t other = freshStart ? end->second : start->second;
        data.warn(wayList({ways[other].wayId, ways[i].wayId}), "coastline ways fork at a node: no sea");
        forked = true;
    }
    if (forked) return std::nullopt;

    std::vector<bool> used(ways.size(), false);
    const auto follow = [&](std::size_t first) {
        Chain chain;
        for (std::size_t current = first;;) {
            used[current] = true;
            const CoastlineWay& way = ways[current];
            if (chain.wayIds.empty() || chain.wayIds.back() != way.wayId) chain.wayIds.push_back(way.wayId);
            // A joined way's first node is the previous way's last.
            for (std::size_t k = chain.points_m.empty() ? 0 : 1; k < way.lonLat_deg.size(); ++k)
                chain.points_m.push_back(frame.toLocal_m(way.lonLat_deg[k]));
            const auto next = byStart.find(way.nodeIds.back());
            if (next != byStart.end() && next->second == first) {
                chain.closed = true;
                chain.points_m.pop_back();
                return chain;
            }
            if (next == byStart.end() || used[next->second]) return chain;
            current = next->second;
        }
    };
    std::vector<Chain> chains;
    // Open chains start at a way no other way leads into; what is left then are closed rings.
    for (std::size_t i = 0; i < ways.size(); ++i)
        if (!used[i] && !byEnd.count(ways[i].nodeIds.front())) chains.push_back(follow(i));
    for (std::size_t i = 0; i < ways.size(); ++i)
        if (!used[i]) chains.push_back(follow(i));
    return chains;
}

// The distance from a point inside the bounds to their edge, and the point just beyond the nearest
// edge, straight across it.
std::pair<double, Point2> nearestExit(Point2 point, const Box2& bounds) {
    const std::array<double, 4> gaps{point.y - bounds.min.y, bounds.max.x - point.x, bounds.max.y - point.y,
                                     point.x - bounds.min.x};
    const auto nearest = static_cast<std::size_t>(std::min_element(gaps.begin(), gaps.end()) - gaps.begin());
    const std::array<Point2, 4> outward{Point2{0, -1}, Point2{1, 0}, Point2{0, 1}, Point2{-1, 0}};
    return {gaps[nearest], point + (gaps[nearest] + kBeyondBounds_m) * outward[nearest]};
}

// Carries both ends of an open chain out of the bounds (see kMaxCoastEndGap_m); false when an end
// lies too far inside them.
bool carryEndsOutOfBounds(Chain& chain, const Box2& bounds) {
    for (const bool atStart : {true, false}) {
        const Point2 end = atStart ? chain.points_m.front() : chain.points_m.back();
        if (!bounds.contains(end)) continue;
        const auto [gap_m, beyond] = nearestExit(end, bounds);
        if (gap_m > kMaxCoastEndGap_m) return false;
        if (atStart) chain.points_m.insert(chain.points_m.begin(), beyond);
        else chain.points_m.push_back(beyond);
    }
    return true;
}

Path rectanglePath(const Box2& box) {
    return {toClipper(box.min), toClipper({box.max.x, box.min.y}), toClipper(box.max), toClipper({box.min.x, box.max.y})};
}

// Where `point` lies along the path: segment index plus the fraction along that segment.
double positionAlong(const IntPoint& point, const Path& path) {
    double best = std::numeric_limits<double>::infinity(), position = 0.0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        const Point2 a = fromClipper(path[i]), b = fromClipper(path[i + 1]), p = fromClipper(point);
        const Point2 ab = b - a;
        const double length2 = ab.x * ab.x + ab.y * ab.y;
        const double t = length2 > 0.0 ? std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / length2, 0.0, 1.0) : 0.0;
        const Point2 offset = p - (a + t * ab);
        const double distance2 = offset.x * offset.x + offset.y * offset.y;
        if (distance2 < best) best = distance2, position = static_cast<double>(i) + t;
    }
    return position;
}

// Position along the bounds' edge, metres counter-clockwise from the lower left corner; nullopt
// for a point off the edge.
std::optional<double> positionOnBounds_m(Point2 point, const Box2& bounds) {
    if (!bounds.expanded(kOnBounds_m).contains(point)) return std::nullopt;
    const Point2 size = bounds.size();
    const std::array<double, 4> gaps{point.y - bounds.min.y, bounds.max.x - point.x, bounds.max.y - point.y,
                                     point.x - bounds.min.x};
    const auto edge = static_cast<std::size_t>(std::min_element(gaps.begin(), gaps.end()) - gaps.begin());
    if (std::abs(gaps[edge]) > kOnBounds_m) return std::nullopt;
    const std::array<double, 4> positions{point.x - bounds.min.x, size.x + point.y - bounds.min.y,
                                          size.x + size.y + bounds.max.x - point.x,
                                          2.0 * size.x + size.y + bounds.max.y - point.y};
    return std::clamp(positions[edge], 0.0, 2.0 * (size.x + size.y));
}

// The parts of an open chain inside the bounds, each running the chain's way, in chain order.
// Clipper returns clipped open paths in any order and either direction, so each is turned by where
// its ends lie along the chain. It can also split a path where a horizontal edge ends it (Clipper 1
// on a chain end carried across a vertical edge), returning a stub that overlaps the full piece:
// a piece within another's span along the chain is dropped, and pieces meeting inside the bounds
// are joined.
Paths clipToBounds(const Path& chain, const Box2& bounds) {
    ClipperLib::Clipper clipper;
    clipper.AddPath(chain, ClipperLib::ptSubject, false);
    clipper.AddPath(rectanglePath(bounds), ClipperLib::ptClip, true);
    ClipperLib::PolyTree tree;
    clipper.Execute(ClipperLib::ctIntersection, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    Paths clipped;
    ClipperLib::OpenPathsFromPolyTree(tree, clipped);
    struct Span {
        double from, to;  // positionAlong() of its ends
        Path path;
    };
    std::vector<Span> spans;
    for (Path& path : clipped) {
        if (path.size() < 2) continue;
        double from = positionAlong(path.front(), chain), to = positionAlong(path.back(), chain);
        if (from > to) std::reverse(path.begin(), path.end()), std::swap(from, to);
        spans.push_back({from, to, std::move(path)});
    }
    std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.from != b.from ? a.from < b.from : a.to > b.to; });
    constexpr double kSameSpot = 1e-9;  // in segments along the chain
    Paths pieces;
    double reached = -1.0;
    for (Span& span : spans) {
        if (!pieces.empty() && span.to <= reached + kSameSpot) continue;
        if (!pieces.empty() && span.from <= reached + kSameSpot && !positionOnBounds_m(fromClipper(span.path.front()), bounds)) {
            pieces.back().insert(pieces.back().end(), span.path.begin() + 1, span.path.end());
        } else {
            pieces.push_back(std::move(span.path));
        }
        reached = span.to;
    }
    return pieces;
}

struct Crossing {
    double position_m = 0.0;  // along the bounds, see positionOnBounds_m()
    std::size_t piece = 0;
    bool entry = false;
};

// The land rings of the clipped pieces: from each piece's exit counter-clockwise along the bounds
// to the next entry, so the land stays on the left. Entries and exits must alternate along the
// bounds; otherwise the coastline's directions disagree and nullopt is returned.
std::optional<Paths> closeAlongBounds(const Paths& pieces, const Box2& bounds) {
    std::vector<Crossing> crossings;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const std::optional<double> entry = positionOnBounds_m(fromClipper(pieces[i].front()), bounds);
        const std::optional<double> exit = positionOnBounds_m(fromClipper(pieces[i].back()), bounds);
        if (!entry || !exit) return std::nullopt;
        crossings.push_back({*entry, i, true});
        crossings.push_back({*exit, i, false});
    }
    // At one position an exit comes first: a chain leaving where the next one enters.
    std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) {
        return a.position_m != b.position_m ? a.position_m < b.position_m : (a.entry != b.entry ? !a.entry : a.piece < b.piece);
    });
    const std::size_t count = crossings.size();
    std::vector<std::size_t> nextCrossing(pieces.size());  // piece -> index of the entry after its exit
    for (std::size_t k = 0; k < count; ++k) {
        if (crossings[k].entry == crossings[(k + 1) % count].entry) return std::nullopt;
        if (!crossings[k].entry) nextCrossing[crossings[k].piece] = (k + 1) % count;
    }
    const Point2 size = bounds.size();
    const double perimeter_m = 2.0 * (size.x + size.y);
    const std::array<std::pair<double, Point2>, 4> corners{{{0.0, bounds.min},
                                                            {size.x, {bounds.max.x, bounds.min.y}},
                                                            {size.x + size.y, bounds.max},
                                                            {2.0 * size.x + size.y, {bounds.min.x, bounds.max.y}}}};
    const auto ccwOffset = [&](double from_m, double to_m) { return std::fmod(to_m - from_m + perimeter_m, perimeter_m); };
    Paths rings;
    std::vector<bool> used(pieces.size(), false);
    for (std::size_t first = 0; first < pieces.size(); ++first) {
        if (used[first]) continue;
        Path ring;
        for (std::size_t piece = first; !used[piece];) {
            used[piece] = true;
            ring.insert(ring.end(), pieces[piece].begin(), pieces[piece].end());
            const double exit_m = *positionOnBounds_m(fromClipper(pieces[piece].back()), bounds);
            const Crossing& entry = crossings[nextCrossing[piece]];
            const double span_m = ccwOffset(exit_m, entry.position_m);
            std::vector<std::pair<double, Point2>> passed;
            for (const auto& [corner_m, corner] : corners) {
                const double offset_m = ccwOffset(exit_m, corner_m);
                if (offset_m > 0.0 && offset_m < span_m) passed.emplace_back(offset_m, corner);
            }
            std::sort(passed.begin(), passed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
            for (const auto& [offset_m, corner] : passed) ring.push_back(toClipper(corner));
            piece = entry.piece;
        }
        rings.push_back(std::move(ring));
    }
    return rings;
}

// The land inside the bounds as oriented rings (non-zero winding above zero is land), or nullopt
// after warning why there is none to trust.
std::optional<Paths> landRings(std::vector<Chain>& chains, const Box2& bounds, SourceData& data) {
    Paths rings, pieces;
    bool broken = false;
    for (Chain& chain : chains) {
        if (chain.closed) {
            if (chain.points_m.size() >= 3) rings.push_back(toClipperPath(chain.points_m));
            continue;
        }
        if (!carryEndsOutOfBounds(chain, bounds)) {
            data.warn(wayList(chain.wayIds), "coastline neither closes nor reaches the extract's bounds: no sea");
            broken = true;
            continue;
        }
        Path path;
        for (const Point2& point : chain.points_m) path.push_back(toClipper(point));
        for (Path& piece : clipToBounds(path, bounds)) pieces.push_back(std::move(piece));
    }
    if (broken) return std::nullopt;
    std::vector<std::int64_t> allWays;
    for (const Chain& chain : chains) allWays.insert(allWays.end(), chain.wayIds.begin(), chain.wayIds.end());
    std::sort(allWays.begin(), allWays.end());
    allWays.erase(std::unique(allWays.begin(), allWays.end()), allWays.end());
    std::optional<Paths> closed = closeAlongBounds(pieces, bounds);
    if (!closed) {
        data.warn(wayList(allWays), "coastline directions disagree along the extract's bounds: no sea");
        return std::nullopt;
    }
    if (pieces.empty()) {
        const Box2 ringBounds = boundsOf(rings);
        if (!ringBounds.overlaps(bounds)) {
            data.warn(wayList(allWays), "coastline lies outside the extract's bounds: no sea");
            return std::nullopt;
        }
        // Only closed rings: what lies outside them is land when the largest one is water (clockwise).
        const auto largest = std::max_element(rings.begin(), rings.end(), [](const Path& a, const Path& b) {
            return std::abs(ClipperLib::Area(a)) < std::abs(ClipperLib::Area(b));
        });
        if (!ClipperLib::Orientation(*largest)) rings.push_back(rectanglePath(bounds));
    }
    rings.insert(rings.end(), closed->begin(), closed->end());
    return rings;
}

// The bounds minus the land, cut into tiles, back in lon/lat.
std::vector<Polygon> seaTiles(const Paths& land, const Box2& bounds, const LocalFrame& frame) {
    ClipperLib::Clipper clipper;
    clipper.AddPath(rectanglePath(bounds), ClipperLib::ptSubject, true);
    clipper.AddPaths(land, ClipperLib::ptClip, true);
    Paths sea;
    clipper.Execute(ClipperLib::ctDifference, sea, ClipperLib::pftNonZero, ClipperLib::pftPositive);
    std::vector<Polygon> tiles;
    for (const Paths& tile : cutIntoTiles(sea, bounds.min, kSeaTile_m)) {
        for (Polygon& polygon : polygonsFromPaths(tile)) {
            if (area_m2(polygon) < kMinSeaPiece_m2) continue;
            for (Point2& point : polygon.outer) point = frame.toLonLat_deg(point);
            for (Ring& hole : polygon.holes)
                for (Point2& point : hole) point = frame.toLonLat_deg(point);
            tiles.push_back(std::move(polygon));
        }
    }
    return tiles;
}

}  // namespace

void appendSea(std::span<const CoastlineWay> ways, const geometry::Box2& bounds_deg, SourceData& data) {
    std::vector<CoastlineWay> usable;
    for (const CoastlineWay& way : ways)
        if (way.nodeIds.size() >= 2 && way.nodeIds.size() == way.lonLat_deg.size()) usable.push_back(way);
    if (usable.empty() || bounds_deg.empty() || !bounds_deg.finite()) return;
    std::stable_sort(usable.begin(), usable.end(), [](const CoastlineWay& a, const CoastlineWay& b) { return a.wayId < b.wayId; });

    const LocalFrame frame(bounds_deg);
    const Box2 bounds{frame.toLocal_m(bounds_deg.min), frame.toLocal_m(bounds_deg.max)};
    std::optional<std::vector<Chain>> chains = joinChains(usable, frame, data);
    if (!chains) return;
    std::vector<Polygon> tiles;
    try {
        const std::optional<Paths> land = landRings(*chains, bounds, data);
        if (!land) return;
        tiles = seaTiles(*land, bounds, frame);
    } catch (const std::exception&) {  // Clipper's range check: coordinates no extract has
        data.warn({}, "coastline could not be closed into land: no sea");
        return;
    }
    for (std::size_t i = 0; i < tiles.size(); ++i)
        data.water.push_back(WaterArea{i == 0 ? "osm:sea" : "osm:sea#" + std::to_string(i + 1), std::move(tiles[i])});
}

}  // namespace cw::generalization::detail
