// The embedded procedural city: a Berlin-like layout built in stages.
//
//  1. Skeleton: noisy concentric rings crossed by radials (motorway ring, trunk radials, primary and
//     secondary arterials). Every ring/radial crossing is one shared vertex, so arterial pieces meet
//     exactly; each piece between two junctions is one road feature.
//  2. Water: a winding river with an embankment road on each bank, and a lake with a shore road.
//  3. Districts: each face of the skeleton is a district with its own (rotated, sometimes warped)
//     street grid, clipped to the district and to dry land. Clipped street ends are inserted as
//     vertices into the road they end on, so every end lies exactly on another road.
//  4. Service lanes (cul-de-sacs and through lanes) top the road count up to the requested one;
//     merging street segments across junctions brings it down.
//  5. Buildings: footprints from per-district lot styles (perimeter blocks with courtyards, rows of
//     L/U shapes, detached houses, halls), accepted only where they clear every road by its buffer
//     width, stay out of water and overlap nothing (uniform grids keep this fast). Landmarks are
//     placed first; the count is calibrated, then trimmed to the exact target.
//
// All randomness comes from seeded local streams (never rand(), no global state, no unordered
// iteration), so one spec gives bit-identical output.

#include <cw/generalization/synthetic.h>

#include "SyntheticGeometry.h"

#include <array>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>

namespace cw::generalization {

using namespace synthetic;

namespace {

enum class District : std::uint8_t { Centre, Residential, Suburb, Industrial, Park, Forest };

// Half widths by weight class (index 1..7): the widest buffer the generalization may give a road.
constexpr std::array<double, 8> kRoadHalfWidth_m{0.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0};
constexpr double kClearanceMargin_m = 1.5;  // footprint to buffered road, at least
constexpr double kSetbackMargin_m = 3.0;    // where lots start: a pavement beyond the buffer
constexpr double kBuildingGap_m = 0.5;      // neighbours never touch, so Boolean overlap stays zero
constexpr double kWaterClearance_m = 3.0;
constexpr double kIndexCell_m = 64.0;

double roadClearance_m(int weight) { return kRoadHalfWidth_m[static_cast<std::size_t>(weight)] + kClearanceMargin_m; }
double roadSetback_m(int weight) { return kRoadHalfWidth_m[static_cast<std::size_t>(weight)] + kSetbackMargin_m; }

constexpr std::array<const char*, 24> kStreetStems{"Linden", "Birken",  "Eichen",  "Rosen",     "Goethe",  "Schiller",
                                                   "Kant",   "Hegel",   "Fontane", "Heine",     "Lessing", "Humboldt",
                                                   "Mozart", "Bach",    "Ahorn",   "Kastanien", "Weiden",  "Buchen",
                                                   "Tannen", "Flieder", "Nelken",  "Dahlien",   "Tulpen",  "Herder"};
constexpr std::array<const char*, 6> kStreetSuffixes{"straße", "weg", "allee", "ring", "damm", "gasse"};
constexpr std::array<const char*, 8> kTrunkNames{"Frankfurter Allee", "Prenzlauer Allee", "Schönhauser Allee",
                                                 "Müllerstraße",      "Heerstraße",       "Potsdamer Straße",
                                                 "Karl-Marx-Straße",  "Adlergestell"};
constexpr std::array<const char*, 8> kPrimaryRadialNames{
    "Landsberger Allee", "Greifswalder Straße",   "Seestraße",      "Kaiserdamm", "Hauptstraße",
    "Hermannstraße",     "Köpenicker Landstraße", "Bernauer Straße"};
constexpr std::array<const char*, 12> kChurchNames{"St.-Nikolai-Kirche",  "St.-Marien-Kirche", "Zionskirche",
                                                   "Gethsemanekirche",    "Emmauskirche",      "Heilig-Kreuz-Kirche",
                                                   "Passionskirche",      "Lutherkirche",      "Paul-Gerhardt-Kirche",
                                                   "St.-Matthias-Kirche", "Auenkirche",        "Dorfkirche"};

enum class LandmarkShape : std::uint8_t { Tower, Office, Church, Slab };

struct GlobalLandmark {
    const char* name;
    double height_m;
    LandmarkShape shape;
    double size_m;          // tower radius or office/church length
    double radiusFraction;  // position: fraction of the city radius ...
    double angle_deg;       // ... and bearing (0 east, 90 north)
};

// Ordered so that the first few are spread widely: small cities take a prefix.
constexpr std::array<GlobalLandmark, 14> kGlobalLandmarks{{
    {"Fernsehturm", 250.0, LandmarkShape::Tower, 16.0, 0.03, 45.0},
    {"Funkturm", 147.0, LandmarkShape::Tower, 10.0, 0.42, 255.0},
    {"Treptowers", 125.0, LandmarkShape::Office, 34.0, 0.33, 345.0},
    {"Ideal-Hochhaus", 89.0, LandmarkShape::Slab, 50.0, 0.55, 130.0},
    {"Berliner Dom", 98.0, LandmarkShape::Church, 70.0, 0.05, 170.0},
    {"Park Inn", 125.0, LandmarkShape::Office, 40.0, 0.06, 80.0},
    {"Kollhoff-Tower", 103.0, LandmarkShape::Office, 30.0, 0.11, 215.0},
    {"Kaiser-Wilhelm-Gedächtniskirche", 71.0, LandmarkShape::Church, 50.0, 0.22, 232.0},
    {"Steglitzer Kreisel", 119.0, LandmarkShape::Office, 36.0, 0.48, 205.0},
    {"Estrel Tower", 176.0, LandmarkShape::Office, 32.0, 0.38, 300.0},
    {"Rathaus Schöneberg", 70.0, LandmarkShape::Slab, 60.0, 0.26, 262.0},
    {"Hochhaus Märkisches Viertel", 64.0, LandmarkShape::Slab, 55.0, 0.7, 95.0},
    {"Fernmeldeturm Schäferberg", 212.0, LandmarkShape::Tower, 11.0, 0.8, 235.0},
    {"Rathaus Spandau", 80.0, LandmarkShape::Office, 40.0, 0.78, 280.0},
}};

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
        const double wx = x + warp_m * std::sin(2.0 * kPi * y / waveV_m + phaseV);
        const double wy = y + warp_m * std::sin(2.0 * kPi * x / waveU_m + phaseU);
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

/// A footprint in a lot's local frame (x along the street, y away from it) with its collision boxes.
struct LocalRect {
    double x0, y0, x1, y1;
};
struct Shape {
    FixedVector<Point2, 20> outer;
    FixedVector<Point2, 4> hole;  // at most one (a courtyard)
    FixedVector<LocalRect, 4> parts;
};

struct Frame {
    Point2 origin{0.0};
    Point2 a{1.0, 0.0};  // local x
    Point2 b{0.0, 1.0};  // local y
    Point2 map(double x, double y) const { return origin + x * a + y * b; }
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

Shape rectShape(double x0, double y0, double x1, double y1) {
    Shape shape;
    shape.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    shape.parts.push_back({x0, y0, x1, y1});
    return shape;
}

/// An L: body [-w/2, w/2] x [0, d] with a rear wing at one end.
Shape lShape(double w, double d, double wingW, double wingD, bool rightWing) {
    Shape shape;
    const double h = w / 2.0;
    if (rightWing) {
        shape.outer = {{-h, 0}, {h, 0}, {h, d + wingD}, {h - wingW, d + wingD}, {h - wingW, d}, {-h, d}};
        shape.parts = {{-h, 0, h, d}, {h - wingW, d, h, d + wingD}};
    } else {
        shape.outer = {{-h, 0}, {h, 0}, {h, d}, {-h + wingW, d}, {-h + wingW, d + wingD}, {-h, d + wingD}};
        shape.parts = {{-h, 0, h, d}, {-h, d, -h + wingW, d + wingD}};
    }
    return shape;
}

Shape uShape(double w, double d, double wingW, double wingD) {
    Shape shape;
    const double h = w / 2.0;
    shape.outer = {{-h, 0},        {h, 0},          {h, d + wingD},          {h - wingW, d + wingD},
                   {h - wingW, d}, {-h + wingW, d}, {-h + wingW, d + wingD}, {-h, d + wingD}};
    shape.parts = {{-h, 0, h, d}, {h - wingW, d, h, d + wingD}, {-h, d, -h + wingW, d + wingD}};
    return shape;
}

/// A perimeter block building with a courtyard: [0, W] x [0, H] minus the inner rectangle.
Shape courtyardShape(double W, double H, double depth) {
    Shape shape;
    shape.outer = {{0, 0}, {W, 0}, {W, H}, {0, H}};
    shape.hole = {{depth, depth}, {depth, H - depth}, {W - depth, H - depth}, {W - depth, depth}};
    shape.parts = {{0, 0, W, depth}, {0, H - depth, W, H}, {0, 0, depth, H}, {W - depth, 0, W, H}};
    return shape;
}

/// A corner building with arms along both streets: [0, armX] x [0, D] and [0, D] x [0, armY].
Shape cornerShape(double armX, double armY, double depth) {
    Shape shape;
    shape.outer = {{0, 0}, {armX, 0}, {armX, depth}, {depth, depth}, {depth, armY}, {0, armY}};
    shape.parts = {{0, 0, armX, depth}, {0, 0, depth, armY}};
    return shape;
}

/// A church: nave along y, transept across it.
Shape crossShape(double naveLength, double naveWidth, double transeptLength, double transeptWidth) {
    Shape shape;
    const double w = naveWidth / 2.0;
    const double t = transeptLength / 2.0;
    const double y0 = naveLength * 0.6;
    const double y1 = y0 + transeptWidth;
    shape.outer = {{-w, 0},         {w, 0},           {w, y0},  {t, y0},  {t, y1},  {w, y1},
                   {w, naveLength}, {-w, naveLength}, {-w, y1}, {-t, y1}, {-t, y0}, {-w, y0}};
    shape.parts = {{-w, 0, w, naveLength}, {-t, y0, t, y1}};
    return shape;
}

Shape roundShape(double radius_m, double centreY_m) {
    Shape shape;
    constexpr int kSides = 20;
    for (int k = 0; k < kSides; ++k) {
        const double angle = 2.0 * kPi * k / kSides;
        shape.outer.push_back({radius_m * std::cos(angle), centreY_m + radius_m * std::sin(angle)});
    }
    shape.parts.push_back({-radius_m, centreY_m - radius_m, radius_m, centreY_m + radius_m});
    return shape;
}

/// Arc-length access to a polyline.
class Walker {
public:
    explicit Walker(const std::vector<Point2>& points) : m_points(points) {
        m_cumulative.reserve(points.size());
        double total = 0.0;
        m_cumulative.push_back(0.0);
        for (std::size_t k = 1; k < points.size(); ++k) {
            total += length(points[k] - points[k - 1]);
            m_cumulative.push_back(total);
        }
    }
    double total() const { return m_cumulative.back(); }
    Point2 at(double s, Point2& tangent) const {
        s = std::clamp(s, 0.0, total());
        auto it = std::upper_bound(m_cumulative.begin(), m_cumulative.end(), s);
        std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - m_cumulative.begin()));
        k = std::min(k, m_points.size() - 1);
        const double segmentLength = m_cumulative[k] - m_cumulative[k - 1];
        const double t = segmentLength > 0.0 ? (s - m_cumulative[k - 1]) / segmentLength : 0.0;
        tangent = normalized(m_points[k] - m_points[k - 1]);
        return m_points[k - 1] + t * (m_points[k] - m_points[k - 1]);
    }

private:
    const std::vector<Point2>& m_points;
    std::vector<double> m_cumulative;
};

/// A row of lots along a street: frontage widths and gaps, and the footprint drawn for each lot.
struct RowStyle {
    double frontageMin_m, frontageMax_m;
    double gapMin_m, gapMax_m;
    bool fill = false;  // stretch the lots to fill the row exactly (perimeter blocks)
    std::function<Shape(Random&, double frontage_m)> shape;
    double rotationJitter_rad = 0.0;
    double rotationChance = 0.0;
};

struct CityLayout {
    double radius_m = 500.0;
    std::vector<RingPlan> rings;
    double sampleStep_m = 40.0;
    double riverHalfWidth_m = 20.0;
    double bankGap_m = 14.0;
    int landmarks = 4;
};

CityLayout planLayout(const SyntheticCitySpec& spec) {
    CityLayout layout;
    const double buildings = std::max(50.0, static_cast<double>(spec.buildings));
    // ~58 m per sqrt(building) matches a compact town; big cities get relatively more parks,
    // forest and water, hence the extra growth above 5,000 buildings.
    const double diameter_m = 58.0 * std::sqrt(buildings) * std::max(1.0, std::pow(buildings / 5000.0, 0.13));
    layout.radius_m = diameter_m / 2.0;
    const double r = layout.radius_m;
    if (r < 1200.0) {
        layout.rings = {{0.3, 5, "Innenring", 4, 6}, {1.0, 7, "Autobahnring", 0, 0}};
    } else if (r < 5000.0) {
        layout.rings = {{0.16, 5, "Innenring", 6, 6}, {0.5, 7, "Stadtautobahn", 6, 5}, {1.0, 4, "Außenring", 0, 0}};
    } else {
        layout.rings = {{0.07, 5, "Innenring", 8, 6},
                        {0.2, 5, "Mittelring", 8, 5},
                        {0.4, 7, "Stadtautobahn", 0, 0},
                        {0.65, 4, "Tangentialring", 16, 4},
                        {1.0, 4, "Außenring", 0, 0}};
    }
    layout.sampleStep_m = std::clamp(r / 80.0, 20.0, 100.0);
    layout.riverHalfWidth_m = std::clamp(0.0045 * r, 18.0, 45.0);
    layout.landmarks = buildings < 1000.0 ? 4 : (buildings < 20000.0 ? 9 : static_cast<int>(kGlobalLandmarks.size()));
    return layout;
}

class CityBuilder {
public:
    explicit CityBuilder(const SyntheticCitySpec& spec) : m_spec(spec), m_layout(planLayout(spec)) {}

