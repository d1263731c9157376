#pragma once
/// \file
/// Cell-based generalization (Glander & Döllner, seed 000 §4): road cells, local landmarks, a
/// Delaunay landmark hierarchy and levels of abstraction LOA1..n.
///
///     GeneralizedCity result = generalize(city, GeneralizationOptions{});
///     for (const Loa& loa : result.loas) draw(loa.blocks, loa.landmarks);

#include <cw/generalization/CityModel.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace cw::generalization {

/// Feature ids are unique across all LOAs: building i has id i; cells, blocks, road areas and water
/// areas get ids from CityModel::buildings.size() upwards. A landmark keeps its building's id.
using FeatureId = std::uint32_t;
inline constexpr FeatureId kNoFeature = std::numeric_limits<FeatureId>::max();

enum class FeatureKind : std::uint8_t { Building, Cell, Block, Landmark, Road, Water };

/// Per-cell statistics over the buildings whose representative point lies in the cell.
struct CellStats {
    std::uint32_t buildingCount = 0;
    double footprintArea_m2 = 0.0;   ///< accumulated footprint area
    double meanHeight_m = 0.0;
    double heightVariance_m2 = 0.0;  ///< population variance
};

/// A face of the road arrangement.
struct Cell {
    FeatureId id = kNoFeature;
    FeatureId generalizesTo = kNoFeature;  ///< the cell of the next LOA that contains it
    Polygon polygon;
    CellStats stats;
};

/// What stays of a cell after subtracting roads, water and landmarks, shrunk to its built-up part.
/// One cell may yield several blocks.
struct Block {
    FeatureId id = kNoFeature;
    FeatureId generalizesTo = kNoFeature;  ///< the block of the next LOA that covers most of it
    FeatureId cell = kNoFeature;
    Polygon polygon;
    double height_m = 0.0;      ///< mean height of the non-landmark buildings it aggregates
    double coverage = 0.0;      ///< footprint area of those buildings / block area
    std::uint32_t buildingCount = 0;
};

/// A road or water area as drawn at one LOA (roads buffered by their weight).
struct Area {
    FeatureId id = kNoFeature;
    FeatureKind kind = FeatureKind::Road;
    Polygon polygon;
    int weight = 0;  ///< roads only
};

struct LoaTimings {
    double arrangement_s = 0.0;
    double pointInPolygon_s = 0.0;
    double buffering_s = 0.0;
    double booleanOps_s = 0.0;
    double total_s = 0.0;
};

/// One level of abstraction.
struct Loa {
    int level = 1;                       ///< 1-based
    int minRoadWeight = 0;               ///< roads with weight >= this took part
    std::size_t streets = 0;             ///< road features used
    std::vector<Cell> cells;
    std::vector<Block> blocks;
    std::vector<std::uint32_t> landmarks;    ///< building indices shown as landmarks at this LOA
    std::vector<FeatureId> buildingGeneralizesTo;  ///< per building: its block, or its own id if a landmark, or kNoFeature (skipped)
    std::vector<Area> roads;
    std::vector<Area> water;
    std::size_t slivers = 0;             ///< thin pieces removed after the Boolean operations
    std::size_t shrunkCells = 0;         ///< sparse cells reduced to their built-up part
    std::size_t reusedCells = 0;         ///< cells the finer LOA had unchanged (same buildings, same obstacles): its blocks copied
    double coverage = 0.0;               ///< footprint area in blocks / block area, over the LOA
    LoaTimings seconds;
};

/// Winter et al.'s hierarchy: level 0 holds the initial (local) landmarks, each next level the
/// vertices voted for in the Delaunay triangulation of the level before, down to one.
struct LandmarkHierarchy {
    std::vector<std::vector<std::uint32_t>> levels;  ///< building indices per level
    /// Delaunay edges per level, as index pairs into levels[level].
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> edges;
};

/// How one hierarchy level is spread (seed 000 §4.3: each level about a third of the one below,
/// evenly over the city).
struct LevelSpread {
    std::size_t landmarks = 0;
    double reduction = 0.0;   ///< landmarks of the level below / of this one; 0 for level 0
    /// Clark and Evans' ratio: the mean distance to the nearest other landmark of the level over its
    /// expectation for as many points at random in the city's area (the convex hull of the building
    /// centres): about 1 random, above 1 even, below 1 clustered; 0 for fewer than two landmarks.
    double clarkEvans = 0.0;
};

