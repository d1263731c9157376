// checkClosedMesh(): CGAL Polygon Mesh Processing's verdict on a closed mesh. Its own translation
// unit because the PMP headers are the slowest to compile in the module.

#include <cw/generalization/terrain.h>

#include <exception>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

namespace cw::generalization {

MeshChecks checkClosedMesh(const ClosedMesh& mesh) {
    using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Point = Kernel::Point_3;
    namespace PMP = CGAL::Polygon_mesh_processing;
    MeshChecks checks;
    std::vector<Point> points;
    points.reserve(mesh.vertices.size());
    for (const glm::dvec3& v : mesh.vertices) points.emplace_back(v.x, v.y, v.z);
    std::vector<std::vector<std::size_t>> polygons;
    polygons.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) polygons.push_back({t[0], t[1], t[2]});
    // The soup must already be a valid, consistently oriented halfedge mesh: nothing is repaired here.
    if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) return checks;
    CGAL::Surface_mesh<Point> surface;
    PMP::polygon_soup_to_polygon_mesh(points, polygons, surface);
    // The checks are about the surface the triangles make: a point no triangle uses (none from
    // buildWatertightMesh, but a mesh read from elsewhere may carry one) is no part of it, and
    // CGAL's is_valid_polygon_mesh, a precondition of is_outward_oriented, refuses it.
    for (const auto vertex : surface.vertices()) {
        if (surface.is_isolated(vertex)) surface.remove_vertex(vertex);
    }
    surface.collect_garbage();
    checks.polygonMesh = surface.is_valid(false) && CGAL::is_valid_polygon_mesh(surface);
    checks.closed = CGAL::is_closed(surface);
    try {
        checks.selfIntersecting = PMP::does_self_intersect(surface);
    } catch (const std::exception&) {
        checks.selfIntersecting = true;
    }
    if (checks.closed) {
        checks.outwardOriented = PMP::is_outward_oriented(surface);
        checks.volume_m3 = PMP::volume(surface);
    }
    return checks;
}

}  // namespace cw::generalization