    CityModel build();

private:
    // --- skeleton and water ---
    void buildSkeleton();
    void buildRiver();
    void buildLake();
    void assignDistrictTypes();
    // --- streets ---
    void buildGrids(double blockScale);
    void buildGrid(int regionIndex, double blockScale);
    std::vector<Interval> clip(const std::vector<Point2>& points, const Region& region, bool landOnly = true) const;
    bool onLand(const Region& region, Point2 p) const;
    struct Street {
        const GridLine* line;
        const Interval* interval;
        std::vector<int> junctions;  // vertex indices
    };
    std::vector<Street> collectStreets() const;
    int countGridFeatures() const;
    void emitStreets(int targetRoads);
    struct LaneSite {
        int grid, i, j;
        bool fromTop;
        bool throughAllowed;
    };
    std::vector<LaneSite> laneSites(int wanted) const;
    void addLanes(std::vector<LaneSite> sites, int count);
    void splitRoadsToReach(int targetRoads);
    void applyInserts();
    // --- buildings ---
    void placeBuildings(double lotScale);
    void buildIndexes();
    void placeGlobalLandmarks();
    void fillBlock(const Grid& grid, int i, int j, Random& random, double lotScale);
    void fillPerimeterBlock(const Grid& grid, int i, int j, Random& random, double lotScale, int group,
                            const Region* membership);
    void placeRow(const std::vector<Point2>& polyline, double startOffset_m, double endOffset_m, double setback_m,
                  const RowStyle& style, Random& random, int group, const Region* membership);
    void placeRegionFrontage(int regionIndex, Random& random, double lotScale, bool singleEdge);
    bool tryPlace(const Shape& shape, const Frame& frame, int group, const Region* membership,
                  std::int32_t globalLandmark = -1);
    void assignHeights(CityModel& city) const;

    int newGroup(District type, int region) {
        m_groups.push_back({type, region});
        return static_cast<int>(m_groups.size()) - 1;
    }
    int addRoad(std::vector<Point2> line, int weight, std::string name) {
        m_roads.push_back({std::move(line), weight, std::move(name)});
        return static_cast<int>(m_roads.size()) - 1;
    }
    std::string streetName(Random& random) const {
        return std::string(kStreetStems[static_cast<std::size_t>(random.uniformInt(0, kStreetStems.size() - 1))]) +
               kStreetSuffixes[static_cast<std::size_t>(random.uniformInt(0, kStreetSuffixes.size() - 1))];
    }
    RowStyle rowStyle(District type, double lotScale) const;

    SyntheticCitySpec m_spec;
    CityLayout m_layout;

    // Skeleton
    std::vector<RoadLine> m_roads;
    int m_skeletonRoads = 0;  // roads[0, m_skeletonRoads) are arterials, banks and shores
    std::vector<Region> m_regions;
    Ring m_cityRing;
    std::vector<EdgeRef> m_cityEdges;
    double m_riverAngle_rad = 0.0;
    std::vector<Point2> m_riverCentre;
    Ring m_riverCorridor;  // between the bank roads
    RingLocator m_cityLocator;
    RingLocator m_corridorLocator;
    RingLocator m_lakeShoreLocator;
    RingLocator m_lakeLocator;
    Polygon m_riverArea;
    Polygon m_lakeArea;
    Ring m_lakeShore;
    Point2 m_lakeCentre{0.0};
    double m_lakeMaxRadius_m = 0.0;
    std::vector<int> m_bankRoads;
    std::vector<int> m_shoreRoads;
    struct Insert {
        int segment;
        double s;
        Point2 point;
    };
    std::vector<std::vector<Insert>> m_inserts;  // per road; applied once all streets are clipped

    // Streets (rebuilt per calibration pass)
    std::vector<Grid> m_grids;
    std::vector<Lane> m_lanes;

    // Buildings (rebuilt per calibration pass)
    std::vector<IndexedSegment> m_segments;
    std::optional<StaticGrid> m_segmentIndex;
    std::optional<DynamicGrid> m_buildingIndex;
    Box2 m_indexExtent;
    std::vector<Obb> m_buildingParts;
    std::vector<PlacedBuilding> m_buildings;
    std::vector<Point2> m_points;
    std::vector<HeightGroup> m_groups;
};

// ------------------------------------------------------------------------------------------------
// Skeleton: rings and radials

void CityBuilder::buildSkeleton() {
    Random random(streamSeed(m_spec.seed, 1));
    const double cityRadius_m = m_layout.radius_m;
    m_riverAngle_rad = random.uniform(-0.3, 0.3);

    struct RingShape {
        double radius_m;
        std::array<double, 3> amplitude;
        std::array<double, 3> phase;
    };
    struct Radial {
        double angle_rad;
        double wiggle_rad;
        double wave_m;
        double phase;
        int startRing;
        int weight;
        std::string name;
    };
    const std::vector<RingPlan>& plans = m_layout.rings;
    const int ringCount = static_cast<int>(plans.size());
    std::vector<RingShape> rings;
    for (const RingPlan& plan : plans) {
        RingShape ring{plan.fraction * cityRadius_m, {}, {}};
        for (int h = 0; h < 3; ++h) {
            ring.amplitude[static_cast<std::size_t>(h)] = random.uniform(0.005, 0.025);
            ring.phase[static_cast<std::size_t>(h)] = random.uniform(0.0, 2.0 * kPi);
        }
        rings.push_back(ring);
    }
    auto ringRadius = [&](int k, double angle) {
        const RingShape& ring = rings[static_cast<std::size_t>(k)];
        constexpr std::array<double, 3> kHarmonics{2.0, 3.0, 5.0};
        double factor = 1.0;
        for (std::size_t h = 0; h < 3; ++h)
            factor += ring.amplitude[h] * std::sin(kHarmonics[h] * angle + ring.phase[h]);
        return ring.radius_m * factor;
    };

    // Radials, sorted by angle; later rings insert new radials into the gaps.
    std::vector<Radial> radials;
    int trunkNames = 0;
    int primaryNames = 0;
    for (int k = 0; k < ringCount; ++k) {
        const RingPlan& plan = plans[static_cast<std::size_t>(k)];
        if (plan.newRadials == 0) continue;
        std::vector<double> angles;
        if (radials.empty()) {
            const double step = 2.0 * kPi / plan.newRadials;
            // Offset half a step from the river so that no radial runs along it.
            for (int n = 0; n < plan.newRadials; ++n)
                angles.push_back(m_riverAngle_rad + step * (n + 0.5) + random.uniform(-0.12, 0.12) * step);
        } else {
            const int perGap = std::max(1, plan.newRadials / static_cast<int>(radials.size()));
            for (std::size_t n = 0; n < radials.size(); ++n) {
                const double from = radials[n].angle_rad;
                const double to = n + 1 < radials.size() ? radials[n + 1].angle_rad : radials[0].angle_rad + 2.0 * kPi;
                for (int m = 0; m < perGap; ++m)
                    angles.push_back(from + (to - from) * ((m + 1.0) / (perGap + 1.0) + random.uniform(-0.08, 0.08)));
            }
        }
        for (double angle : angles) {
            Radial radial{angle, 0.0, 0.0, 0.0, k, plan.newRadialWeight, {}};
            if (plan.newRadialWeight == 6)
                radial.name = kTrunkNames[static_cast<std::size_t>(trunkNames++) % kTrunkNames.size()];
            else if (plan.newRadialWeight == 5)
                radial.name =
                    kPrimaryRadialNames[static_cast<std::size_t>(primaryNames++) % kPrimaryRadialNames.size()];
            else
                radial.name = streetName(random);
            radials.push_back(radial);
        }
        std::sort(radials.begin(), radials.end(),
                  [](const Radial& a, const Radial& b) { return a.angle_rad < b.angle_rad; });
    }
    // Gentle bends: far less than the gap to the neighbouring radials, over long wavelengths.
    const double wiggle = std::min(0.1 * 2.0 * kPi / static_cast<double>(radials.size()), 0.04);
    for (Radial& radial : radials) {
        radial.wiggle_rad = random.uniform(0.3, 1.0) * wiggle;
        radial.wave_m = random.uniform(0.5, 0.9) * cityRadius_m;
        radial.phase = random.uniform(0.0, 2.0 * kPi);
    }
    auto radialAngle = [&](const Radial& radial, double radius_m) {
        return radial.angle_rad + radial.wiggle_rad * std::sin(2.0 * kPi * radius_m / radial.wave_m + radial.phase);
    };
    // The motorway ring and one trunk radial that continues as a motorway out of town (an A115).
    int motorwayRing = -1;
    for (int k = 0; k < ringCount; ++k)
        if (plans[static_cast<std::size_t>(k)].weight == 7) motorwayRing = k;
    int motorwaySpur = -1;
    double bestSpur = 1e9;
    for (std::size_t n = 0; n < radials.size(); ++n) {
        if (radials[n].weight != 6) continue;
        const double off = std::abs(std::remainder(radials[n].angle_rad - 225.0 * kPi / 180.0, 2.0 * kPi));
        if (off < bestSpur) {
            bestSpur = off;
            motorwaySpur = static_cast<int>(n);
        }
    }

    // Crossings: ring k meets radial n (when the radial reaches that ring) at one shared point.
    const std::size_t radialCount = radials.size();
    std::vector<std::vector<Point2>> crossing(static_cast<std::size_t>(ringCount), std::vector<Point2>(radialCount));
    std::vector<std::vector<double>> crossingAngle(static_cast<std::size_t>(ringCount),
                                                   std::vector<double>(radialCount));
    for (int k = 0; k < ringCount; ++k)
        for (std::size_t n = 0; n < radialCount; ++n) {
            if (radials[n].startRing > k) continue;
            double radius = rings[static_cast<std::size_t>(k)].radius_m;
            for (int iteration = 0; iteration < 30; ++iteration)
                radius = ringRadius(k, radialAngle(radials[n], radius));
            const double angle = radialAngle(radials[n], radius);
            crossingAngle[static_cast<std::size_t>(k)][n] = angle;
            crossing[static_cast<std::size_t>(k)][n] = polar(radius, angle);
        }

    const double step_m = m_layout.sampleStep_m;
    // Ring arcs: ringArc[k][m] runs from the m-th radial touching ring k to the next one.
    std::vector<std::vector<int>> touching(static_cast<std::size_t>(ringCount));
    std::vector<std::vector<int>> ringArc(static_cast<std::size_t>(ringCount));
    for (int k = 0; k < ringCount; ++k) {
        for (std::size_t n = 0; n < radialCount; ++n)
            if (radials[n].startRing <= k) touching[static_cast<std::size_t>(k)].push_back(static_cast<int>(n));
        const std::vector<int>& touch = touching[static_cast<std::size_t>(k)];
        const RingPlan& plan = plans[static_cast<std::size_t>(k)];
        for (std::size_t m = 0; m < touch.size(); ++m) {
            const std::size_t from = static_cast<std::size_t>(touch[m]);
            const std::size_t to = static_cast<std::size_t>(touch[(m + 1) % touch.size()]);
            const double a0 = crossingAngle[static_cast<std::size_t>(k)][from];
            double a1 = crossingAngle[static_cast<std::size_t>(k)][to];
            if (m + 1 == touch.size()) a1 += 2.0 * kPi;
            const double arc_m = (a1 - a0) * rings[static_cast<std::size_t>(k)].radius_m;
            const int pieces = std::max(2, static_cast<int>(std::ceil(arc_m / step_m)));
            std::vector<Point2> line{crossing[static_cast<std::size_t>(k)][from]};
            for (int p = 1; p < pieces; ++p) {
                const double angle = a0 + (a1 - a0) * p / pieces;
                line.push_back(polar(ringRadius(k, angle), angle));
            }
            line.push_back(crossing[static_cast<std::size_t>(k)][to]);
            ringArc[static_cast<std::size_t>(k)].push_back(addRoad(std::move(line), plan.weight, plan.name));
        }
    }
    // Radial pieces between consecutive rings, plus the exits beyond the outer ring for trunk roads.
    std::vector<std::vector<int>> radialPiece(radialCount, std::vector<int>(static_cast<std::size_t>(ringCount), -1));
    for (std::size_t n = 0; n < radialCount; ++n) {
        const Radial& radial = radials[n];
        for (int k = radial.startRing; k < ringCount; ++k) {
            const bool exit = k + 1 == ringCount;
            if (exit && radial.weight != 6) continue;
            const Point2 from = crossing[static_cast<std::size_t>(k)][n];
            const double r0 = length(from);
            const double r1 = exit ? cityRadius_m * 1.08 : length(crossing[static_cast<std::size_t>(k) + 1][n]);
            const int pieces = std::max(2, static_cast<int>(std::ceil((r1 - r0) / step_m)));
            std::vector<Point2> line{from};
            for (int p = 1; p < pieces; ++p) {
                const double radius = r0 + (r1 - r0) * p / pieces;
                line.push_back(polar(radius, radialAngle(radial, radius)));
            }
            line.push_back(exit ? polar(r1, radialAngle(radial, r1)) : crossing[static_cast<std::size_t>(k) + 1][n]);
            const bool motorway = static_cast<int>(n) == motorwaySpur && motorwayRing >= 0 && k >= motorwayRing;
            radialPiece[n][static_cast<std::size_t>(k)] =
                addRoad(std::move(line), motorway ? 7 : radial.weight, motorway ? "A115" : radial.name);
        }
    }

    // Regions: the disc inside the first ring, then the sectors of each annulus.
    auto append = [&](Region& region, int road, bool reversed) {
        const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(road)].line;
        const int segments = static_cast<int>(line.size()) - 1;
        if (region.polygon.empty()) region.polygon.push_back(reversed ? line.back() : line.front());
        for (int m = 1; m <= segments; ++m) {
            const int index = reversed ? segments - m : m;
            region.polygon.push_back(line[static_cast<std::size_t>(index)]);
            region.edges.push_back({road, reversed ? segments - m : m - 1});
        }
    };
    auto finish = [&](Region& region) {
        region.polygon.pop_back();  // equal to the first vertex: the ring closes itself
        for (const Point2& p : region.polygon) region.bounds.add(p);
        region.locator = RingLocator(region.polygon);
        m_regions.push_back(std::move(region));
    };
    {
        Region centre;
        for (int road : ringArc[0]) append(centre, road, false);
        centre.type = District::Centre;
        centre.midRadius_m = 0.0;
        finish(centre);
    }
    for (int k = 0; k + 1 < ringCount; ++k) {
        const std::vector<int>& inner = touching[static_cast<std::size_t>(k)];
        const std::vector<int>& outer = touching[static_cast<std::size_t>(k) + 1];
        for (std::size_t m = 0; m < inner.size(); ++m) {
            const int from = inner[m];
            const int to = inner[(m + 1) % inner.size()];
            Region region;
            append(region, ringArc[static_cast<std::size_t>(k)][m], false);
            append(region, radialPiece[static_cast<std::size_t>(to)][static_cast<std::size_t>(k)], false);
            // Outer arcs from `to` back to `from`, walking the outer ring's touching radials backwards.
            const auto toPosition = static_cast<std::size_t>(std::find(outer.begin(), outer.end(), to) - outer.begin());
            const auto fromPosition =
                static_cast<std::size_t>(std::find(outer.begin(), outer.end(), from) - outer.begin());
            std::size_t position = toPosition;
            while (position != fromPosition) {
                position = (position + outer.size() - 1) % outer.size();
                append(region, ringArc[static_cast<std::size_t>(k) + 1][position], true);
            }
            append(region, radialPiece[static_cast<std::size_t>(from)][static_cast<std::size_t>(k)], true);
            double a0 = crossingAngle[static_cast<std::size_t>(k)][static_cast<std::size_t>(from)];
            double a1 = crossingAngle[static_cast<std::size_t>(k)][static_cast<std::size_t>(to)];
            if (a1 < a0) a1 += 2.0 * kPi;
            region.midAngle_rad = (a0 + a1) / 2.0;
            region.midRadius_m =
                0.5 * (rings[static_cast<std::size_t>(k)].radius_m + rings[static_cast<std::size_t>(k) + 1].radius_m);
            finish(region);
        }
    }
    // The city outline: the outer ring.
    Region city;
    for (int road : ringArc[static_cast<std::size_t>(ringCount) - 1]) append(city, road, false);
    city.polygon.pop_back();
    m_cityRing = city.polygon;
    m_cityEdges = city.edges;
    m_cityLocator = RingLocator(m_cityRing);
}

