// LOA 0 with procedural facades (facades.h): meshes as bakeMeshes() makes them, then texture
// coordinates per face, party walls from the neighbours' footprint edges, and the door toward the
// nearest street.

#include <cw/generalization/facades.h>

#include "geometry/Box2.h"
#include "geometry/UniformGrid.h"
#include "geometry/distance.h"
#include "geometry/newellNormal.h"
#include "output/PolygonTriangulation.h"
#include "output/buildingPrism.h"
#include "output/StreetIndex.h"
#include "parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

namespace cw::generalization {
namespace {

constexpr double kDefaultWindowWidth_m = 2.5;
// |normal.z| below this is a wall; above, a roof (or the floor).
constexpr float kWallNormalZ = 0.1f;
constexpr unsigned kThreads = 2;
constexpr std::size_t kChunk = 64;
// Footprint edges are binned in cells of this size for the party wall query.
constexpr double kEdgeCell_m = 25.0;

struct FootprintEdge {
    Point2 a, b;
    std::uint32_t building = 0;
};

// Every building's footprint edges (outer rings and holes), binned once.
class EdgeIndex {
public:
    explicit EdgeIndex(const std::vector<Building>& buildings) {
        std::vector<geometry::Box2> boxes;
        geometry::Box2 extent;
        for (std::size_t i = 0; i < buildings.size(); ++i) {
            const auto addRing = [&](const Ring& ring) {
                for (std::size_t k = 0; k < ring.size(); ++k) {
                    const Point2 a = ring[k], b = ring[(k + 1) % ring.size()];
                    if (!(glm::length(b - a) > 0.0)) continue;
                    m_edges.push_back({a, b, static_cast<std::uint32_t>(i)});
                    boxes.push_back(geometry::Box2::around(a, b));
                    extent.add(boxes.back());
                }
            };
            addRing(buildings[i].footprint.outer);
            for (const Ring& hole : buildings[i].footprint.holes) addRing(hole);
        }
        m_grid = geometry::UniformGrid(geometry::GridCells::covering(extent, kEdgeCell_m), boxes);
    }