/// A landmark the viewer exaggerates by distance (seed §5.1).
struct DynamicLandmark {
    std::uint32_t building = 0;
    FeatureId id = kNoFeature;
    Point2 centre{0.0};      ///< footprint centroid, city frame
    double baseZ_m = 0.0;
    double height_m = 0.0;
    double radius_m = 0.0;   ///< radius of the footprint's enclosing circle about centre
    double dStart_m = 0.0;   ///< GeneralizationOptions::dStart_m, lowered for small reference regions
    double dEnd_m = 0.0;     ///< seed eq. 2 at the highest level where the landmark has neighbours
    int topLevel = 0;        ///< highest hierarchy level the landmark reaches
};

struct GeneralizedCity {
    std::vector<Loa> loas;
    LandmarkHierarchy hierarchy;
    std::vector<LevelSpread> hierarchySpread;  ///< per hierarchy level
    std::vector<DynamicLandmark> dynamicLandmarks;
    std::vector<Warning> warnings;
    FeatureId nextFeatureId = 0;   ///< one past the largest id handed out
};

/// See GeneralizationOptions::dStart_m.
inline constexpr double kMinEndToStartRatio = 4.0;

struct GeneralizationOptions {
    double k = 2.0;                  ///< landmark if salience > mean + k sigma of its cell
    /// ... and > mean + localMargin (SalienceWeights::localMargin_m; 0: the paper's test).
    double localMargin = 0.0;
    int loas = 4;                    ///< LOA1 uses all streets; each next drops the lowest weight class
    /// Where exaggeration starts (seed §5.1: 2500 m for all of Berlin's landmarks). A landmark whose
    /// d_end (eq. 2) is less than kMinEndToStartRatio times this has a reference region too small
    /// for it (a district, a small town): its d_start becomes d_end / kMinEndToStartRatio, so that
    /// it is still exaggerated, up to 1 + (ratio - 1) / 4 = 1.75 times, over the outer three
    /// quarters of its interval, instead of never.
    double dStart_m = 2500.0;
    int maxDynamicLandmarks = 10;
    double minCoverage = 0.3;        ///< cells sparser than this are shrunk to their built-up part
    /// Closing radius that joins neighbouring footprints into a built-up area. 40 m joins what lies
    /// less than 80 m apart (a street with front yards on both sides, a courtyard) and leaves a 20 m
    /// margin round the buildings; larger empty ground (parks, yards, the open edge of a cell) is cut
    /// away. Smaller radii break ordinary blocks into building groups that no longer read as blocks.
    double builtUpRadius_m = 40.0;
    double sliverWidth_m = 2.0;      ///< parts thinner than this are removed after the Boolean operations
    double minBlockArea_m2 = 30.0;
    /// Block outlines are simplified to within this many metres, inside the unsimplified block (see
    /// core/blocks.h); LOA n uses n times this (its blocks are seen from n times higher). The
    /// closing and opening leave hundreds of vertices on a block's edge (arcs, the hulls' facets),
    /// each two wall triangles: at 1 m the synthetic Berlin's LOA1 has 43 % fewer block triangles
    /// and a third smaller scene file. Off by default: the few long, thin triangles that remain
    /// draw twice as slowly on Mesa's llvmpipe (its tile binning) as the many short ones they
    /// replace, so it pays only on a GPU. 0 keeps every vertex.
    double simplifyTolerance_m = 0.0;
    /// A cell of LOA n+1 that is a cell of LOA n unchanged, with the same buildings and obstacles,
    /// takes that cell's blocks instead of computing them again (LOA 2 of the synthetic Berlin: 2,547
    /// of 5,746 cells). Off computes every cell: the same result, the check that copying is exact.
    bool reuseUnchangedCells = true;
    /// Half the buffered road width per weight class (index = weight, clamped to the table).
    std::vector<double> roadHalfWidth_m{2.0, 2.5, 4.0, 5.0, 6.0, 7.5, 9.0, 12.0};
    int threads = 0;                 ///< 0: all hardware threads
    /// The salience criterion, seed 000's lessThan (Fig. 5) made a score: one per building (see
    /// salience.h, computeSalience()). The local landmark test (§4.2 eq. 1) compares a building's
    /// score with its cell's mean + k sigma of the scores; the hierarchy votes for the highest score
    /// (§4.3), ties going to the larger building index so that results are deterministic. Empty:
    /// height_m, the paper's criterion.
    std::vector<double> salience;
};

/// Reports progress per stage ("LOA 2: arrangement"); may be empty.
using ProgressSink = std::function<void(const std::string& stage)>;

/// Runs the whole generalization. Degenerate features are skipped and reported in warnings.
GeneralizedCity generalize(const CityModel& city, const GeneralizationOptions& options,
                           const ProgressSink& progress = {});

}  // namespace cw::generalization