// ------------------------------------------------------------------------------------------------
// Water

void CityBuilder::buildRiver() {
    Random random(streamSeed(m_spec.seed, 2));
    const double cityRadius_m = m_layout.radius_m;
    const Point2 direction = polar(1.0, m_riverAngle_rad);
    const Point2 side = perpLeft(direction);
    const double wave1_m = std::max(0.7 * cityRadius_m, 1500.0);
    const double wave2_m = std::max(0.23 * cityRadius_m, 1200.0);
    const double amplitude1_m = 0.06 * cityRadius_m;
    const double amplitude2_m = 0.02 * cityRadius_m;
    const double phase1 = random.uniform(0.0, 2.0 * kPi);
    const double phase2 = random.uniform(0.0, 2.0 * kPi);
    const double shift_m = random.uniform(-0.04, 0.04) * cityRadius_m;
    const double extent_m = 1.2 * cityRadius_m;
    const double step_m = std::min(m_layout.sampleStep_m, 40.0);
    const int samples = static_cast<int>(std::ceil(2.0 * extent_m / step_m));
    for (int k = 0; k <= samples; ++k) {
        const double s = -extent_m + 2.0 * extent_m * k / samples;
        const double offset = shift_m + amplitude1_m * std::sin(2.0 * kPi * s / wave1_m + phase1) +
                              amplitude2_m * std::sin(2.0 * kPi * s / wave2_m + phase2);
        m_riverCentre.push_back(s * direction + offset * side);
    }
    // Offsets along the averaged vertex normals; the bends are far wider than the river.
    auto offsetLine = [&](double distance_m) {
        std::vector<Point2> line;
        for (std::size_t k = 0; k < m_riverCentre.size(); ++k) {
            const Point2 before = m_riverCentre[k > 0 ? k - 1 : k];
            const Point2 after = m_riverCentre[k + 1 < m_riverCentre.size() ? k + 1 : k];
            line.push_back(m_riverCentre[k] + distance_m * perpLeft(normalized(after - before)));
        }
        return line;
    };
    const double halfWidth_m = m_layout.riverHalfWidth_m;
    const std::vector<Point2> left = offsetLine(halfWidth_m);
    const std::vector<Point2> right = offsetLine(-halfWidth_m);
    m_riverArea.outer = right;
    m_riverArea.outer.insert(m_riverArea.outer.end(), left.rbegin(), left.rend());  // counter-clockwise
    const double bank_m = halfWidth_m + m_layout.bankGap_m;
    const std::vector<Point2> north = offsetLine(bank_m);
    const std::vector<Point2> south = offsetLine(-bank_m);
    m_riverCorridor = south;
    m_riverCorridor.insert(m_riverCorridor.end(), north.rbegin(), north.rend());
    m_corridorLocator = RingLocator(m_riverCorridor);

    // The bank roads inside the city, cut into pieces of about a kilometre; their ends are
    // inserted into the outer ring so they meet it exactly.
    Region cityRegion;
    cityRegion.polygon = m_cityRing;
    cityRegion.edges = m_cityEdges;
    for (const Point2& p : m_cityRing) cityRegion.bounds.add(p);
    cityRegion.locator = m_cityLocator;
    for (int bankSide = 0; bankSide < 2; ++bankSide) {
        const std::vector<Point2>& bank = bankSide == 0 ? north : south;
        for (const Interval& interval : clip(bank, cityRegion, false)) {
            std::vector<Point2> line{interval.start.point};
            for (int k = static_cast<int>(std::floor(interval.start.param)) + 1;
                 k <= static_cast<int>(std::floor(interval.end.param)); ++k)
                line.push_back(bank[static_cast<std::size_t>(k)]);
            line.push_back(interval.end.point);
            for (const ClipEnd* end : {&interval.start, &interval.end})
                if (end->ref.road >= 0)
                    m_inserts[static_cast<std::size_t>(end->ref.road)].push_back(
                        {end->ref.segment, end->s, end->point});
            const std::size_t perPiece = std::max<std::size_t>(4, static_cast<std::size_t>(1000.0 / step_m));
            for (std::size_t first = 0; first + 1 < line.size(); first += perPiece) {
                const std::size_t last = std::min(line.size() - 1, first + perPiece);
                std::vector<Point2> piece(line.begin() + static_cast<std::ptrdiff_t>(first),
                                          line.begin() + static_cast<std::ptrdiff_t>(last) + 1);
                m_bankRoads.push_back(addRoad(std::move(piece), 4, bankSide == 0 ? "Nordufer" : "Südufer"));
            }
        }
    }
}

