#include <cw/photomodel/Mesh.h>

#include <cmath>
#include <numbers>

#include <cw/photomodel/Geometry.h>

namespace cw::photomodel {
namespace {

glm::dvec3 vec(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }

/// A planar convex polygon (counter-clockwise from outside) as a fan with its own normal.
void addPolygon(ModelMesh& mesh, const std::vector<glm::dvec3>& corners) {
    glm::dvec3 normal(0.0);  // Newell: robust for any planar polygon
    for (std::size_t i = 0; i < corners.size(); ++i) normal += glm::cross(corners[i], corners[(i + 1) % corners.size()]);
    const auto first = static_cast<std::uint32_t>(mesh.positions_m.size());
    for (const glm::dvec3& c : corners) {
        mesh.positions_m.emplace_back(c);
        mesh.normals.emplace_back(glm::normalize(normal));
    }
    for (std::uint32_t i = 1; i + 1 < corners.size(); ++i) mesh.indices.insert(mesh.indices.end(), {first, first + i, first + i + 1});
}

void addRound(ModelMesh& mesh, const RoundBlock<double>& round, int segments) {
    const glm::dvec3 bottom = vec(round.bottom_m), top = vec(round.top_m);
    const double height = top.z - bottom.z;
    const auto ring = [&](double angle, double radius, double z) {
        return glm::dvec3(bottom.x + radius * std::cos(angle), bottom.y + radius * std::sin(angle), z);
    };
    std::vector<glm::dvec3> base, cap;
    for (int i = 0; i < segments; ++i) {
        const double a = 2.0 * std::numbers::pi * i / segments;
        base.push_back(ring(-a, round.radiusBottom_m, bottom.z));  // clockwise from above: faces down
        cap.push_back(ring(a, round.radiusTop_m, top.z));
    }
    addPolygon(mesh, base);
    if (round.radiusTop_m > 0.0) addPolygon(mesh, cap);
    // The side: smooth normals, tilted up by the cone's slope (radius shrinking over the height).
    const double slope = (round.radiusBottom_m - round.radiusTop_m) / height;
    for (int i = 0; i < segments; ++i) {
        const double a0 = 2.0 * std::numbers::pi * i / segments, a1 = 2.0 * std::numbers::pi * (i + 1) / segments;
        const auto first = static_cast<std::uint32_t>(mesh.positions_m.size());
        for (const double a : {a0, a1}) {
            const glm::vec3 normal(glm::normalize(glm::dvec3(std::cos(a), std::sin(a), slope)));
            mesh.positions_m.emplace_back(ring(a, round.radiusBottom_m, bottom.z));
            mesh.normals.push_back(normal);
            mesh.positions_m.emplace_back(ring(a, round.radiusTop_m, top.z));
            mesh.normals.push_back(normal);
        }
        // first: a0 bottom, +1: a0 top, +2: a1 bottom, +3: a1 top
        mesh.indices.insert(mesh.indices.end(), {first, first + 2, first + 3});
        if (round.radiusTop_m > 0.0) mesh.indices.insert(mesh.indices.end(), {first, first + 3, first + 1});
    }
}

}  // namespace

std::vector<ModelMesh> meshModel(const Project& project, const std::vector<double>& params, int roundSegments) {
    const std::vector<int> offsets = parameterOffsets(project);
    const std::vector<BlockFrame<double>> frames = blockFrames(project, offsets, params.data());
    std::vector<ModelMesh> meshes;
    for (std::size_t b = 0; b < project.blocks.size(); ++b) {
        ModelMesh mesh;
        const int block = static_cast<int>(b);
        if (vertexCount(project.blocks[b].type) == 0) {
            addRound(mesh, roundBlock(project, offsets, frames, params.data(), block), roundSegments);
        } else {
            for (const Face& face : primitiveFaces(project.blocks[b].type)) {
                std::vector<glm::dvec3> corners;
                for (int v : face) corners.push_back(vec(worldVertex(project, offsets, frames, params.data(), block, v)));
                addPolygon(mesh, corners);
            }
        }
        meshes.push_back(std::move(mesh));
    }
    return meshes;
}

}  // namespace cw::photomodel
