#pragma once
/// \file
/// Repair of 2D line data before cells are built (seed 001 §2): building outlines drawn as loose
/// edges become footprints, streets that stop short of crossings are extended and cut. Every
/// repair is reported and every ambiguity is left for a person to decide, never guessed.
///
///     FootprintRepair buildings = repairFootprints(edges, RepairOptions{});
///     StreetRepair streets = repairStreets(roads, readManualJoins("joins.json"), RepairOptions{});
///     writeRepairedGeoPackage("repaired.gpkg", "EPSG:25832", buildings, streets);
///
/// All coordinates are in one metric frame (the inputs' CRS or the city frame), metres.

#include <cw/generalization/CityModel.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cw::generalization {

/// One loose edge of an outline, with the feature it came from (for reports).
struct LineSegment {
    Point2 a;
    Point2 b;
    std::int64_t sourceId = -1;  ///< caller's feature number, -1 when unknown
};

/// What to do with a loop that lies inside another one: a courtyard or a separate building?
enum class NestedLoopRule : std::uint8_t {
    Report,    ///< neither becomes a footprint; both go to the ambiguities (default: don't guess)
    Holes,     ///< the inner loop's outline becomes a hole of the outer footprint (courtyard)
    Separate,  ///< both stay footprints of their own (building in a courtyard)
};

struct RepairOptions {
    double snapTolerance_m = 0.1;       ///< endpoints closer than this are one vertex; touches within it are joins
    double streetExtension_m = 5.0;     ///< a dangling street end is extended at most this far to meet a street
    double minFootprintArea_m2 = 1.0;   ///< smaller loops are slivers: reported, not footprints
    NestedLoopRule nestedLoops = NestedLoopRule::Report;
};

enum class RepairKind : std::uint8_t {
    RemovedZeroLength,       ///< an edge whose ends snapped together
    MergedDuplicate,         ///< an edge drawn twice (or overlapping collinear pieces), kept once
    SplitAtTouch,            ///< an edge cut where another edge's end touches it (T-junction)
    SplitAtCrossing,         ///< two edges cut where they properly cross
    RemovedRedundantVertex,  ///< a collinear vertex removed from a footprint outline
    ExtendedStreet,          ///< a dangling street end extended to meet another street
    ManualJoin,              ///< a join from the manual joins file
};

/// One repair. Endpoint snaps are only counted (RepairReport::snappedEndpoints): there is one per
/// vertex of loose data, millions in a city.
struct Repair {
    RepairKind kind;
    Point2 where;      ///< the point repaired
    std::string what;  ///< a sentence for streets and joins; empty for the bulk building repairs
};

enum class AmbiguityKind : std::uint8_t {
    DanglingEdge,       ///< an edge on no loop (an overshoot tail or an isolated line): dropped
    NestedLoop,         ///< a loop inside another one (see NestedLoopRule)
    SliverLoop,         ///< a loop below RepairOptions::minFootprintArea_m2
    DeadEndNearStreet,  ///< a street end that meets nothing within the tolerance but something within twice it
    UnmatchedJoin,      ///< a manual join whose end is not near any street
};

/// Something left for a person: the geometry (a line, or a closed ring when `closed`) and why.
struct Ambiguity {
    AmbiguityKind kind;
    std::vector<Point2> geometry;
    bool closed = false;
    std::string why;
};

/// Stable short names for reports and GeoPackage attributes ("merged duplicate", "dangling edge").
const char* nameOf(RepairKind kind);
const char* nameOf(AmbiguityKind kind);

struct RepairReport {
    std::size_t inputEdges = 0;
    std::size_t snappedEndpoints = 0;  ///< endpoints moved onto a shared vertex
    std::vector<Repair> repairs;
    std::vector<Ambiguity> ambiguities;

    std::size_t count(RepairKind kind) const;
    std::size_t count(AmbiguityKind kind) const;
};

struct FootprintRepair {
    std::vector<Polygon> footprints;  ///< outer rings counter-clockwise, holes clockwise
    RepairReport report;
};

/// Snaps, dedupes and cuts the edges into a planar graph and returns its bounded faces as
/// footprints. Dangling edges, nested and sliver loops are reported (see the rules in
/// src/repair/repairFootprints.cpp). Deterministic; O(n log n) in the number of edges.
FootprintRepair repairFootprints(std::span<const LineSegment> edges, const RepairOptions& options);

/// A manual join (the paper's "simple manual intervention"): a street piece from `from` to `to`,
/// in the same frame as the streets it joins. Each end snaps to a street end within 1 m, else to
/// the nearest point of a street within RepairOptions::streetExtension_m.
struct ManualJoin {
    Point2 from;
    Point2 to;
};

/// Reads `{"joins": [{"from": [x, y], "to": [x, y]}, ...]}` (coordinates in the inputs' CRS).
/// \throws InputError naming the file and the join on unreadable or malformed input.
std::vector<ManualJoin> readManualJoins(const std::filesystem::path& path);
/// The same for the file's contents `text` already in memory; `sourceName` (a path) starts every
/// message.
std::vector<ManualJoin> parseManualJoins(std::string_view text, std::string_view sourceName);

struct StreetRepair {
    /// The repaired network: lines between junctions, each with the source id, name and weight of
    /// the street it came from (joins get "join#N").
    std::vector<Road> streets;
    RepairReport report;
};

/// Applies the manual joins, then snaps ends, merges duplicates and overlaps, cuts crossings and
/// extends dangling ends up to RepairOptions::streetExtension_m to the first street they meet.
StreetRepair repairStreets(std::span<const Road> streets, std::span<const ManualJoin> joins,
                           const RepairOptions& options);

/// Loose line data read from DXF, shapefile, GeoPackage or any OGR vector source.
struct LineInput {
    std::string crs;  ///< of all inputs ("LOCAL" without a georeference)
    std::vector<LineSegment> buildingEdges;  ///< sourceId: the feature's number across all inputs
    std::vector<Road> streets;               ///< sourceId "layer/fid"; weight from a `weight` field, else 2
    std::vector<Warning> warnings;           ///< layers that were ignored, geometries not read
};

/// Which layers hold what. A layer (or a DXF entity's "Layer" value) is a building layer when its
/// name contains one of `buildingLayers`, a street layer when it contains one of `streetLayers`
/// (case-insensitive); other layers are ignored. Polygon rings always count as building edges.
struct LineLayers {
    std::vector<std::string> buildingLayers = {"build", "geb", "house", "haus"};
    std::vector<std::string> streetLayers = {"street", "road", "stra", "highway", "verkehr"};
};

/// \throws InputError on unreadable input or inputs in different CRSs.
LineInput readLineInputs(std::span<const std::string> paths, const LineLayers& layers);

enum class RepairLayers : std::uint8_t {
    All,           ///< for people: the repaired layers and what was left for them to decide
    RepairedOnly,  ///< for importInputs(): only `buildings` and `streets`
};

/// Writes layers `buildings` (polygons), `streets` (lines, fields source, name, weight), `dangling`
/// (lines) and `ambiguous` (lines, points and polygons, fields kind and why) to a GeoPackage through
/// a temporary file renamed over `path`.
/// \throws std::runtime_error naming the path when GDAL fails; no partial file is left.
void writeRepairedGeoPackage(const std::filesystem::path& path, const std::string& crs,
                             const FootprintRepair& buildings, const StreetRepair& streets,
                             RepairLayers layers = RepairLayers::All);

}  // namespace cw::generalization