void CityBuilder::buildLake() {
    Random random(streamSeed(m_spec.seed, 3));
    // The outer-annulus district farthest from the river, the lake centred at its middle.
    const double cityRadius_m = m_layout.radius_m;
    const double outerRadius_m = m_layout.rings[m_layout.rings.size() - 2].fraction * cityRadius_m;
    int best = -1;
    double bestRoom = 0.0;
    Point2 bestCentre{0.0};
    for (std::size_t r = 1; r < m_regions.size(); ++r) {
        const Region& region = m_regions[r];
        if (region.midRadius_m < outerRadius_m) continue;
        const Point2 centre = polar(region.midRadius_m, region.midAngle_rad);
        double room = 1e18;
        for (std::size_t k = 0; k < region.polygon.size(); ++k)
            room = std::min(
                room, pointSegmentDistance(centre, region.polygon[k], region.polygon[(k + 1) % region.polygon.size()]));
        for (const EdgeRef& edge : region.extraEdges) {
            const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(edge.road)].line;
            room = std::min(room, pointSegmentDistance(centre, line[static_cast<std::size_t>(edge.segment)],
                                                       line[static_cast<std::size_t>(edge.segment) + 1]));
        }
        if (!region.locator.contains(centre)) continue;
        if (room > bestRoom) {
            bestRoom = room;
            best = static_cast<int>(r);
            bestCentre = centre;
        }
    }
    if (best < 0) return;
    constexpr double kShapeFactor = 1.22;  // 1 + the harmonics' amplitudes below
    const double shoreGap_m = 18.0;
    const double radius_m = std::min((bestRoom - shoreGap_m - 60.0) / kShapeFactor, 0.12 * cityRadius_m);
    if (radius_m < 30.0) return;
    const double phase2 = random.uniform(0.0, 2.0 * kPi);
    const double phase3 = random.uniform(0.0, 2.0 * kPi);
    auto lakeRadius = [&](double angle) {
        return radius_m * (1.0 + 0.15 * std::sin(2.0 * angle + phase2) + 0.07 * std::sin(3.0 * angle + phase3));
    };
    constexpr int kVertices = 64;
    for (int k = 0; k < kVertices; ++k) {
        const double angle = 2.0 * kPi * k / kVertices;
        m_lakeArea.outer.push_back(bestCentre + polar(lakeRadius(angle), angle));
        m_lakeShore.push_back(bestCentre + polar(lakeRadius(angle) + shoreGap_m, angle));
    }
    m_lakeCentre = bestCentre;
    m_lakeLocator = RingLocator(m_lakeArea.outer);
    m_lakeShoreLocator = RingLocator(m_lakeShore);
    m_lakeMaxRadius_m = radius_m * kShapeFactor;
    Region& region = m_regions[static_cast<std::size_t>(best)];
    region.hasLake = true;
    region.type = District::Suburb;
    constexpr int kPieces = 4;
    for (int piece = 0; piece < kPieces; ++piece) {
        std::vector<Point2> line;
        for (int k = piece * kVertices / kPieces; k <= (piece + 1) * kVertices / kPieces; ++k)
            line.push_back(m_lakeShore[static_cast<std::size_t>(k % kVertices)]);
        const int road = addRoad(std::move(line), 3, "Seeufer");
        m_shoreRoads.push_back(road);
        for (int segment = 0; segment < kVertices / kPieces; ++segment) region.extraEdges.push_back({road, segment});
    }
}

void CityBuilder::assignDistrictTypes() {
    Random random(streamSeed(m_spec.seed, 4));
    const double cityRadius_m = m_layout.radius_m;
    int parks = 0;
    int industrial = 0;
    for (std::size_t r = 1; r < m_regions.size(); ++r) {
        Region& region = m_regions[r];
        const double draw = random.uniform();
        if (region.hasLake) continue;
        // Position on the urban gradient; a small town is all inner city and first suburbs.
        const double f = region.midRadius_m / cityRadius_m * std::sqrt(std::min(1.0, cityRadius_m / 3000.0));
        auto pick = [&](std::initializer_list<std::pair<District, double>> table) {
            double sum = 0.0;
            for (const auto& [type, share] : table) {
                sum += share;
                if (draw < sum) return type;
            }
            return table.begin()->first;
        };
        if (f < 0.15)
            region.type = pick({{District::Centre, 0.85}, {District::Park, 0.15}});
        else if (f < 0.3)
            region.type = pick({{District::Residential, 0.45},
                                {District::Centre, 0.35},
                                {District::Industrial, 0.1},
                                {District::Park, 0.1}});
        else if (f < 0.55)
            region.type = pick({{District::Residential, 0.5},
                                {District::Suburb, 0.2},
                                {District::Industrial, 0.2},
                                {District::Park, 0.1}});
        else
            region.type = pick({{District::Suburb, 0.45},
                                {District::Forest, 0.25},
                                {District::Industrial, 0.12},
                                {District::Park, 0.1},
                                {District::Residential, 0.08}});
        parks += region.type == District::Park;
        industrial += region.type == District::Industrial;
    }
    // Every city gets at least one park edge and one industrial estate: the sparse cells that the
    // generalization has to handle (buildings along one edge of a big cell).
    auto convert = [&](District type) {
        for (std::size_t r = m_regions.size() - 1; r >= 1; --r) {
            Region& region = m_regions[r];
            if (!region.hasLake && (region.type == District::Suburb || region.type == District::Residential)) {
                region.type = type;
                return;
            }
        }
    };
    if (parks == 0) convert(District::Park);
    if (industrial == 0) convert(District::Industrial);
}

// ------------------------------------------------------------------------------------------------
// Street grids

bool CityBuilder::onLand(const Region& region, Point2 p) const {
    if (!region.locator.contains(p)) return false;
    if (m_corridorLocator.contains(p)) return false;
    if (region.hasLake && m_lakeShoreLocator.contains(p)) return false;
    return true;
}

std::vector<Interval> CityBuilder::clip(const std::vector<Point2>& points, const Region& region, bool landOnly) const {
    struct Hit {
        double param;
        Point2 point;
        EdgeRef ref;
        double s;
    };
    std::vector<Hit> hits;
    Box2 lineBox;
    for (const Point2& p : points) lineBox.add(p);
    std::vector<EdgeRef> candidates;
    auto consider = [&](const EdgeRef& edge) {
        const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(edge.road)].line;
        if (segmentBox(line[static_cast<std::size_t>(edge.segment)], line[static_cast<std::size_t>(edge.segment) + 1])
                .overlaps(lineBox))
            candidates.push_back(edge);
    };
    for (const EdgeRef& edge : region.edges) consider(edge);
    for (const EdgeRef& edge : region.extraEdges) consider(edge);
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
        const Box2 box = segmentBox(points[k], points[k + 1]);
        for (const EdgeRef& edge : candidates) {
            const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(edge.road)].line;
            const Point2 q0 = line[static_cast<std::size_t>(edge.segment)];
            const Point2 q1 = line[static_cast<std::size_t>(edge.segment) + 1];
            if (!segmentBox(q0, q1).overlaps(box)) continue;
            double t, s;
            if (!intersectSegments(points[k], points[k + 1], q0, q1, t, s)) continue;
            // The end point is computed on the boundary road, where it will become a vertex.
            hits.push_back({static_cast<double>(k) + t, q0 + s * (q1 - q0), edge, s});
        }
    }
    std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.param < b.param; });
    auto pointAt = [&](double param) {
        const std::size_t k = std::min(static_cast<std::size_t>(param), points.size() - 2);
        const double t = param - static_cast<double>(k);
        return points[k] + t * (points[k + 1] - points[k]);
    };
    std::vector<Interval> intervals;
    const double lastParam = static_cast<double>(points.size() - 1);
    ClipEnd previous{0.0, points.front(), {}, 0.0};
    bool open = false;
    ClipEnd start;
    for (std::size_t h = 0; h <= hits.size(); ++h) {
        const ClipEnd next = h < hits.size() ? ClipEnd{hits[h].param, hits[h].point, hits[h].ref, hits[h].s}
                                             : ClipEnd{lastParam, points.back(), {}, 0.0};
        if (next.param - previous.param > 1e-9) {
            const Point2 middle = pointAt(0.5 * (previous.param + next.param));
            const bool inside = landOnly ? onLand(region, middle) : region.locator.contains(middle);
            if (inside && !open) {
                start = previous;
                open = true;
            } else if (!inside && open) {
                intervals.push_back({start, previous});
                open = false;
            }
        }
        previous = next;
    }
    if (open) intervals.push_back({start, previous});
    return intervals;
}

void CityBuilder::buildGrids(double blockScale) {
    m_grids.clear();
    m_lanes.clear();
    for (std::size_t r = 0; r < m_regions.size(); ++r) {
        m_regions[r].grid = -1;
        const District type = m_regions[r].type;
        if (type == District::Park || type == District::Forest) continue;
        buildGrid(static_cast<int>(r), blockScale);
    }
}

void CityBuilder::buildGrid(int regionIndex, double blockScale) {
    Region& region = m_regions[static_cast<std::size_t>(regionIndex)];
    Random random(streamSeed(m_spec.seed, 1000 + static_cast<std::uint64_t>(regionIndex)));
    Grid grid;
    grid.region = regionIndex;
    double su = 0.0;
    double sv = 0.0;
    double angle = region.midAngle_rad;
    bool warped = false;
    double dropChance = 0.0;
    switch (region.type) {
    case District::Centre:
        su = random.uniform(205.0, 265.0);
        sv = random.uniform(140.0, 185.0);
        angle += random.uniform(-0.35, 0.35);
        grid.perimeterBlocks = true;
        dropChance = 0.03;
        break;
    case District::Residential:
        su = random.uniform(240.0, 335.0);
        sv = random.uniform(150.0, 200.0);
        angle += kPi / 2.0 + random.uniform(-0.6, 0.6);
        warped = random.chance(0.35);
        grid.perimeterBlocks = !warped && random.chance(0.35);
        dropChance = 0.08;
        break;
    case District::Suburb:
        su = random.uniform(300.0, 400.0);
        sv = random.uniform(120.0, 155.0);
        angle += random.uniform(0.0, kPi);
        warped = random.chance(0.7);
        dropChance = 0.15;
        break;
    default:  // Industrial
        su = random.uniform(400.0, 540.0);
        sv = random.uniform(260.0, 360.0);
        angle += random.uniform(-0.8, 0.8);
        dropChance = 0.25;
        break;
    }
    if (regionIndex == 0) angle = m_riverAngle_rad + random.uniform(-0.2, 0.2);
    // Towns have smaller blocks than a metropolis.
    const double townScale = std::clamp(std::sqrt(m_layout.radius_m / 4000.0), 0.5, 1.0);
    su *= blockScale * townScale;
    sv *= blockScale * townScale;
    grid.u = polar(1.0, angle);
    grid.v = perpLeft(grid.u);
    grid.origin = polar(region.midRadius_m, region.midAngle_rad);
    if (warped) {
        grid.waveU_m = random.uniform(500.0, 900.0) * blockScale;
        grid.waveV_m = random.uniform(500.0, 900.0) * blockScale;
        grid.warp_m = random.uniform(0.025, 0.04) * std::min(grid.waveU_m, grid.waveV_m);
        grid.phaseU = random.uniform(0.0, 2.0 * kPi);
        grid.phaseV = random.uniform(0.0, 2.0 * kPi);
        grid.sub = 4;
    }
    double uMin = 1e18, uMax = -1e18, vMin = 1e18, vMax = -1e18;
    for (const Point2& p : region.polygon) {
        const Point2 local{dot(p - grid.origin, grid.u), dot(p - grid.origin, grid.v)};
        uMin = std::min(uMin, local.x);
        uMax = std::max(uMax, local.x);
        vMin = std::min(vMin, local.y);
        vMax = std::max(vMax, local.y);
    }
    const double margin_m = grid.warp_m + 20.0;
    auto offsets = [&](double from, double to, double spacing) {
        std::vector<double> result;
        const double start = std::floor((from - margin_m) / spacing) * spacing;
        for (double x = start; result.size() < 2 || result.back() < to + margin_m; x += spacing)
            result.push_back(x + random.uniform(-0.12, 0.12) * spacing);
        return result;
    };
    grid.uOffsets = offsets(uMin, uMax, su);
    grid.vOffsets = offsets(vMin, vMax, sv);
    const int ni = grid.ni();
    const int nj = grid.nj();

    const int tertiaryEvery = region.type == District::Suburb ? 4 : 3;
    const int phaseJ = random.uniformInt(0, tertiaryEvery - 1);
    const int phaseI = random.uniformInt(0, tertiaryEvery - 1);
    auto lineWeight = [&](int index, int phase) {
        if (region.type == District::Industrial) return 3;
        if ((index + phase) % (3 * tertiaryEvery) == 0) return 4;
        return (index + phase) % tertiaryEvery == 0 ? 3 : 2;
    };
    for (int j = 0; j < nj; ++j) {
        GridLine line;
        for (int i = 0; i + 1 < ni; ++i)
            for (int k = 0; k < grid.sub; ++k)
                line.points.push_back(grid.at(grid.subU(i, k), grid.vOffsets[static_cast<std::size_t>(j)]));
        line.points.push_back(grid.at(grid.uOffsets.back(), grid.vOffsets[static_cast<std::size_t>(j)]));
        line.weight = lineWeight(j, phaseJ);
        line.name = streetName(random);
        grid.uLines.push_back(std::move(line));
    }
    for (int i = 0; i < ni; ++i) {
        GridLine line;
        for (int j = 0; j + 1 < nj; ++j)
            for (int k = 0; k < grid.sub; ++k)
                line.points.push_back(grid.at(grid.uOffsets[static_cast<std::size_t>(i)], grid.subV(j, k)));
        line.points.push_back(grid.at(grid.uOffsets[static_cast<std::size_t>(i)], grid.vOffsets.back()));
        line.weight = lineWeight(i, phaseI);
        line.name = streetName(random);
        grid.vLines.push_back(std::move(line));
    }
    // Clip, dropping slivers: a street shorter than this only makes needle cells.
    const double minLength_m = 0.3 * std::min(su, sv);
    auto clipLine = [&](GridLine& line) {
        for (Interval& interval : clip(line.points, region)) {
            if (length(interval.end.point - interval.start.point) >= minLength_m) line.intervals.push_back(interval);
        }
    };
    for (GridLine& line : grid.uLines) clipLine(line);
    for (GridLine& line : grid.vLines) clipLine(line);

    auto covers = [](const GridLine& line, double p0, double p1) {
        for (const Interval& interval : line.intervals)
            if (interval.start.param <= p0 && p1 <= interval.end.param) return true;
        return false;
    };
    auto strictlyInside = [](const GridLine& line, double p) {
        for (const Interval& interval : line.intervals)
            if (interval.start.param < p && p < interval.end.param) return true;
        return false;
    };
    const double sub = grid.sub;
    grid.blockLand.assign(static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj), 0);
    grid.vDropped.assign(static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj), 0);
    for (int j = 0; j + 1 < nj; ++j)
        for (int i = 0; i + 1 < ni; ++i) {
            const bool land = covers(grid.uLines[static_cast<std::size_t>(j)], i * sub, (i + 1) * sub) &&
                              covers(grid.uLines[static_cast<std::size_t>(j) + 1], i * sub, (i + 1) * sub) &&
                              covers(grid.vLines[static_cast<std::size_t>(i)], j * sub, (j + 1) * sub) &&
                              covers(grid.vLines[static_cast<std::size_t>(i) + 1], j * sub, (j + 1) * sub);
            grid.blockLand[grid.blockIndex(i, j)] = land ? 1 : 0;
        }
    // Remove some V-line segments: T junctions and merged blocks. Both ends stay on U-lines.
    for (int i = 0; i < ni; ++i) {
        GridLine& line = grid.vLines[static_cast<std::size_t>(i)];
        for (int j = 0; j + 1 < nj; ++j) {
            const double p0 = j * sub;
            const double p1 = (j + 1) * sub;
            if (!random.chance(dropChance)) continue;
            if (i > 0 && grid.vDropped[grid.blockIndex(i - 1, j)]) continue;
            if (!strictlyInside(grid.uLines[static_cast<std::size_t>(j)], i * sub) ||
                !strictlyInside(grid.uLines[static_cast<std::size_t>(j) + 1], i * sub))
                continue;
            for (std::size_t n = 0; n < line.intervals.size(); ++n) {
                Interval interval = line.intervals[n];
                if (!(interval.start.param <= p0 && p1 <= interval.end.param)) continue;
                Interval before{interval.start, {p0, line.points[static_cast<std::size_t>(j * grid.sub)], {}, 0.0}};
                Interval after{{p1, line.points[static_cast<std::size_t>((j + 1) * grid.sub)], {}, 0.0}, interval.end};
                line.intervals.erase(line.intervals.begin() + static_cast<std::ptrdiff_t>(n));
                if (after.end.param - after.start.param > 1e-9)
                    line.intervals.insert(line.intervals.begin() + static_cast<std::ptrdiff_t>(n), after);
                if (before.end.param - before.start.param > 1e-9)
                    line.intervals.insert(line.intervals.begin() + static_cast<std::ptrdiff_t>(n), before);
                grid.vDropped[grid.blockIndex(i, j)] = 1;
                break;
            }
        }
    }
    region.grid = static_cast<int>(m_grids.size());
    m_grids.push_back(std::move(grid));
}

