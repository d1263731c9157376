#pragma once
// The generator's state and stages. One CityBuilder builds one city; its stages live in their own
// files (buildSkeleton, buildWater, buildStreetGrids, emitStreets, placeFootprints, placeRows,
// fillBlocks, placeLandmarks, assignHeights) and generateSyntheticCity.cpp runs them in order.
// Private to src/synthetic.

#include <cw/generalization/synthetic.h>

#include "CityParts.h"
#include "Footprints.h"
#include "SyntheticGeometry.h"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cw::generalization::synthetic {

struct CityLayout {
    double radius_m = 500.0;
    std::vector<RingPlan> rings;
    double sampleStep_m = 40.0;
    double riverHalfWidth_m = 20.0;
    double bankGap_m = 14.0;
    int landmarks = 4;
};

/// Radius, rings and sampling for the requested size.
CityLayout planLayout(const SyntheticCitySpec& spec);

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
    std::string streetName(Random& random) const;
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
    std::optional<UniformGrid> m_segmentIndex;
    std::optional<GrowingGrid> m_buildingIndex;
    Box2 m_indexExtent;
    std::vector<Obb> m_buildingParts;
    std::vector<PlacedBuilding> m_buildings;
    std::vector<Point2> m_points;
    std::vector<HeightGroup> m_groups;
};

}  // namespace cw::generalization::synthetic
