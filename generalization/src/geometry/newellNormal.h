#pragma once
// Newell's normal of a planar polygon in 3D (roof faces, a building's own wall and roof surfaces):
// robust for any polygon, whichever corners are nearly collinear; its length is twice the area.

#include <cstddef>
#include <span>

#include <glm/vec3.hpp>

namespace cw::generalization::geometry {

/// Unnormalized; it points to the side the ring runs counter-clockwise about.
template <typename Vec3>
glm::dvec3 newellNormal(std::span<const Vec3> ring) {
    glm::dvec3 normal(0.0);
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec3 a(ring[i]), b(ring[(i + 1) % ring.size()]);
        normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    return normal;
}

}  // namespace cw::generalization::geometry