/// Interior vertices of an interval that are junctions with the crossing family.
template <typename IsJunction>
std::vector<int> junctionVertices(const Interval& interval, int sub, IsJunction&& isJunction) {
    std::vector<int> result;
    const int first = static_cast<int>(std::floor(interval.start.param)) + 1;
    const int last = static_cast<int>(std::ceil(interval.end.param)) - 1;
    for (int k = first; k <= last; ++k)
        if (k % sub == 0 && isJunction(k / sub)) result.push_back(k);
    return result;
}

std::vector<CityBuilder::Street> CityBuilder::collectStreets() const {
    // A U-line vertex at crossing i is a junction where V-line i reaches it (V-lines may end there,
    // after a dropped segment); a V-line vertex at crossing j is one where U-line j passes.
    std::vector<Street> streets;
    for (const Grid& grid : m_grids) {
        for (int j = 0; j < grid.nj(); ++j)
            for (const Interval& interval : grid.uLines[static_cast<std::size_t>(j)].intervals)
                streets.push_back({&grid.uLines[static_cast<std::size_t>(j)], &interval,
                                   junctionVertices(interval, grid.sub, [&](int i) {
                                       for (const Interval& other : grid.vLines[static_cast<std::size_t>(i)].intervals)
                                           if (other.start.param <= j * grid.sub && j * grid.sub <= other.end.param)
                                               return true;
                                       return false;
                                   })});
        for (int i = 0; i < grid.ni(); ++i)
            for (const Interval& interval : grid.vLines[static_cast<std::size_t>(i)].intervals)
                streets.push_back({&grid.vLines[static_cast<std::size_t>(i)], &interval,
                                   junctionVertices(interval, grid.sub, [&](int j) {
                                       for (const Interval& other : grid.uLines[static_cast<std::size_t>(j)].intervals)
                                           if (other.start.param < i * grid.sub && i * grid.sub < other.end.param)
                                               return true;
                                       return false;
                                   })});
    }
    return streets;
}

int CityBuilder::countGridFeatures() const {
    int count = 0;
    for (const Street& street : collectStreets()) count += 1 + static_cast<int>(street.junctions.size());
    return count;
}

void CityBuilder::emitStreets(int targetRoads) {
    Random random(streamSeed(m_spec.seed, 5));
    // Every street interval with its junctions; then decide which junctions split features.
    const std::vector<Street> streets = collectStreets();
    int features = m_skeletonRoads;
    std::vector<std::pair<int, int>> splits;  // (street, junction position)
    for (std::size_t n = 0; n < streets.size(); ++n) {
        features += 1 + static_cast<int>(streets[n].junctions.size());
        for (std::size_t k = 0; k < streets[n].junctions.size(); ++k)
            splits.push_back({static_cast<int>(n), static_cast<int>(k)});
    }
    // Service lanes (weight 1) make up about a quarter of a real city's road features; beyond
    // those, street segments are merged across junctions.
    std::vector<LaneSite> sites = laneSites(std::max(targetRoads / 4, targetRoads - features));
    const int laneCapacity = static_cast<int>(sites.size());
    const int minimumLanes = std::min(std::max(3, targetRoads / 4), laneCapacity);
    const int excess = features + minimumLanes - targetRoads;
    std::vector<std::vector<std::uint8_t>> keepSplit(streets.size());
    for (std::size_t n = 0; n < streets.size(); ++n) keepSplit[n].assign(streets[n].junctions.size(), 1);
    if (excess > 0) {
        random.shuffle(splits);
        const std::size_t merges = std::min(splits.size(), static_cast<std::size_t>(excess));
        for (std::size_t m = 0; m < merges; ++m)
            keepSplit[static_cast<std::size_t>(splits[m].first)][static_cast<std::size_t>(splits[m].second)] = 0;
        features -= static_cast<int>(merges);
    }
    for (std::size_t n = 0; n < streets.size(); ++n) {
        const Street& street = streets[n];
        const Interval& interval = *street.interval;
        const std::vector<Point2>& points = street.line->points;
        for (const ClipEnd* end : {&interval.start, &interval.end})
            if (end->ref.road >= 0)
                m_inserts[static_cast<std::size_t>(end->ref.road)].push_back({end->ref.segment, end->s, end->point});
        std::vector<Point2> line{interval.start.point};
        const int first = static_cast<int>(std::floor(interval.start.param)) + 1;
        const int last = static_cast<int>(std::ceil(interval.end.param)) - 1;
        std::size_t nextJunction = 0;
        for (int k = first; k <= last; ++k) {
            line.push_back(points[static_cast<std::size_t>(k)]);
            if (nextJunction < street.junctions.size() && street.junctions[nextJunction] == k) {
                if (keepSplit[n][nextJunction]) {
                    m_roads.push_back({line, street.line->weight, street.line->name});
                    line = {points[static_cast<std::size_t>(k)]};
                }
                ++nextJunction;
            }
        }
        line.push_back(interval.end.point);
        m_roads.push_back({std::move(line), street.line->weight, street.line->name});
    }
    addLanes(std::move(sites), std::max(minimumLanes, targetRoads - features));
}

std::vector<CityBuilder::LaneSite> CityBuilder::laneSites(int wanted) const {
    Random random(streamSeed(m_spec.seed, 6));
    std::vector<LaneSite> first;   // one lane per block
    std::vector<LaneSite> second;  // a cul-de-sac from the opposite street
    Box2 lake;
    for (const Point2& p : m_lakeShore) lake.add(p);
    lake = lake.expanded(20.0);
    auto notPerimeter = [&](const LaneSite& site) {
        return !m_grids[static_cast<std::size_t>(site.grid)].perimeterBlocks;
    };
    // Complete blocks first; blocks cut by the district boundary (which need a clearance test
    // against its roads) only where the complete ones do not give enough lanes.
    for (int round = 0; round < 2; ++round) {
        if (round == 1 && std::count_if(first.begin(), first.end(), notPerimeter) +
                                  std::count_if(second.begin(), second.end(), notPerimeter) >=
                              wanted)
            break;
        for (std::size_t g = 0; g < m_grids.size(); ++g) {
            const Grid& grid = m_grids[g];
            const Region& region = m_regions[static_cast<std::size_t>(grid.region)];
            // A lane in a block cut by the district boundary must stay clear of that boundary's roads.
            auto clearOfBoundary = [&](Point2 p) {
                if (!onLand(region, p)) return false;
                const Box2 near = Box2{p, p}.expanded(25.0);
                for (const std::vector<EdgeRef>* edges : {&region.edges, &region.extraEdges})
                    for (const EdgeRef& edge : *edges) {
                        const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(edge.road)].line;
                        const Point2 a = line[static_cast<std::size_t>(edge.segment)];
                        const Point2 b = line[static_cast<std::size_t>(edge.segment) + 1];
                        if (segmentBox(a, b).overlaps(near) && pointSegmentDistance(p, a, b) < 25.0) return false;
                    }
                return true;
            };
            // The street must exist at the mid-block vertex the lane starts from.
            auto covered = [&](const GridLine& line, int i) {
                const double mid = i * grid.sub + grid.sub / 2;
                for (const Interval& interval : line.intervals)
                    if (interval.start.param < mid && mid < interval.end.param) return true;
                return false;
            };
            for (int j = 0; j + 1 < grid.nj(); ++j)
                for (int i = 0; i + 1 < grid.ni(); ++i) {
                    const bool land = grid.blockLand[grid.blockIndex(i, j)] != 0;
                    if (land != (round == 0)) continue;
                    const double width =
                        grid.uOffsets[static_cast<std::size_t>(i) + 1] - grid.uOffsets[static_cast<std::size_t>(i)];
                    const double y0 = grid.vOffsets[static_cast<std::size_t>(j)];
                    const double y1 = grid.vOffsets[static_cast<std::size_t>(j) + 1];
                    if (width < 70.0 || y1 - y0 < 60.0) continue;
                    const double x = grid.subU(i, grid.sub / 2);
                    if (region.hasLake && lake.overlaps(segmentBox(grid.at(x, y0), grid.at(x, y1)))) continue;
                    const bool bottom = covered(grid.uLines[static_cast<std::size_t>(j)], i) &&
                                        (land || (clearOfBoundary(grid.at(x, y0 + 0.25 * (y1 - y0))) &&
                                                  clearOfBoundary(grid.at(x, y0 + 0.45 * (y1 - y0)))));
                    const bool top = covered(grid.uLines[static_cast<std::size_t>(j) + 1], i) &&
                                     (land || (clearOfBoundary(grid.at(x, y1 - 0.25 * (y1 - y0))) &&
                                               clearOfBoundary(grid.at(x, y1 - 0.4 * (y1 - y0)))));
                    if (bottom) first.push_back({static_cast<int>(g), i, j, false, land});
                    if (bottom && top) second.push_back({static_cast<int>(g), i, j, true, false});
                    if (!bottom && top) first.push_back({static_cast<int>(g), i, j, true, false});
                }
        }
    }
    random.shuffle(first);
    random.shuffle(second);
    // Perimeter blocks take lanes (courtyard drives) only once the other districts are used up,
    // and only a third of them, so that most keep their courtyards.
    std::vector<LaneSite> sites;
    std::vector<LaneSite> perimeter;
    for (const std::vector<LaneSite>* list : {&first, &second})
        for (const LaneSite& site : *list) (notPerimeter(site) ? sites : perimeter).push_back(site);
    perimeter.resize(perimeter.size() / 3);
    sites.insert(sites.end(), perimeter.begin(), perimeter.end());
    return sites;
}