    /// Whether another building's edge runs along the wall a -> b (see FacadeRules).
    bool sharedWall(Point2 a, Point2 b, std::uint32_t building, const FacadeRules& rules,
                    std::vector<std::uint32_t>& scratch) const {
        const double width = glm::length(b - a);
        if (!(width > 0.0)) return false;
        const Point2 along = (b - a) / width;
        const double maxSine = std::sin(rules.partyWallAngle_deg * std::numbers::pi / 180.0);
        scratch.clear();
        m_grid.query(geometry::Box2::around(a, b).expanded(rules.partyWallDistance_m), scratch);
        double covered = 0.0;
        for (const std::uint32_t index : scratch) {
            const FootprintEdge& edge = m_edges[index];
            if (edge.building == building) continue;
            const Point2 direction = glm::normalize(edge.b - edge.a);
            if (std::abs(along.x * direction.y - along.y * direction.x) > maxSine) continue;
            if (geometry::distanceToSegment(edge.a, a, b) > rules.partyWallDistance_m &&
                geometry::distanceToSegment(edge.b, a, b) > rules.partyWallDistance_m) {
                continue;
            }
            const double t0 = glm::dot(edge.a - a, along), t1 = glm::dot(edge.b - a, along);
            covered += std::max(0.0, std::min(width, std::max(t0, t1)) - std::max(0.0, std::min(t0, t1)));
        }
        return covered >= rules.partyWallOverlap * width;
    }

private:
    std::vector<FootprintEdge> m_edges;
    geometry::UniformGrid m_grid;
};

// One wall of a mesh: a run of consecutive vertices with one horizontal normal.
struct WallRun {
    std::size_t first = 0, count = 0;
    glm::vec3 normal{0.0f};
    glm::dvec2 u{0.0};              // V x N: along the wall, to the right seen from outside
    double uMin = 0.0, uMax = 0.0;  // of the vertices along u
    Point2 from{0.0}, to{0.0};      // the wall's ends on the ground
    std::uint32_t columns = 0, firstColumn = 0;
    bool party = false;
};

// Roof and floor faces: V up the slope (north where flat), U = V x N.
void assignRoofCoordinates(TriangleMesh& mesh, std::size_t first, std::size_t count) {
    const glm::dvec3 normal(mesh.normals[first]);
    const glm::dvec3 ascent = glm::dvec3(0.0, 0.0, 1.0) - normal * normal.z;
    const glm::dvec3 v = glm::length(ascent) > 1e-3 ? glm::normalize(ascent) : glm::dvec3(0.0, 1.0, 0.0);
    const glm::dvec3 u = glm::cross(v, normal);
    for (std::size_t k = first; k < first + count; ++k) {
        const glm::dvec3 p(mesh.positions_m[k]);
        mesh.uvs_m[k] = glm::vec2(static_cast<float>(glm::dot(p, u)), static_cast<float>(glm::dot(p, v)));
        mesh.surfaces[k] = FacadeSurface::Roof;
    }
}

WallRun wallRun(const TriangleMesh& mesh, std::size_t first, std::size_t count) {
    WallRun wall;
    wall.first = first;
    wall.count = count;
    wall.normal = mesh.normals[first];
    wall.u = glm::normalize(glm::dvec2(-wall.normal.y, wall.normal.x));
    wall.uMin = std::numeric_limits<double>::max();
    wall.uMax = std::numeric_limits<double>::lowest();
    for (std::size_t k = first; k < first + count; ++k) {
        const Point2 p(mesh.positions_m[k].x, mesh.positions_m[k].y);
        const double along = glm::dot(p, wall.u);
        if (along < wall.uMin) wall.uMin = along, wall.from = p;
        if (along > wall.uMax) wall.uMax = along, wall.to = p;
    }
    return wall;
}

// The wall that gets the door: the one facing the nearest street best (within 60 degrees of
// facing it), else the widest with windows; -1 if no wall has a window column.
std::ptrdiff_t doorWall(const std::vector<WallRun>& walls, const Building& building, const StreetIndex& streets,
                        const FacadeRules& rules) {
    std::ptrdiff_t widest = -1;
    for (std::size_t w = 0; w < walls.size(); ++w) {
        if (walls[w].columns == 0) continue;
        if (widest < 0 || walls[w].uMax - walls[w].uMin > walls[widest].uMax - walls[widest].uMin) widest = static_cast<std::ptrdiff_t>(w);
    }
    if (widest < 0 || building.footprint.outer.empty()) return widest;
    Point2 centre(0.0);
    for (const Point2& p : building.footprint.outer) centre += p;
    centre /= static_cast<double>(building.footprint.outer.size());
    const auto near = streets.near(centre, rules.streetDistance_m);
    if (near.empty()) return widest;
    const StreetSegment& street = *near.front().segment;
    std::ptrdiff_t best = -1;
    double bestScore = 0.5;  // cos 60 degrees
    for (std::size_t w = 0; w < walls.size(); ++w) {
        if (walls[w].columns == 0) continue;
        const Point2 middle = 0.5 * (walls[w].from + walls[w].to);
        const Point2 toStreet = geometry::closestPointOnSegment(middle, street.a, street.b) - middle;
        if (!(glm::length(toStreet) > 1e-6)) continue;
        const double score = glm::dot(glm::normalize(toStreet), Point2(walls[w].normal.x, walls[w].normal.y));
        if (score > bestScore) bestScore = score, best = static_cast<std::ptrdiff_t>(w);
    }
    return best >= 0 ? best : widest;
}

struct BuildingContext {
    const EdgeIndex& edges;
    const StreetIndex& streets;
    const FacadeRules& rules;
};

// Texture coordinates, window columns and surfaces of one building's mesh; returns its layout.
FacadeLayout dress(TriangleMesh& mesh, const Building& building, std::uint32_t index, double wallTop_m,
                   double windowWidth_m, const BuildingContext& context, std::vector<std::uint32_t>& scratch) {
    const FacadeRules& rules = context.rules;
    const std::size_t n = mesh.positions_m.size();
    mesh.uvs_m.assign(n, glm::vec2(0.0f));
    mesh.windowU.assign(n, 0.0f);
    mesh.surfaces.assign(n, FacadeSurface::Wall);
    std::vector<WallRun> walls;
    for (std::size_t first = 0; first < n;) {
        std::size_t end = first + 1;
        while (end < n && mesh.normals[end] == mesh.normals[first]) ++end;
        if (std::abs(mesh.normals[first].z) > kWallNormalZ) assignRoofCoordinates(mesh, first, end - first);
        else walls.push_back(wallRun(mesh, first, end - first));
        first = end;
    }

    FacadeLayout layout;
    layout.wallTop_m = static_cast<float>(wallTop_m);
    layout.groundFloor_m = static_cast<float>(std::min(rules.groundFloor_m, wallTop_m));
    layout.floorHeight_m = static_cast<float>(rules.floorHeight_m);
    double perimeter_m = 0.0;
    std::uint32_t columns = 0;
    for (WallRun& wall : walls) {
        const double width_m = wall.uMax - wall.uMin;
        wall.party = context.edges.sharedWall(wall.from, wall.to, index, rules, scratch);
        wall.columns = wall.party ? 0u : static_cast<std::uint32_t>(std::lround(width_m / windowWidth_m));
        wall.firstColumn = columns;
        for (std::size_t k = wall.first; k < wall.first + wall.count; ++k) {
            const glm::vec3& p = mesh.positions_m[k];
            const double along = glm::dot(Point2(p.x, p.y), wall.u) - wall.uMin;
            mesh.uvs_m[k] = glm::vec2(static_cast<float>(perimeter_m + along), static_cast<float>(p.z - building.baseZ_m));
            mesh.windowU[k] = width_m > 0.0 ? static_cast<float>(columns + along / width_m * wall.columns) : 0.0f;
            mesh.surfaces[k] = wall.columns > 0 ? FacadeSurface::Wall : FacadeSurface::PartyWall;
        }
        perimeter_m += width_m;
        columns += wall.columns;
        ++layout.walls;
        if (wall.party) ++layout.partyWalls;
    }
    layout.windowColumns = columns;
    if (layout.groundFloor_m >= rules.minDoorHeight_m) {
        const std::ptrdiff_t door = doorWall(walls, building, context.streets, rules);
        if (door >= 0) layout.doorColumn = walls[door].firstColumn + walls[door].columns / 2;
    }
    return layout;
}

// One planar polygon of a building's own model, triangulated in its plane, flat shaded with its
// Newell normal (outward for CityGML's counter-clockwise rings). Degenerate polygons add nothing.
void appendSurface(TriangleMesh& mesh, const BuildingSurface& surface, double baseZ_m) {
    const std::size_t n = std::min(surface.xy.size(), surface.height_m.size());
    if (n < 3) return;
    std::vector<glm::dvec3> ring(n);
    for (std::size_t i = 0; i < n; ++i) ring[i] = {surface.xy[i].x, surface.xy[i].y, baseZ_m + surface.height_m[i]};
    glm::dvec3 normal = geometry::newellNormal(std::span<const glm::dvec3>(ring));
    if (!(glm::length(normal) > 1e-9) || !std::isfinite(normal.x + normal.y + normal.z)) return;
    normal = glm::normalize(normal);
    // A right-handed basis of the plane, so counter-clockwise about the normal is counter-clockwise in 2D.
    const glm::dvec3 helper = std::abs(normal.z) < 0.9 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(1.0, 0.0, 0.0);
    const glm::dvec3 e1 = glm::normalize(glm::cross(helper, normal)), e2 = glm::cross(normal, e1);
    const glm::dvec3 origin = ring[0];
    Polygon polygon;
    for (const glm::dvec3& p : ring) polygon.outer.emplace_back(glm::dot(p - origin, e1), glm::dot(p - origin, e2));
    const Triangulation triangulation = triangulateDomain(polygon, false);
    const auto first = static_cast<std::uint32_t>(mesh.positions_m.size());
    for (const Point2& point : triangulation.points) {
        mesh.positions_m.emplace_back(origin + point.x * e1 + point.y * e2);
        mesh.normals.emplace_back(normal);
    }
    for (const auto& triangle : triangulation.triangles) {
        for (const std::uint32_t corner : triangle) mesh.indices.push_back(first + corner);
    }
}

// A building with its own walls and roofs (CityGML LoD2): their mesh, and the eaves: the highest
// of the roof polygons' lowest corners. The lowest corner of all would be a courtyard annex's and
// leave the main walls without upper windows; dormers and towers reach higher only on their own walls.
TriangleMesh surfacesMesh(const Building& building, double& wallTop_m) {
    TriangleMesh mesh;
    double eaves_m = -std::numeric_limits<double>::infinity();
    for (const BuildingSurface& surface : building.surfaces) {
        appendSurface(mesh, surface, building.baseZ_m);
        if (surface.kind != BuildingSurface::Kind::Roof || surface.height_m.empty()) continue;
        eaves_m = std::max(eaves_m, *std::min_element(surface.height_m.begin(), surface.height_m.end()));
    }
    wallTop_m = std::isfinite(eaves_m) && eaves_m > 0.0 ? eaves_m : building.height_m;
    return mesh;
}

// The mesh of building i: its own surfaces where it has them, else its prism (as bakeMeshes() draws
// a landmark).
TriangleMesh buildingMesh(const Building& building, const Roof& roof, double& wallTop_m) {
    if (!building.surfaces.empty()) {
        TriangleMesh own = surfacesMesh(building, wallTop_m);
        if (!own.indices.empty()) return own;
    }
    return buildingPrism(building, roof, wallTop_m);
}

}  // namespace

CityAsItIs bakeCityAsItIs(const CityModel& city, const RoofRules& roofRules, std::span<const double> windowWidth_m,
                          const FacadeRules& rules) {
    const std::vector<Roof> roofs = chooseRoofs(city, roofRules);
    const EdgeIndex edges(city.buildings);
    const StreetIndex streets(city.roads);
    const BuildingContext context{edges, streets, rules};
    const std::size_t count = city.buildings.size();

    std::vector<TriangleMesh> meshes(count);
    std::vector<FacadeLayout> facades(count);
    const unsigned threads = count > 4 * kChunk ? kThreads : 1u;
    parallelFor((count + kChunk - 1) / kChunk, threads, [&](std::size_t chunk, unsigned) {
        std::vector<std::uint32_t> scratch;
        for (std::size_t i = chunk * kChunk; i < std::min(count, (chunk + 1) * kChunk); ++i) {
            const Building& building = city.buildings[i];
            double wallTop_m = 0.0;
            meshes[i] = buildingMesh(building, roofs[i], wallTop_m);
            if (meshes[i].indices.empty()) continue;
            const double width = i < windowWidth_m.size() && windowWidth_m[i] > 0.0 ? windowWidth_m[i]
                                                                                    : kDefaultWindowWidth_m;
            facades[i] = dress(meshes[i], building, static_cast<std::uint32_t>(i), wallTop_m, width, context, scratch);
        }
    });

    CityAsItIs result;
    result.facades = std::move(facades);
    for (std::size_t i = 0; i < count; ++i) {
        if (meshes[i].indices.empty()) continue;
        result.facades[i].mesh = static_cast<std::int32_t>(result.meshes.size());
        FeatureMesh& feature = result.meshes.emplace_back();
        feature.id = static_cast<FeatureId>(i);
        feature.kind = FeatureKind::Building;
        feature.loaMask = loaBit(0);
        feature.cadModel = city.buildings[i].cadModel;
        feature.mesh = std::move(meshes[i]);
    }
    return result;
}

void dressLandmarks(std::vector<FeatureMesh>& meshes, const CityAsItIs& cityAsItIs) {
    for (FeatureMesh& feature : meshes) {
        if (feature.kind != FeatureKind::Landmark || feature.id >= cityAsItIs.facades.size()) continue;
        const std::int32_t mesh = cityAsItIs.facades[feature.id].mesh;
        if (mesh >= 0) feature.mesh = cityAsItIs.meshes[static_cast<std::size_t>(mesh)].mesh;
    }
}

}  // namespace cw::generalization
