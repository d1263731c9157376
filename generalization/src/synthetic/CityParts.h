#pragma once
// The records the generator's stages hand each other: districts, road lines, the skeleton's faces
// (regions), district street grids, service lanes and the accepted building footprints.
// Private to src/synthetic.

#include "SyntheticGeometry.h"

#include <array>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

namespace cw::generalization::synthetic {

/// A district's type decides its street grid, lot style and building heights.
enum class District : std::uint8_t { Centre, Residential, Suburb, Industrial, Park, Forest };

// Half widths by weight class (index 1..7): the widest buffer the generalization may give a road.
inline constexpr std::array<double, 8> kRoadHalfWidth_m{0.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0};
inline constexpr double kClearanceMargin_m = 1.5;  // footprint to buffered road, at least
inline constexpr double kSetbackMargin_m = 3.0;    // where lots start: a pavement beyond the buffer
inline constexpr double kBuildingGap_m = 0.5;      // neighbours never touch, so Boolean overlap stays zero
inline constexpr double kWaterClearance_m = 3.0;
inline constexpr double kIndexCell_m = 64.0;

inline double roadClearance_m(int weight) {
    return kRoadHalfWidth_m[static_cast<std::size_t>(weight)] + kClearanceMargin_m;
}
inline double roadSetback_m(int weight) {
    return kRoadHalfWidth_m[static_cast<std::size_t>(weight)] + kSetbackMargin_m;
}

struct RingPlan {
    double fraction;  // of the city radius
    int weight;
    const char* name;
    int newRadials;  // radials that start on this ring
    int newRadialWeight;
};

struct RoadLine {
    std::vector<Point2> line;
    int weight = 2;
    std::string name;
};

struct EdgeRef {
    int road = -1;
    int segment = -1;
};

/// One end of a clipped street: on a boundary road (ref set) or at a grid crossing (ref unset).
struct ClipEnd {
    double param = 0.0;  // polyline parameter: segment index + fraction
    Point2 point{0.0};
    EdgeRef ref;
    double s = 0.0;  // fraction along the boundary road's segment
};

struct Interval {
    ClipEnd start;
    ClipEnd end;
};

struct Region {
    Ring polygon;                     // counter-clockwise
    std::vector<EdgeRef> edges;       // edge k runs from polygon[k] to polygon[k + 1]
    std::vector<EdgeRef> extraEdges;  // bank and shore road segments that cut it
    Box2 bounds;
    District type = District::Residential;
    double midRadius_m = 0.0;
    double midAngle_rad = 0.0;
    bool hasLake = false;
    int grid = -1;
    RingLocator locator;
};

struct GridLine {
    std::vector<Point2> points;
    int weight = 2;
    std::string name;
    std::vector<Interval> intervals;
};

/// A district's street grid: lines of constant v ("U-lines", indexed j) and of constant u
/// ("V-lines", indexed i), optionally warped by a smooth displacement field.
struct Grid {
    int region = -1;
    Point2 origin{0.0};
    Point2 u{1.0, 0.0};
    Point2 v{0.0, 1.0};
    double warp_m = 0.0;
    double waveU_m = 1.0;
    double waveV_m = 1.0;
    double phaseU = 0.0;
    double phaseV = 0.0;
    int sub = 2;
    bool perimeterBlocks = false;
    std::vector<double> uOffsets;  // positions of V-lines along u
    std::vector<double> vOffsets;  // positions of U-lines along v
    std::vector<GridLine> uLines;
    std::vector<GridLine> vLines;
    std::vector<std::uint8_t> blockLand;  // (i, j) -> all four edges on dry land in the district
    std::vector<std::uint8_t> vDropped;   // (i, j) -> V-line i between U-lines j and j+1 removed

    int ni() const { return static_cast<int>(uOffsets.size()); }
    int nj() const { return static_cast<int>(vOffsets.size()); }
    double subU(int i, int k) const {
        return k == 0
                   ? uOffsets[static_cast<std::size_t>(i)]
                   : uOffsets[static_cast<std::size_t>(i)] +
                         (uOffsets[static_cast<std::size_t>(i) + 1] - uOffsets[static_cast<std::size_t>(i)]) * k / sub;
    }
    double subV(int j, int k) const {
        return k == 0
                   ? vOffsets[static_cast<std::size_t>(j)]
                   : vOffsets[static_cast<std::size_t>(j)] +
                         (vOffsets[static_cast<std::size_t>(j) + 1] - vOffsets[static_cast<std::size_t>(j)]) * k / sub;
    }
    Point2 at(double x, double y) const {
        const double wx = x + warp_m * std::sin(2.0 * std::numbers::pi * y / waveV_m + phaseV);
        const double wy = y + warp_m * std::sin(2.0 * std::numbers::pi * x / waveU_m + phaseU);
        return origin + wx * u + wy * v;
    }
    std::size_t blockIndex(int i, int j) const {
        return static_cast<std::size_t>(j) * static_cast<std::size_t>(ni()) + static_cast<std::size_t>(i);
    }
};

struct Lane {
    int grid = -1;
    int i = 0;
    int j = 0;
    std::vector<Point2> line;
};

/// An accepted footprint: its rings live in CityBuilder::m_points (outer, then the hole if any).
struct PlacedBuilding {
    std::uint32_t first = 0;
    std::uint16_t outerCount = 0;
    std::uint16_t holeCount = 0;
    int group = -1;
    std::int32_t globalLandmark = -1;
};

struct HeightGroup {
    District type = District::Residential;
    int region = -1;
};

struct IndexedSegment {
    Point2 a;
    Point2 b;
    double clearance_m;
};

}  // namespace cw::generalization::synthetic
