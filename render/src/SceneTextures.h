#pragma once
/// \file
/// A scene's materials on the GPU (seed 001 §5): two mipmapped texture arrays (albedo in sRGB, and
/// the detail of the normal and ORM maps combined, one layer per pair the materials use), and the
/// material and facade tables as storage buffers the G-buffer shader indexes per pixel. So
/// hundreds of materials cost two textures and no draw call of their own.

#include <cstdint>

#include <cw/scene/SceneFile.h>

#include "gl/GlObjects.h"

namespace cw::render::detail {

class SceneTextures {
public:
    /// Uploads the scene's layers and tables (a scene without any gets one blank layer and one
    /// empty entry each, so the shaders' bindings always hold something valid).
    static SceneTextures create(const scene::SceneFile& scene);

    /// Binds the tables (storage buffers 2 and 3) and the arrays (texture units 8 and 9), as
    /// facades.glsl declares them.
    void bind() const noexcept;

    std::uint32_t materials() const noexcept { return m_materialCount; }
    /// Layers of the scene's three map kinds, as the file holds them.
    std::uint32_t layers() const noexcept { return m_layers; }
    /// GPU memory of the arrays with their mipmaps, bytes.
    std::uint64_t bytes() const noexcept { return m_bytes; }

private:
    SceneTextures() = default;

    gl::Texture m_albedo;
    gl::Texture m_detail;
    gl::Buffer m_materialTable;
    gl::Buffer m_facadeTable;
    std::uint32_t m_materialCount = 0;
    std::uint32_t m_layers = 0;
    std::uint64_t m_bytes = 0;
};

}  // namespace cw::render::detail
