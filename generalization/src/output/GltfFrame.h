#pragma once
// The city frame in glTF: z-up to y-up, (x, y, z) -> (x, z, -y), a rotation, so windings stay
// counter-clockwise. Shared by every glTF writer.

#include <array>

#include <glm/vec3.hpp>

namespace cw::generalization {

inline std::array<float, 3> toGltf(const glm::vec3& v) { return {v.x, v.z, -v.y}; }

}  // namespace cw::generalization