void CityBuilder::addLanes(std::vector<LaneSite> sites, int count) {
    Random random(streamSeed(m_spec.seed, 10));
    // Cul-de-sacs from the mid-block vertex of a street (so they start exactly on it), or through
    // lanes that end on the mid-block vertex of the opposite street and split the block.
    std::vector<std::vector<std::uint8_t>> through(m_grids.size());
    for (std::size_t g = 0; g < m_grids.size(); ++g) through[g].assign(m_grids[g].blockLand.size(), 0);
    constexpr int kPieces = 6;
    for (const LaneSite& site : sites) {
        if (count <= 0) break;
        const Grid& grid = m_grids[static_cast<std::size_t>(site.grid)];
        const District type = m_regions[static_cast<std::size_t>(grid.region)].type;
        const std::size_t block = grid.blockIndex(site.i, site.j);
        if (through[static_cast<std::size_t>(site.grid)][block]) continue;
        const double x = grid.subU(site.i, grid.sub / 2);
        const double y0 = grid.vOffsets[static_cast<std::size_t>(site.j)];
        const double y1 = grid.vOffsets[static_cast<std::size_t>(site.j) + 1];
        std::vector<Point2> line;
        if (!site.fromTop) {
            const bool isThrough = site.throughAllowed && random.chance(type == District::Industrial ? 0.5 : 0.3);
            const double end = isThrough ? y1 : y0 + (y1 - y0) * random.uniform(0.4, 0.45);
            line.push_back(grid.at(x, y0));
            for (int p = 1; p < kPieces; ++p) line.push_back(grid.at(x, y0 + (end - y0) * p / kPieces));
            line.push_back(grid.at(x, end));
            if (isThrough) through[static_cast<std::size_t>(site.grid)][block] = 1;
        } else {
            const double end = y1 - (y1 - y0) * random.uniform(0.35, 0.4);
            line.push_back(grid.at(x, y1));
            for (int p = 1; p < kPieces; ++p) line.push_back(grid.at(x, y1 + (end - y1) * p / kPieces));
            line.push_back(grid.at(x, end));
        }
        m_lanes.push_back({site.grid, site.i, site.j, line});
        m_roads.push_back({std::move(line), 1, ""});
        --count;
    }
}

void CityBuilder::splitRoadsToReach(int targetRoads) {
    // Few blocks take lanes (a small target city): split the roads with the most vertices instead.
    while (static_cast<int>(m_roads.size()) < targetRoads) {
        std::size_t longest = m_roads.size();
        std::size_t mostVertices = 2;
        for (std::size_t r = 0; r < m_roads.size(); ++r)
            if (m_roads[r].line.size() > mostVertices) {
                mostVertices = m_roads[r].line.size();
                longest = r;
            }
        if (longest == m_roads.size()) break;
        RoadLine& road = m_roads[longest];
        const std::size_t middle = road.line.size() / 2;
        RoadLine second{std::vector<Point2>(road.line.begin() + static_cast<std::ptrdiff_t>(middle), road.line.end()),
                        road.weight, road.name};
        road.line.resize(middle + 1);
        m_roads.push_back(std::move(second));
    }
}

void CityBuilder::applyInserts() {
    for (std::size_t r = 0; r < m_inserts.size(); ++r) {
        std::vector<Insert>& inserts = m_inserts[r];
        if (inserts.empty()) continue;
        std::sort(inserts.begin(), inserts.end(), [](const Insert& a, const Insert& b) {
            return a.segment != b.segment ? a.segment < b.segment : a.s < b.s;
        });
        const std::vector<Point2>& old = m_roads[r].line;
        std::vector<Point2> line;
        std::size_t next = 0;
        for (std::size_t k = 0; k < old.size(); ++k) {
            if (line.empty() || line.back() != old[k]) line.push_back(old[k]);
            while (next < inserts.size() && inserts[next].segment == static_cast<int>(k)) {
                const Point2 p = inserts[next].point;
                const bool atEnd = k + 1 < old.size() && p == old[k + 1];
                if (line.back() != p && !atEnd) line.push_back(p);
                ++next;
            }
        }
        m_roads[r].line = std::move(line);
    }
}

// ------------------------------------------------------------------------------------------------
// Buildings

void CityBuilder::buildIndexes() {
    const double half = 1.15 * m_layout.radius_m + 200.0;
    m_indexExtent = {};
    m_indexExtent.add({-half, -half});
    m_indexExtent.add({half, half});
    m_segments.clear();
    std::vector<Box2> boxes;
    std::size_t segmentCount = m_riverCentre.size() + m_lakeArea.outer.size();
    for (const RoadLine& road : m_roads) segmentCount += road.line.size();
    m_segments.reserve(segmentCount);
    boxes.reserve(segmentCount);
    auto addSegment = [&](Point2 a, Point2 b, double clearance_m) {
        m_segments.push_back({a, b, clearance_m});
        boxes.push_back(segmentBox(a, b).expanded(clearance_m));
    };
    for (const RoadLine& road : m_roads)
        for (std::size_t k = 0; k + 1 < road.line.size(); ++k)
            addSegment(road.line[k], road.line[k + 1], roadClearance_m(road.weight));
    // The river centre line with the half width: a box clear of it is clear of the river band.
    for (std::size_t k = 0; k + 1 < m_riverCentre.size(); ++k)
        addSegment(m_riverCentre[k], m_riverCentre[k + 1], m_layout.riverHalfWidth_m + kWaterClearance_m);
    const Ring& lake = m_lakeArea.outer;
    for (std::size_t k = 0; k < lake.size(); ++k) addSegment(lake[k], lake[(k + 1) % lake.size()], kWaterClearance_m);
    m_segmentIndex.emplace(m_indexExtent, kIndexCell_m, boxes);
}

bool CityBuilder::tryPlace(const Shape& shape, const Frame& frame, int group, const Region* membership,
                           std::int32_t globalLandmark) {
    std::array<Obb, 4> parts;
    const std::size_t partCount = std::min<std::size_t>(shape.parts.size(), parts.size());
    Box2 bounds;
    for (std::size_t p = 0; p < partCount; ++p) {
        const LocalRect& rect = shape.parts[p];
        Obb& box = parts[p];
        box.centre = frame.map(0.5 * (rect.x0 + rect.x1), 0.5 * (rect.y0 + rect.y1));
        box.axis = frame.a;
        box.halfX_m = 0.5 * (rect.x1 - rect.x0);
        box.halfY_m = 0.5 * (rect.y1 - rect.y0);
        const Box2 partBounds = box.bounds();
        bounds.add(partBounds.lo);
        bounds.add(partBounds.hi);
    }
    if (membership && !membership->locator.contains(parts[0].centre)) return false;
    // The outer ring stays within a few percent of the city radius: test the ring only near it.
    if (length(parts[0].centre) > 0.9 * m_layout.radius_m && !m_cityLocator.contains(parts[0].centre)) return false;
    // Overlap with placed buildings.
    bool clear = m_buildingIndex->visit(bounds.expanded(kBuildingGap_m), [&](std::uint32_t id) {
        const Obb& other = m_buildingParts[id];
        for (std::size_t p = 0; p < partCount; ++p)
            if (obbsOverlap(parts[p], other, kBuildingGap_m)) return false;
        return true;
    });
    if (!clear) return false;
    // Roads (by weight) and water.
    for (std::size_t p = 0; p < partCount && clear; ++p) {
        const Obb& box = parts[p];
        const double radius = box.circumradius();
        // Segments are indexed by their box grown by their clearance, so the part's own box suffices.
        clear = m_segmentIndex->visit(box.bounds(), [&](std::uint32_t id) {
            const IndexedSegment& segment = m_segments[id];
            if (pointSegmentDistance(box.centre, segment.a, segment.b) > radius + segment.clearance_m) return true;
            return segmentObbDistance(box, segment.a, segment.b) >= segment.clearance_m;
        });
    }
    if (!clear) return false;
    if (m_lakeMaxRadius_m > 0.0 && length(parts[0].centre - m_lakeCentre) < m_lakeMaxRadius_m + 5.0 &&
        m_lakeLocator.contains(parts[0].centre))
        return false;

    PlacedBuilding building;
    building.first = static_cast<std::uint32_t>(m_points.size());
    building.outerCount = static_cast<std::uint16_t>(shape.outer.size());
    building.holeCount = static_cast<std::uint16_t>(shape.hole.size());
    // Outer rings counter-clockwise, holes clockwise, whatever the frame's handedness.
    auto appendRing = [&](const auto& ring, bool counterClockwise) {
        const std::size_t begin = m_points.size();
        double twiceArea = 0.0;
        for (std::size_t k = 0; k < ring.size(); ++k) {
            m_points.push_back(frame.map(ring[k].x, ring[k].y));
            const Point2 a = frame.map(ring[k].x, ring[k].y);
            const Point2 b = frame.map(ring[(k + 1) % ring.size()].x, ring[(k + 1) % ring.size()].y);
            twiceArea += cross(a, b);
        }
        if ((twiceArea > 0.0) != counterClockwise)
            std::reverse(m_points.begin() + static_cast<std::ptrdiff_t>(begin), m_points.end());
    };
    appendRing(shape.outer, true);
    if (!shape.hole.empty()) appendRing(shape.hole, false);
    building.group = group;
    building.globalLandmark = globalLandmark;
    m_buildings.push_back(std::move(building));
    for (std::size_t p = 0; p < partCount; ++p) {
        m_buildingParts.push_back(parts[p]);
        m_buildingIndex->insert(parts[p].bounds(), static_cast<std::uint32_t>(m_buildingParts.size() - 1));
    }
    return true;
}

RowStyle CityBuilder::rowStyle(District type, double lotScale) const {
    RowStyle style;
    switch (type) {
    case District::Centre:
        style = {24.0 * lotScale, 42.0 * lotScale, 0.8, 0.8, true, {}, 0.0, 0.0};
        style.shape = [](Random& random, double w) {
            const double d = random.uniform(11.0, 15.0);
            if (w > 12.0 && random.chance(0.25))
                return lShape(w, d, random.uniform(5.0, 7.0), random.uniform(6.0, 12.0), random.chance(0.5));
            return rectShape(-w / 2.0, 0.0, w / 2.0, d);
        };
        break;
    case District::Suburb:
        style = {30.0 * lotScale, 48.0 * lotScale, 0.0, 0.0, false, {}, 0.14, 0.3};
        style.shape = [](Random& random, double lot) {
            // Detached houses and small apartment villas: the wider the lot, the bigger the house.
            const double w = std::clamp(lot * random.uniform(0.35, 0.5), std::min(8.0, lot - 4.0), lot - 4.0);
            const double d = std::min(w, random.uniform(9.0, 14.0));
            const double garden = random.uniform(3.0, 7.0);
            if (random.chance(0.15))
                return lShape(w, d, random.uniform(4.0, 5.0), random.uniform(4.0, 6.0), random.chance(0.5));
            Shape shape = rectShape(-w / 2.0, garden, w / 2.0, garden + d);
            return shape;
        };
        break;
    case District::Industrial:
        style = {35.0 * std::sqrt(lotScale),
                 100.0 * std::sqrt(lotScale),
                 8.0 * lotScale,
                 20.0 * lotScale,
                 false,
                 {},
                 0.0,
                 0.0};
        style.shape = [](Random& random, double w) {
            if (random.chance(0.2)) return rectShape(-std::min(w, 18.0) / 2.0, 0.0, std::min(w, 18.0) / 2.0, 12.0);
            const double d = random.uniform(25.0, 60.0);
            if (random.chance(0.2)) return lShape(w, d, w * 0.3, random.uniform(10.0, 25.0), random.chance(0.5));
            return rectShape(-w / 2.0, 0.0, w / 2.0, d);
        };
        break;
    default:  // Residential, and the frontage along parks
        style = {25.0 * lotScale, 42.0 * lotScale, 4.0 * lotScale, 12.0 * lotScale, false, {}, 0.0, 0.0};
        style.shape = [](Random& random, double w) {
            const double d = random.uniform(10.0, 14.0);
            const double pick = random.uniform();
            if (pick < 0.15) {
                const double slab = random.uniform(35.0, 60.0);
                return rectShape(-slab / 2.0, 0.0, slab / 2.0, random.uniform(10.0, 13.0));
            }
            if (pick < 0.35)
                return lShape(w, d, random.uniform(5.0, 8.0), random.uniform(6.0, 12.0), random.chance(0.5));
            if (pick < 0.47 && w >= 16.0) return uShape(w, d, random.uniform(5.0, 6.5), random.uniform(6.0, 10.0));
            return rectShape(-w / 2.0, 0.0, w / 2.0, d);
        };
        break;
    }
    return style;
}

