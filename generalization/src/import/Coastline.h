#pragma once
// The sea of an OSM extract from its natural=coastline ways, closed against the extract's bounds as
// osmcoastline closes them against the planet's: land lies on the left of a coastline way.
//
//     std::vector<CoastlineWay> ways = ...;           // collected by the OSM reader
//     appendSea(ways, extractBounds_deg, data);        // sea tiles into data.water, or a warning
//
// Closed rings are islands (counter-clockwise, y north) or water inside land (clockwise); open
// chains are clipped to the bounds (Clipper) and closed along them counter-clockwise; the sea is the
// bounds minus the land, cut into tiles so that no downstream stage meets one polygon the size of
// the extract. A coastline that cannot be closed gives a warning and no sea at all: a wrong sea
// would flood the city.

#include "SourceData.h"
#include "geometry/Box2.h"

#include <cstdint>
#include <span>
#include <vector>

namespace cw::generalization::detail {

/// One natural=coastline way, or one piece of it between node references without a location.
struct CoastlineWay {
    std::int64_t wayId = 0;               ///< the OSM way id, for warnings
    std::vector<std::int64_t> nodeIds;    ///< the node references, in way order
    std::vector<Point2> lonLat_deg;       ///< one per node id: x longitude, y latitude (EPSG:4326)
};

/// A chain end farther than this inside the bounds is a broken coastline. Extract tools cut a way at
/// the bounds by dropping its nodes outside (osmconvert --drop-broken-refs, hard bbox cuts), so a
/// coastline that runs off the extract ends at its last node inside, one segment from the edge:
/// such an end is carried straight on to the nearest edge.
inline constexpr double kMaxCoastEndGap_m = 100.0;
/// Edge of the square tiles the sea is cut into (about: the tiles are square in a local metric
/// approximation of lon/lat, not in the city frame).
inline constexpr double kSeaTile_m = 1000.0;

/// Appends the sea inside `bounds_deg` (lon/lat, the extract's bounds) to data.water as lon/lat
/// polygons "osm:sea", "osm:sea#2", ... in tile order (deterministic), or, when the coastline cannot
/// be closed into land, one warning per problem naming the way ids and no sea. No ways: nothing.
void appendSea(std::span<const CoastlineWay> ways, const geometry::Box2& bounds_deg, SourceData& data);

}  // namespace cw::generalization::detail
