#pragma once
/// \file
/// Loading one material map (a Material's albedo, normal or orm) at a given square size.
///
///     const cw::materials::Image albedo = cw::materials::loadMap(material.albedo, 512);

#include <cstdint>
#include <span>
#include <string>

#include <cw/materials/Image.h>

namespace cw::materials {

/// One map at `size` x `size` pixels (size >= 1): a file read with OpenImageIO (any channel count
/// expanded to RGBA: grey -> RGB, missing alpha -> 255) and resized, or a "builtin:" pattern generated at
/// that size (deterministic, tileable: opposite edges match so repeats show no seam). For built-in
/// patterns "builtin:brick" is the albedo, "builtin:brick_n" the normal map, "builtin:brick_orm" the ORM.
/// Thread-safe. \throws cw::Error naming the file (or the "builtin:" name) when it cannot be read.
Image loadMap(const std::string& map, std::uint32_t size);

/// An image file at its own size, expanded to RGBA as loadMap() does. Thread-safe.
/// \throws cw::Error naming `path` when it cannot be read.
Image readImage(const std::string& path);

/// An encoded image file held in memory (PNG, JPEG, TGA, ...: what OpenImageIO reads; `formatHint`
/// is its extension, e.g. "png", or empty) at its own size, expanded to RGBA. Thread-safe.
/// \throws cw::Error naming `name` when it cannot be decoded.
Image decodeImage(std::span<const std::uint8_t> encoded, const std::string& formatHint, const std::string& name);

/// `image` resized to `size` x `size` (size >= 1; a copy when it already is). \throws cw::Error
/// naming `name` for an image without pixels.
Image resizeImage(const Image& image, std::uint32_t size, const std::string& name);

}  // namespace cw::materials