void CityBuilder::placeRow(const std::vector<Point2>& polyline, double startOffset_m, double endOffset_m,
                           double setback_m, const RowStyle& style, Random& random, int group,
                           const Region* membership) {
    if (polyline.size() < 2) return;
    const Walker walker(polyline);
    const double available = walker.total() - startOffset_m - endOffset_m;
    if (available < style.frontageMin_m) return;
    std::vector<double> widths;
    std::vector<double> gaps;
    if (style.fill) {
        const double mean = 0.5 * (style.frontageMin_m + style.frontageMax_m);
        const int count =
            std::max(1, static_cast<int>(std::round((available + style.gapMin_m) / (mean + style.gapMin_m))));
        double sum = 0.0;
        for (int n = 0; n < count; ++n) {
            widths.push_back(random.uniform(0.75, 1.25));
            sum += widths.back();
        }
        const double usable = available - style.gapMin_m * (count - 1);
        for (double& w : widths) w *= usable / sum;
        gaps.assign(widths.size(), style.gapMin_m);
    } else {
        double used = 0.0;
        while (true) {
            const double w = random.uniform(style.frontageMin_m, style.frontageMax_m);
            if (used + w > available) break;
            const double gap = random.uniform(style.gapMin_m, style.gapMax_m);
            widths.push_back(w);
            gaps.push_back(gap);
            used += w + gap;
        }
        // Centre the row so both ends keep the same distance to the cross streets.
        startOffset_m += 0.5 * (available - (used - (gaps.empty() ? 0.0 : gaps.back())));
    }
    double s = startOffset_m;
    for (std::size_t n = 0; n < widths.size(); ++n) {
        const double w = widths[n];
        Point2 tangent;
        const Point2 p = walker.at(s + w / 2.0, tangent);
        Frame frame{p + setback_m * perpLeft(tangent), tangent, perpLeft(tangent)};
        Shape shape = style.shape(random, w);
        if (style.rotationChance > 0.0 && random.chance(style.rotationChance)) {
            // Rotate about the footprint's middle: turn the frame and move its origin to match.
            const double angle = random.uniform(-style.rotationJitter_rad, style.rotationJitter_rad);
            const LocalRect& body = shape.parts.front();
            const Point2 pivot{0.5 * (body.x0 + body.x1), 0.5 * (body.y0 + body.y1)};
            const Point2 pivotWorld = frame.map(pivot.x, pivot.y);
            const Point2 a = std::cos(angle) * frame.a + std::sin(angle) * frame.b;
            const Point2 b = perpLeft(a);
            frame = {pivotWorld - pivot.x * a - pivot.y * b, a, b};
        }
        tryPlace(shape, frame, group, membership);
        s += w + gaps[n];
    }
}

void CityBuilder::fillPerimeterBlock(const Grid& grid, int i, int j, Random& random, double lotScale, int group,
                                     const Region* membership) {
    const std::size_t ui = static_cast<std::size_t>(i);
    const std::size_t vj = static_cast<std::size_t>(j);
    const double x0 = grid.uOffsets[ui] + roadSetback_m(grid.vLines[ui].weight);
    const double x1 = grid.uOffsets[ui + 1] - roadSetback_m(grid.vLines[ui + 1].weight);
    const double y0 = grid.vOffsets[vj] + roadSetback_m(grid.uLines[vj].weight);
    const double y1 = grid.vOffsets[vj + 1] - roadSetback_m(grid.uLines[vj + 1].weight);
    const double W = x1 - x0;
    const double H = y1 - y0;
    const Point2 o = grid.at(x0, y0);
    const double depth = random.uniform(12.0, 16.0);
    if (W < 2.0 * depth + 12.0 || H < 2.0 * depth + 12.0) {
        if (W > 10.0 && H > 10.0) tryPlace(rectShape(0.0, 0.0, W, H), {o, grid.u, grid.v}, group, membership);
        return;
    }
    // A single courtyard building, unless a lane runs into the block.
    if (random.chance(0.4) && tryPlace(courtyardShape(W, H, depth), {o, grid.u, grid.v}, group, membership)) return;
    // Corner buildings, then lots between them; frames turn 90 degrees at each corner.
    const std::array<Frame, 4> frames{Frame{o, grid.u, grid.v}, Frame{o + W * grid.u, grid.v, -grid.u},
                                      Frame{o + W * grid.u + H * grid.v, -grid.u, -grid.v},
                                      Frame{o + H * grid.v, -grid.v, grid.u}};
    const std::array<double, 4> edgeLength{W, H, W, H};
    std::array<double, 4> armOut{};  // along the edge that leaves the corner
    std::array<double, 4> armIn{};   // along the edge that arrives at the corner
    for (std::size_t c = 0; c < 4; ++c) {
        armOut[c] = random.uniform(depth + 4.0, depth + 12.0);
        armIn[c] = random.uniform(depth + 4.0, depth + 12.0);
        tryPlace(cornerShape(armOut[c], armIn[c], depth), frames[c], group, membership);
    }
    const RowStyle style = rowStyle(District::Centre, lotScale);
    for (std::size_t e = 0; e < 4; ++e) {
        const Frame& frame = frames[e];
        const double from = armOut[e] + 0.8;
        const double to = edgeLength[e] - armIn[(e + 1) % 4] - 0.8;
        if (to - from < 8.0) continue;
        placeRow({frame.origin, frame.origin + edgeLength[e] * frame.a}, from, edgeLength[e] - to, 0.0, style, random,
                 group, membership);
    }
}

void CityBuilder::fillBlock(const Grid& grid, int i, int j, Random& random, double lotScale) {
    const Region& region = m_regions[static_cast<std::size_t>(grid.region)];
    const bool land = grid.blockLand[grid.blockIndex(i, j)] != 0;
    // Blocks cut by the district boundary only keep lots whose middle lies in the district.
    const Region* membership = land ? nullptr : &region;
    if (!land) {
        int inside = 0;
        for (int c = 0; c < 4; ++c) {
            const Point2 corner = grid.at(grid.uOffsets[static_cast<std::size_t>(i + (c & 1))],
                                          grid.vOffsets[static_cast<std::size_t>(j + (c >> 1))]);
            inside += onLand(region, corner);
        }
        const Point2 middle = grid.at(
            0.5 * (grid.uOffsets[static_cast<std::size_t>(i)] + grid.uOffsets[static_cast<std::size_t>(i) + 1]),
            0.5 * (grid.vOffsets[static_cast<std::size_t>(j)] + grid.vOffsets[static_cast<std::size_t>(j) + 1]));
        inside += onLand(region, middle);
        if (inside == 0) return;
    }
    const int group = newGroup(region.type, grid.region);
    if (grid.perimeterBlocks && !random.chance(0.04)) {
        fillPerimeterBlock(grid, i, j, random, lotScale, group, membership);
        return;
    }
    const RowStyle style = rowStyle(region.type, lotScale);
    const GridLine& bottom = grid.uLines[static_cast<std::size_t>(j)];
    const GridLine& top = grid.uLines[static_cast<std::size_t>(j) + 1];
    const GridLine& left = grid.vLines[static_cast<std::size_t>(i)];
    const GridLine& right = grid.vLines[static_cast<std::size_t>(i) + 1];
    auto span = [&](const GridLine& line, int from, bool reversed) {
        std::vector<Point2> points(line.points.begin() + from * grid.sub,
                                   line.points.begin() + (from + 1) * grid.sub + 1);
        if (reversed) std::reverse(points.begin(), points.end());
        return points;
    };
    // A yard: buildings along one street only, the rest of the block empty.
    const double sparseChance = region.type == District::Industrial ? 0.3 : 0.04;
    const bool sparse = random.chance(sparseChance);
    const double cornerGap = 2.0;
    placeRow(span(bottom, i, false), roadSetback_m(left.weight) + cornerGap, roadSetback_m(right.weight) + cornerGap,
             roadSetback_m(bottom.weight), style, random, group, membership);
    if (sparse) return;
    placeRow(span(top, i, true), roadSetback_m(right.weight) + cornerGap, roadSetback_m(left.weight) + cornerGap,
             roadSetback_m(top.weight), style, random, group, membership);
    // Side streets where the block is deep enough to leave room behind the rows above.
    const double depth = grid.vOffsets[static_cast<std::size_t>(j) + 1] - grid.vOffsets[static_cast<std::size_t>(j)];
    const double rowDepth =
        region.type == District::Industrial ? 60.0 : (region.type == District::Suburb ? 20.0 : 26.0);
    if (depth > 2.0 * rowDepth + 40.0) {
        const double skip = rowDepth + 12.0;
        placeRow(span(right, j, false), skip, skip, roadSetback_m(right.weight), style, random, group, membership);
        placeRow(span(left, j, true), skip, skip, roadSetback_m(left.weight), style, random, group, membership);
    }
}

void CityBuilder::placeRegionFrontage(int regionIndex, Random& random, double lotScale, bool singleEdge) {
    const Region& region = m_regions[static_cast<std::size_t>(regionIndex)];
    const RowStyle style = rowStyle(region.type == District::Park ? District::Residential : region.type, lotScale);
    const int group = newGroup(region.type == District::Park ? District::Residential : region.type, regionIndex);
    // Runs of consecutive edges along the same road.
    std::size_t start = 0;
    const std::size_t n = region.edges.size();
    while (start < n && region.edges[start].road == region.edges[(start + n - 1) % n].road) ++start;
    if (start == n) start = 0;
    struct Run {
        std::vector<Point2> points;
        int weight;
        double length_m;
    };
    std::vector<Run> runs;
    std::size_t k = 0;
    while (k < n) {
        const int road = region.edges[(start + k) % n].road;
        Run run{{region.polygon[(start + k) % n]}, m_roads[static_cast<std::size_t>(road)].weight, 0.0};
        while (k < n && region.edges[(start + k) % n].road == road) {
            run.points.push_back(region.polygon[(start + k + 1) % n]);
            run.length_m += length(run.points.back() - run.points[run.points.size() - 2]);
            ++k;
        }
        runs.push_back(std::move(run));
    }
    // A park keeps buildings along one edge only: the longest one that takes some.
    if (singleEdge)
        std::stable_sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.length_m > b.length_m; });
    const double corner = 30.0;
    for (const Run& run : runs) {
        const std::size_t before = m_buildings.size();
        placeRow(run.points, corner, corner, roadSetback_m(run.weight), style, random, group, &region);
        if (singleEdge && m_buildings.size() >= before + 3) return;
    }
}

