#include "SceneTextures.h"

#include "GpuMaterials.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

namespace cw::render::detail {
namespace {

constexpr GLuint kMaterialTableBinding = 2;
constexpr GLuint kFacadeTableBinding = 3;
constexpr GLuint kAlbedoUnit = 8;
constexpr GLuint kDetailUnit = 9;
// Anisotropic filtering keeps facades seen at a grazing angle from a street sharp; 8 is where the
// gain flattens out.
constexpr float kWantedAnisotropy = 8.0f;

// How the arrays are filtered. On a GPU: trilinear and anisotropic. Mesa's software rasterizers
// filter anisotropically from the implicit derivatives even where the shader gives textureGrad()
// its own (measured on llvmpipe 15: every window column edge, where fract() restarts the tile, and
// every triangle edge of a facade showed a line of the whole tile's average), and there every
// texel fetched is CPU time: they get one mip level per sample (bilinear), which halves the
// fetches of the textured G-buffer for a difference seen only as a mip seam in the distance.
struct Filtering {
    GLenum minFilter = GL_LINEAR_MIPMAP_LINEAR;
    float anisotropy = 1.0f;
};

Filtering filteringForThisDriver() {
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string_view name = renderer ? renderer : "";
    if (name.find("llvmpipe") != std::string_view::npos || name.find("softpipe") != std::string_view::npos) {
        return {GL_LINEAR_MIPMAP_NEAREST, 1.0f};
    }
    Filtering filtering;
    if (epoxy_gl_version() < 46 && !epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic") &&
        !epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic")) {
        return filtering;
    }
    GLfloat supported = 1.0f;
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &supported);
    filtering.anisotropy = std::clamp(supported, 1.0f, kWantedAnisotropy);
    return filtering;
}

// One array of `layers` square RGBA8 layers with a full mip chain, repeating. Layers beyond the
// texels given (a scene without textures) are a blank white.
gl::Texture layerArray(GLenum internalFormat, std::uint32_t size, std::uint32_t layers,
                       std::span<const std::uint8_t> texels, const Filtering& filtering, std::uint64_t& bytes) {
    const std::uint32_t levels = static_cast<std::uint32_t>(std::bit_width(size));
    gl::Texture texture = gl::createTexture(GL_TEXTURE_2D_ARRAY);
    glTextureStorage3D(texture.id(), static_cast<GLsizei>(levels), internalFormat, static_cast<GLsizei>(size),
                       static_cast<GLsizei>(size), static_cast<GLsizei>(layers));
    if (!texels.empty()) {
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTextureSubImage3D(texture.id(), 0, 0, 0, 0, static_cast<GLsizei>(size), static_cast<GLsizei>(size),
                            static_cast<GLsizei>(layers), GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
    } else {
        const std::vector<std::uint8_t> white(std::size_t{size} * size * 4u * layers, 255u);
        glTextureSubImage3D(texture.id(), 0, 0, 0, 0, static_cast<GLsizei>(size), static_cast<GLsizei>(size),
                            static_cast<GLsizei>(layers), GL_RGBA, GL_UNSIGNED_BYTE, white.data());
    }
    glGenerateTextureMipmap(texture.id());
    glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, static_cast<GLint>(filtering.minFilter));
    glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, GL_REPEAT);
    if (filtering.anisotropy > 1.0f) glTextureParameterf(texture.id(), GL_TEXTURE_MAX_ANISOTROPY, filtering.anisotropy);
    bytes += std::uint64_t{size} * size * 4u * layers * 4u / 3u;  // with the mip chain
    return texture;
}

template <typename T>
gl::Buffer tableBuffer(std::span<const T> entries) {
    if (entries.empty()) {
        const T none{};
        return gl::createBuffer(sizeof none, &none, 0);
    }
    return gl::createBuffer(static_cast<GLsizeiptr>(entries.size_bytes()), entries.data(), 0);
}

}  // namespace

SceneTextures SceneTextures::create(const scene::SceneFile& scene) {
    SceneTextures textures;
    const scene::SceneTextureInfo info = scene.textures();
    const Filtering filtering = filteringForThisDriver();
    const bool any = info.layerSize > 0;
    const std::uint32_t size = any ? info.layerSize : 1u;
    const auto layersOr1 = [](std::uint32_t layers) { return std::max(layers, 1u); };
    textures.m_albedo = layerArray(GL_SRGB8_ALPHA8, size, layersOr1(info.albedoLayers),
                                   info.albedoLayers > 0 ? scene.albedoTexels() : std::span<const std::uint8_t>{},
                                   filtering, textures.m_bytes);
    const GpuMaterials materials = gpuMaterials(scene);
    textures.m_detail =
        layerArray(GL_RGBA8, size, layersOr1(materials.detailLayers), materials.detailTexels, filtering, textures.m_bytes);
    if (!any) textures.m_bytes = 0;
    textures.m_layers = info.albedoLayers + info.normalLayers + info.ormLayers;
    textures.m_materialCount = static_cast<std::uint32_t>(materials.materials.size());
    textures.m_materialTable = tableBuffer(std::span<const GpuMaterial>(materials.materials));
    textures.m_facadeTable = tableBuffer(scene.facades());
    return textures;
}

void SceneTextures::bind() const noexcept {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kMaterialTableBinding, m_materialTable.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kFacadeTableBinding, m_facadeTable.id());
    glBindTextureUnit(kAlbedoUnit, m_albedo.id());
    glBindTextureUnit(kDetailUnit, m_detail.id());
}

}  // namespace cw::render::detail
