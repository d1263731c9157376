#pragma once
/// \file
/// The library as texture array layers (seed 001 §5: 400 materials combined down to 80 textures): every
/// distinct map once, so materials that share maps (tinted variants) share layers.
///
///     const BakedTextures baked = bakeTextures(library, 512);
///     upload(baked.albedo, baked.layerSize, baked.albedoLayers());
///     const std::int32_t layer = baked.materials[materialIndex].albedo;

#include <cstddef>
#include <cstdint>
#include <vector>

#include <cw/materials/MaterialLibrary.h>

namespace cw::materials {

/// Three texture arrays (albedo, normal, ORM) and where each material's maps are in them.
struct BakedTextures {
    /// Every layer is layerSize x layerSize RGBA8.
    std::uint32_t layerSize = 0;
    /// Layer after layer, rows top to bottom, level 0 only (the renderer builds the mipmaps).
    std::vector<std::uint8_t> albedo, normal, orm;

    std::uint32_t albedoLayers() const noexcept;
    std::uint32_t normalLayers() const noexcept;
    std::uint32_t ormLayers() const noexcept;

    /// Layer indices of one material; -1: none (flat normal / default ORM; albedo is always >= 0).
    struct Layers {
        std::int32_t albedo = -1, normal = -1, orm = -1;
    };
    /// Parallel to MaterialLibrary::materials.
    std::vector<Layers> materials;
};

/// Loads every distinct map once (loadMap; a Material::albedoImage is taken as it is, one layer per
/// distinct image) and resizes it to `layerSize`, on two threads (the calling one
/// and one std::jthread). \throws cw::Error when `layerSize` is not a power of two in 16..2048, or naming
/// the map that cannot be read.
BakedTextures bakeTextures(const MaterialLibrary& library, std::uint32_t layerSize = 512);

/// A library of at least `count` materials for benchmarks: `base`'s materials (same indices) followed by
/// tinted variants of them, named "<name>~<k>" with tints spread deterministically; each style weight is
/// spread evenly over the material and its variants. Returns `base` unchanged when it already has `count`.
MaterialLibrary withTintedVariants(const MaterialLibrary& base, std::size_t count);

}  // namespace cw::materials