void CityBuilder::placeGlobalLandmarks() {
    Random random(streamSeed(m_spec.seed, 7));
    const int count = std::min(m_layout.landmarks, static_cast<int>(kGlobalLandmarks.size()));
    for (int n = 0; n < count; ++n) {
        const GlobalLandmark& landmark = kGlobalLandmarks[static_cast<std::size_t>(n)];
        const Point2 target = polar(landmark.radiusFraction * m_layout.radius_m, landmark.angle_deg * kPi / 180.0);
        // Align with the district's streets where there is a grid.
        Point2 axis = polar(1.0, random.uniform(0.0, kPi));
        for (const Region& region : m_regions)
            if (region.grid >= 0 && region.locator.contains(target))
                axis = m_grids[static_cast<std::size_t>(region.grid)].u;
        Shape shape;
        switch (landmark.shape) {
        case LandmarkShape::Tower:
            shape = roundShape(landmark.size_m, 0.0);
            break;
        case LandmarkShape::Office:
            shape = rectShape(-landmark.size_m / 2, -landmark.size_m / 2, landmark.size_m / 2, landmark.size_m / 2);
            break;
        case LandmarkShape::Slab:
            shape = rectShape(-landmark.size_m / 2, -8.0, landmark.size_m / 2, 8.0);
            break;
        case LandmarkShape::Church:
            shape = crossShape(landmark.size_m, landmark.size_m * 0.3, landmark.size_m * 0.6, landmark.size_m * 0.2);
            for (Point2& p : shape.outer) p.y -= landmark.size_m / 2;
            for (LocalRect& rect : shape.parts) {
                rect.y0 -= landmark.size_m / 2;
                rect.y1 -= landmark.size_m / 2;
            }
            break;
        }
        // Spiral out from the target until the footprint fits between roads and water.
        const double step_m = 7.0;
        for (int attempt = 0; attempt < 3000; ++attempt) {
            const double radius = step_m * std::sqrt(static_cast<double>(attempt));
            const Point2 centre = target + polar(radius, 2.39996323 * attempt);
            if (tryPlace(shape, {centre, axis, perpLeft(axis)}, newGroup(District::Centre, -1), nullptr, n)) break;
            m_groups.pop_back();
        }
    }
}

void CityBuilder::placeBuildings(double lotScale) {
    m_buildings.clear();
    m_buildingParts.clear();
    m_points.clear();
    m_groups.clear();
    m_buildingIndex.emplace(m_indexExtent, kIndexCell_m);
    m_buildings.reserve(static_cast<std::size_t>(1.3 * m_spec.buildings) + 64);
    m_buildingParts.reserve(static_cast<std::size_t>(2.0 * m_spec.buildings) + 64);
    m_points.reserve(static_cast<std::size_t>(9.0 * m_spec.buildings) + 64);
    placeGlobalLandmarks();
    for (std::size_t r = 0; r < m_regions.size(); ++r) {
        const Region& region = m_regions[r];
        Random random(streamSeed(m_spec.seed, 20000 + r));
        if (region.type == District::Forest) continue;
        if (region.type == District::Park) {
            placeRegionFrontage(static_cast<int>(r), random, lotScale, true);
            continue;
        }
        if (region.grid < 0) continue;
        const Grid& grid = m_grids[static_cast<std::size_t>(region.grid)];
        for (int j = 0; j + 1 < grid.nj(); ++j)
            for (int i = 0; i + 1 < grid.ni(); ++i) fillBlock(grid, i, j, random, lotScale);
        if (region.type != District::Industrial) placeRegionFrontage(static_cast<int>(r), random, lotScale, false);
    }
    // Houses along the cul-de-sacs and through lanes, behind the street rows.
    for (const Lane& lane : m_lanes) {
        const Grid& grid = m_grids[static_cast<std::size_t>(lane.grid)];
        const Region& region = m_regions[static_cast<std::size_t>(grid.region)];
        if (region.type == District::Industrial) continue;
        Random random(streamSeed(m_spec.seed, 40000 + static_cast<std::uint64_t>(&lane - m_lanes.data())));
        const RowStyle style = rowStyle(region.type, lotScale);
        const int group = newGroup(region.type, grid.region);
        const double skip = 28.0;
        std::vector<Point2> reversed(lane.line.rbegin(), lane.line.rend());
        placeRow(lane.line, skip, 4.0, roadSetback_m(1), style, random, group, nullptr);
        placeRow(reversed, 4.0, skip, roadSetback_m(1), style, random, group, nullptr);
    }
}

void CityBuilder::assignHeights(CityModel& city) const {
    Random random(streamSeed(m_spec.seed, 8));
    struct Range {
        double low, high, jitter;
    };
    auto range = [](District type) {
        switch (type) {
        case District::Centre:
            return Range{18.0, 25.0, 1.5};
        case District::Suburb:
            return Range{4.0, 9.0, 2.5};
        case District::Industrial:
            return Range{6.0, 12.0, 2.5};
        default:
            return Range{8.0, 15.0, 1.5};
        }
    };
    std::vector<double> groupMean(m_groups.size());
    for (std::size_t g = 0; g < m_groups.size(); ++g) {
        const Range r = range(m_groups[g].type);
        groupMean[g] = random.uniform(r.low + 1.0, r.high - 1.0);
    }
    std::vector<std::vector<std::size_t>> members(m_groups.size());
    for (std::size_t b = 0; b < city.buildings.size(); ++b) {
        Building& building = city.buildings[b];
        const PlacedBuilding& placed = m_buildings[b];
        if (placed.globalLandmark >= 0) {
            building.height_m = kGlobalLandmarks[static_cast<std::size_t>(placed.globalLandmark)].height_m;
            building.name = kGlobalLandmarks[static_cast<std::size_t>(placed.globalLandmark)].name;
            continue;
        }
        const std::size_t g = static_cast<std::size_t>(placed.group);
        const Range r = range(m_groups[g].type);
        building.height_m = std::clamp(groupMean[g] + random.uniform(-r.jitter, r.jitter), r.low, r.high);
        members[g].push_back(b);
    }
    // Local landmarks: now and then one building of a block stands far above its neighbours (a
    // church tower, a chimney, a high-rise), so every cell can have one and the hierarchy has
    // candidates all over the city.
    int churches = 0;
    for (std::size_t g = 0; g < m_groups.size(); ++g) {
        if (members[g].size() < 6) continue;
        const District type = m_groups[g].type;
        const double chance = type == District::Industrial ? 0.12 : (type == District::Suburb ? 0.05 : 0.08);
        if (!random.chance(chance)) continue;
        const std::size_t b =
            members[g][static_cast<std::size_t>(random.uniformInt(0, static_cast<int>(members[g].size()) - 1))];
        Building& building = city.buildings[b];
        const double pick = random.uniform();
        if (type == District::Industrial) {
            building.height_m = random.uniform(35.0, 60.0);
            building.name = pick < 0.5 ? "Schornstein" : "Silo";
        } else if (pick < 0.5) {
            building.height_m = random.uniform(45.0, 75.0);
            building.name = kChurchNames[static_cast<std::size_t>(churches++) % kChurchNames.size()];
        } else {
            building.height_m = groupMean[g] * random.uniform(2.5, 4.0);
            building.name = "Hochhaus";
        }
    }
}

CityModel CityBuilder::build() {
    CityModel city;
    city.frame.crs = "EPSG:32633";
    city.frame.origin = {391000.0, 5820000.0};

    buildSkeleton();
    m_inserts.assign(m_roads.size(), {});
    buildRiver();
    // The bank roads cut the districts they cross.
    for (Region& region : m_regions)
        for (int road : m_bankRoads) {
            const std::vector<Point2>& line = m_roads[static_cast<std::size_t>(road)].line;
            for (std::size_t k = 0; k + 1 < line.size(); ++k)
                if (segmentBox(line[k], line[k + 1]).overlaps(region.bounds))
                    region.extraEdges.push_back({road, static_cast<int>(k)});
        }
    buildLake();
    m_skeletonRoads = static_cast<int>(m_roads.size());
    m_inserts.resize(m_roads.size());
    assignDistrictTypes();

    // Streets: scale the blocks so that the street count lands near the requested road count,
    // leaving a share for service lanes.
    const int targetRoads = std::max(m_spec.roadFeatures, 1);
    double blockScale = 1.0;
    for (int attempt = 0; attempt < 3; ++attempt) {
        buildGrids(blockScale);
        // A small town's streets are merged across junctions more often (whole streets as one
        // feature), so its blocks can stay town-sized within its road budget.
        const double wanted = (m_layout.radius_m < 5000.0 ? 1.2 : 0.7) * std::max(1, targetRoads - m_skeletonRoads);
        const double ratio = countGridFeatures() / wanted;
        if (std::abs(ratio - 1.0) < 0.15 || attempt == 2) break;
        blockScale *= std::clamp(std::sqrt(ratio), 0.6, 1.6);
    }
    emitStreets(targetRoads);
    applyInserts();
    splitRoadsToReach(targetRoads);
    buildIndexes();

    // Buildings: calibrate the lot widths, then trim the surplus to the exact count.
    // The count falls roughly as 1 / lot width; keep the best scale that reaches the target.
    const int targetBuildings = std::max(m_spec.buildings, 0);
    double lotScale = 1.0;
    double bestAbove = 0.0;  // the largest lot scale seen that reached the target
    constexpr int kAttempts = 5;
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
        placeBuildings(lotScale);
        const double count = static_cast<double>(m_buildings.size());
        if (count >= targetBuildings) bestAbove = std::max(bestAbove, lotScale);
        if (count >= targetBuildings && count <= 1.25 * targetBuildings) break;
        if (attempt + 2 == kAttempts && bestAbove > 0.0) {
            if (count < targetBuildings || lotScale != bestAbove) {
                lotScale = bestAbove;
                continue;
            }
            break;
        }
        if (attempt + 1 == kAttempts) break;
        lotScale *= std::clamp(count / (1.1 * targetBuildings), 0.5, 2.0);
        lotScale = std::max(lotScale, 0.25);
    }
    if (static_cast<int>(m_buildings.size()) > targetBuildings) {
        Random random(streamSeed(m_spec.seed, 9));
        std::vector<std::size_t> removable;
        for (std::size_t b = 0; b < m_buildings.size(); ++b)
            if (m_buildings[b].globalLandmark < 0) removable.push_back(b);
        random.shuffle(removable);
        const std::size_t surplus =
            std::min(removable.size(), m_buildings.size() - static_cast<std::size_t>(targetBuildings));
        std::vector<std::uint8_t> remove(m_buildings.size(), 0);
        for (std::size_t k = 0; k < surplus; ++k) remove[removable[k]] = 1;
        std::vector<PlacedBuilding> kept;
        kept.reserve(m_buildings.size() - surplus);
        for (std::size_t b = 0; b < m_buildings.size(); ++b)
            if (!remove[b]) kept.push_back(std::move(m_buildings[b]));
        m_buildings = std::move(kept);
    }

    city.buildings.reserve(m_buildings.size());
    for (std::size_t b = 0; b < m_buildings.size(); ++b) {
        Building building;
        building.sourceId = "synthetic:b" + std::to_string(b + 1);
        const PlacedBuilding& placed = m_buildings[b];
        const auto first = m_points.begin() + placed.first;
        building.footprint.outer.assign(first, first + placed.outerCount);
        if (placed.holeCount > 0)
            building.footprint.holes.emplace_back(first + placed.outerCount,
                                                  first + placed.outerCount + placed.holeCount);
        building.heightSource = HeightSource::Measured;
        city.buildings.push_back(std::move(building));
    }
    assignHeights(city);

    city.roads.reserve(m_roads.size());
    for (std::size_t r = 0; r < m_roads.size(); ++r)
        city.roads.push_back(
            {"synthetic:r" + std::to_string(r + 1), m_roads[r].name, m_roads[r].line, m_roads[r].weight});
    city.water.push_back({"synthetic:w1", m_riverArea});
    if (!m_lakeArea.outer.empty()) city.water.push_back({"synthetic:w2", m_lakeArea});
    return city;
}

}  // namespace

std::optional<SyntheticCitySpec> syntheticCityPreset(std::string_view name) {
    if (name == "tiny") return SyntheticCitySpec{300, 100, 0x7469u};
    if (name == "small") return SyntheticCitySpec{5000, 1100, 0x736d616cu};
    if (name == "berlin") return SyntheticCitySpec{62000, 13000, 0xbe71u};
    return std::nullopt;
}

CityModel generateSyntheticCity(const SyntheticCitySpec& spec) { return CityBuilder(spec).build(); }

}  // namespace cw::generalization
