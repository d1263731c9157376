#pragma once
/// \file
/// The scene's materials as the G-buffer shader reads them (facades.glsl GpuMaterial): the scene's
/// table entry, its normal and ORM maps combined into one detail layer, and the mean colour of a
/// window or door tile for the far field. Built once per upload, on the CPU.

#include <cstdint>
#include <vector>

#include <cw/scene/SceneFile.h>

namespace cw::render::detail {

/// One material, std430 as facades.glsl declares it.
struct GpuMaterial {
    std::int32_t albedoLayer = 0;
    std::int32_t detailLayer = -1;  ///< normal x, y, roughness, occlusion; -1: neither map
    std::int32_t unused = 0;
    std::uint32_t category = 0;
    float size_m[2] = {1.0f, 1.0f};
    float meanRoughnessMetalness[2] = {0.8f, 0.0f};
    float tint[4] = {1.0f, 1.0f, 1.0f, 1.0f};  ///< a: the ORM map's mean occlusion
    float openingBox[4] = {0.0f, 0.0f, 1.0f, 1.0f};
    /// The tile inside its opening box as a pixel covering all of it sees it: linear, tinted RGB
    /// (alpha-weighted), and in A the mean alpha there.
    float openingMean[4] = {0.0f, 0.0f, 0.0f, 0.0f};
};
static_assert(sizeof(GpuMaterial) == 80);

struct GpuMaterials {
    std::vector<GpuMaterial> materials;
    /// The detail array: square RGBA8 layers of the scene's layer size.
    std::vector<std::uint8_t> detailTexels;
    std::uint32_t detailLayers = 0;
};

/// The table and the detail layers of `scene` (validated on open: every layer index is in range).
GpuMaterials gpuMaterials(const scene::SceneFile& scene);

}  // namespace cw::render::detail
