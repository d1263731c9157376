#pragma once
/// \file
/// The sRGB transfer curve (IEC 61966-2-1), both ways, for code that converts texels on the CPU:
/// facade composites for the exports, the renderer's mean colours of window tiles. Through tables
/// of 4096 steps (error below one 8-bit step): std::pow per channel dominated such loops.

namespace cw {

/// Linear light from an sRGB-encoded value, both in [0, 1] (clamped).
float srgbToLinear(float encoded) noexcept;
/// The sRGB encoding of linear light, both in [0, 1] (clamped).
float linearToSrgb(float linear) noexcept;

}  // namespace cw
