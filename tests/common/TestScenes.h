#pragma once
// Small scenes built in code for renderer tests: axis-aligned boxes (closed prisms without a floor,
// as the baker writes them) with their draw ranges.

#include <array>
#include <cstdint>

#include <cw/scene/SceneFile.h>

namespace cw::test {

/// Appends a box [min, max] (city metres) as one mesh of `kind` shown in the LOAs of `loaMask`,
/// every vertex carrying `flags` (kVertexLandmark, kVertexDynamicLandmark) and `featureId`.
inline void addBox(scene::SceneData& data, std::uint32_t featureId, scene::SceneKind kind, std::uint32_t loaMask,
                   const std::array<float, 3>& min, const std::array<float, 3>& max, std::uint32_t flags = 0) {
    const auto firstIndex = static_cast<std::uint32_t>(data.indices.size());
    const auto quad = [&](std::array<std::array<float, 3>, 4> corners, std::array<float, 3> normal) {
        const auto base = static_cast<std::uint32_t>(data.vertices.size());
        for (const auto& corner : corners)
            data.vertices.push_back({{corner[0], corner[1], corner[2]},
                                     scene::packNormalAndFlags(normal[0], normal[1], normal[2], flags), featureId, {0.0f, 0.0f}, 0.0f, 0u});
        for (const std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) data.indices.push_back(base + i);
    };
    const float x0 = min[0], y0 = min[1], z0 = min[2], x1 = max[0], y1 = max[1], z1 = max[2];
    quad({{{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}}}, {0, 0, 1});   // roof
    quad({{{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}}}, {0, -1, 0});  // south
    quad({{{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}}}, {1, 0, 0});   // east
    quad({{{x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}}}, {0, 1, 0});   // north
    quad({{{x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}}}, {-1, 0, 0});  // west
    data.meshes.push_back({featureId, kind, loaMask, firstIndex, static_cast<std::uint32_t>(data.indices.size()) - firstIndex,
                           -1, {x0, y0, z0}, {x1, y1, z1}, scene::SceneGroundClass::Open});
}

/// The SceneFile of `data`. \throws cw::Error when it does not validate.
inline scene::SceneFile sceneFileOf(const scene::SceneData& data) {
    return scene::SceneFile::fromBytes(scene::encodeScene(data), "test scene");
}

}  // namespace cw::test
