#pragma once
/// \file
/// The one data model every importer fills: buildings, roads, water and CAD landmark models in the
/// local metric *city* frame (x east, y north, z up, metres, origin near the data's centre).
///
///     CityModel city = importInputs({"monaco.osm.pbf"}, {});
///     for (const Building& building : city.buildings) use(building.footprint, building.height_m);

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace cw::generalization {

/// A point in the city frame, metres.
using Point2 = glm::dvec2;

/// A simple closed ring; the closing vertex is not repeated. Outer rings run counter-clockwise,
/// holes clockwise (importers normalize this).
using Ring = std::vector<Point2>;

/// A polygon with holes in the city frame.
struct Polygon {
    Ring outer;
    std::vector<Ring> holes;
};

/// Where a building's height came from; measured values always win over derived ones. The
/// salience model (salience.h) trusts each as far as its heightConfidence() says.
enum class HeightSource : std::uint8_t {
    Measured,  ///< an explicit height (OSM `height`, a GIS attribute)
    Levels,    ///< `building:levels` x metres per level
    Rule,      ///< derived by the documented rule in assignMissingHeights()
    CadModel,  ///< the extent of a placed CAD model
    CityGml,   ///< a CityGML model's measuredHeight or the z extent of its geometry
};

/// "measured", "levels", "rule", "cad", "citygml": the report's names.
const char* toString(HeightSource source) noexcept;

/// One thing the data says about a building beyond its shape (an OSM tag, a GIS field, a CityGML
/// attribute such as `function`), kept for its salience: importers keep only the keys
/// ImportOptions::keptTags names, so a city of millions of buildings does not carry every tag.
struct Tag {
    std::string key;
    std::string value;
};

/// One planar wall or roof polygon of a building's own 3D model (CityGML LoD2 and up), so LOA 0
/// draws the building as it was measured rather than as a prism. xy is in the footprint's frame
/// (the city frame after import), height_m metres above the building's base (so the base can still
/// move onto a terrain); the ring runs counter-clockwise seen from outside, as CityGML orients it,
/// and its closing vertex is not repeated.
struct BuildingSurface {
    enum class Kind : std::uint8_t { Wall, Roof };
    Kind kind = Kind::Wall;
    Ring xy;
    std::vector<double> height_m;  ///< parallel to xy
};

/// A footprint-plus-height building (LOD1 prism), possibly standing for a detailed CAD model.
struct Building {
    std::string sourceId;        ///< e.g. "osm:w123", "citygml:BLDG_0003", "manifest.json#2"
    std::string name;            ///< the building's name where the data has one
    Polygon footprint;           ///< city frame
    double height_m = 0.0;       ///< above its base
    double baseZ_m = 0.0;        ///< terrain height of the base (0 without terrain)
    HeightSource heightSource = HeightSource::Rule;
    std::int32_t cadModel = -1;  ///< index into CityModel::cadModels, or -1
    std::vector<BuildingSurface> surfaces;  ///< its own walls and roofs (CityGML LoD2+), or empty: a prism
    std::vector<Tag> tags;       ///< what the data says about it (see Tag), in the data's order
    bool detailedModel = false;  ///< CityGML LoD3/4 geometry: modelled in detail, hence known
};

/// A road centre line with a weight class: larger is more important. OSM classes map to
/// 7 motorway, 6 trunk, 5 primary, 4 secondary, 3 tertiary, 2 residential/unclassified,
/// 1 service/living_street (see roadWeightForHighway()); GIS inputs give the weight directly.
struct Road {
    std::string sourceId;
    std::string name;
    std::vector<Point2> line;  ///< city frame, at least two distinct points
    int weight = 1;
};

/// A water area (lake, river bank, reservoir) as a land-use polygon.
struct WaterArea {
    std::string sourceId;
    Polygon area;
};

/// An open public space a building can front (OSM `place=square`, a pedestrian area): seen from
/// across it, a building on a square is seen by many (structural salience).
struct Square {
    std::string sourceId;
    Polygon area;
};

/// A detailed CAD model placed in the city: the renderer draws it, generalization sees its footprint.
struct CadModel {
    std::string path;                    ///< absolute path of the model file (glTF/GLB, OBJ, 3DS, DAE, X3D)
    glm::dvec3 position_m{0.0};          ///< city frame position of the model's origin
    glm::dvec3 rotation_deg{0.0};        ///< intrinsic rotations about x, then y, then z (see cadModelTransform)
    double scale = 1.0;                  ///< model units to metres
    std::string texture;                 ///< absolute path of the manifest's "texture" (for materials without one), or empty
    std::int32_t building = -1;          ///< index of the footprint building in CityModel::buildings
};

/// T_city_model of a placed CAD model: scale, rotate R = Rx * Ry * Rz (intrinsic x, then y, then z),
/// translate.
inline glm::dmat4 cadModelTransform(const CadModel& model) {
    glm::dmat4 T_city_model = glm::translate(glm::dmat4(1.0), model.position_m);
    T_city_model = glm::rotate(T_city_model, glm::radians(model.rotation_deg.x), glm::dvec3(1.0, 0.0, 0.0));
    T_city_model = glm::rotate(T_city_model, glm::radians(model.rotation_deg.y), glm::dvec3(0.0, 1.0, 0.0));
    T_city_model = glm::rotate(T_city_model, glm::radians(model.rotation_deg.z), glm::dvec3(0.0, 0.0, 1.0));
    return glm::scale(T_city_model, glm::dvec3(model.scale));
}

/// A feature that was skipped or repaired, with the reason; reported, never silent.
struct Warning {
    std::string source;   ///< file or input name
    std::string feature;  ///< feature id within it, or empty
    std::string reason;   ///< short, stable text: reports count warnings by it
};

/// The city frame's tie to the world: city = crs coordinates - origin.
struct GeoFrame {
    std::string crs = "EPSG:4326";  ///< any CRS string PROJ understands, projected and metric in practice
    Point2 origin{0.0, 0.0};        ///< in crs units
    double originZ_m = 0.0;         ///< elevation of city z = 0 in the data's vertical datum
};

/// What the ground under a terrain triangle is (the triangulation's constraints tell them apart),
/// so that the renderer can show streets and green areas on the terrain.
enum class GroundClass : std::uint8_t { Open = 0, Street = 1, Building = 2, Water = 3 };

/// The terrain: a triangulated height field in the city frame (z = terrain height above the
/// frame's originZ_m), empty without a DEM. Triangles run counter-clockwise seen from above.
struct TerrainMesh {
    std::vector<glm::dvec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<GroundClass> classes;  ///< one per triangle
    bool empty() const noexcept { return triangles.empty(); }
};

struct CityModel {
    GeoFrame frame;
    std::vector<Building> buildings;
    std::vector<Road> roads;
    std::vector<WaterArea> water;
    std::vector<Square> squares;
    std::vector<CadModel> cadModels;
    std::vector<Warning> warnings;
    TerrainMesh terrain;  ///< empty without --terrain
};

}  // namespace cw::generalization
