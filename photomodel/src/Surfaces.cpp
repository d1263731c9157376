#include "Surfaces.h"

#include <cmath>
#include <numbers>

namespace cw::photomodel::detail {
namespace {

glm::dvec3 vec(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }

PlanarSurface planar(std::vector<glm::dvec3> corners) {
    glm::dvec3 normal(0.0);  // Newell: robust for any planar polygon
    for (std::size_t i = 0; i < corners.size(); ++i) normal += glm::cross(corners[i], corners[(i + 1) % corners.size()]);
    return {std::move(corners), glm::normalize(normal)};
}

}  // namespace

glm::dvec3 RoundSide::point(double angle_rad, double t) const {
    const double radius = round.radiusBottom_m + (round.radiusTop_m - round.radiusBottom_m) * t;
    return {round.bottom_m[0] + radius * std::cos(angle_rad), round.bottom_m[1] + radius * std::sin(angle_rad),
            round.bottom_m[2] + t * height_m()};
}

glm::dvec3 RoundSide::normal(double angle_rad) const {
    const double slope = (round.radiusBottom_m - round.radiusTop_m) / height_m();
    return glm::normalize(glm::dvec3(std::cos(angle_rad), std::sin(angle_rad), slope));
}

std::vector<BlockSurfaces> modelSurfaces(const Project& project, const std::vector<double>& params, int roundSegments) {
    const std::vector<int> offsets = parameterOffsets(project);
    const std::vector<BlockFrame<double>> frames = blockFrames(project, offsets, params.data());
    std::vector<BlockSurfaces> blocks;
    for (std::size_t b = 0; b < project.blocks.size(); ++b) {
        BlockSurfaces surfaces;
        const int block = static_cast<int>(b);
        if (vertexCount(project.blocks[b].type) == 0) {
            const RoundSide side{roundBlock(project, offsets, frames, params.data(), block), roundSegments};
            std::vector<glm::dvec3> base, cap;
            for (int i = 0; i < roundSegments; ++i) {
                const double a = 2.0 * std::numbers::pi * i / roundSegments;
                base.push_back(side.point(-a, 0.0));  // clockwise from above: faces down
                cap.push_back(side.point(a, 1.0));
            }
            surfaces.planar.push_back(planar(std::move(base)));
            surfaces.planar.back().onParent = project.blocks[b].parent >= 0;
            if (side.round.radiusTop_m > 0.0) surfaces.planar.push_back(planar(std::move(cap)));
            surfaces.side = side;
        } else {
            for (const Face& face : primitiveFaces(project.blocks[b].type)) {
                std::vector<glm::dvec3> corners;
                for (int v : face) corners.push_back(vec(worldVertex(project, offsets, frames, params.data(), block, v)));
                surfaces.planar.push_back(planar(std::move(corners)));
            }
            // Every polyhedron's first face is its base (Geometry.cpp).
            surfaces.planar.front().onParent = project.blocks[b].parent >= 0;
        }
        blocks.push_back(std::move(surfaces));
    }
    return blocks;
}

void appendPlanar(ModelMesh& mesh, const PlanarSurface& surface, const std::function<glm::vec2(const glm::dvec3&)>& uv) {
    const auto first = static_cast<std::uint32_t>(mesh.positions_m.size());
    for (const glm::dvec3& c : surface.corners_m) {
        mesh.positions_m.emplace_back(c);
        mesh.normals.emplace_back(surface.normal);
        if (uv) mesh.uvs.push_back(uv(c));
    }
    for (std::uint32_t i = 1; i + 1 < surface.corners_m.size(); ++i)
        mesh.indices.insert(mesh.indices.end(), {first, first + i, first + i + 1});
}

void appendRoundSide(ModelMesh& mesh, const RoundSide& side, const std::function<glm::vec2(double, double)>& uv) {
    const bool apex = side.round.radiusTop_m <= 0.0;
    for (int i = 0; i < side.segments; ++i) {
        const double a0 = 2.0 * std::numbers::pi * i / side.segments, a1 = 2.0 * std::numbers::pi * (i + 1) / side.segments;
        const auto first = static_cast<std::uint32_t>(mesh.positions_m.size());
        for (const double a : {a0, a1}) {
            const glm::vec3 normal(side.normal(a));
            for (const double t : {0.0, 1.0}) {
                mesh.positions_m.emplace_back(side.point(a, t));
                mesh.normals.push_back(normal);
                if (uv) mesh.uvs.push_back(uv(a, t));
            }
        }
        // first: a0 bottom, +1: a0 top, +2: a1 bottom, +3: a1 top
        mesh.indices.insert(mesh.indices.end(), {first, first + 2, first + 3});
        if (!apex) mesh.indices.insert(mesh.indices.end(), {first, first + 3, first + 1});
    }
}

}  // namespace cw::photomodel::detail
