#pragma once
// Periodic value noise from an integer hash: no dependency, the same bits on every machine, and tileable
// because the lattice wraps (a noise of `cells` cells per tile repeats exactly once per tile).

#include <cmath>
#include <cstdint>

namespace cw::materials::detail {

/// A well-mixed 32-bit hash of two lattice coordinates and a seed (lowbias32-style rounds).
inline std::uint32_t hash2(std::uint32_t x, std::uint32_t y, std::uint32_t seed) noexcept {
    std::uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

/// hash2 as a float in [0, 1).
inline float hashUnit(std::uint32_t x, std::uint32_t y, std::uint32_t seed) noexcept {
    return static_cast<float>(hash2(x, y, seed) >> 8) * (1.0f / 16777216.0f);
}

inline float smooth(float t) noexcept { return t * t * (3.0f - 2.0f * t); }

/// Value noise in [0, 1) at tile coordinates (u, v) in [0, 1), `cellsU` x `cellsV` lattice cells per tile.
inline float valueNoise(float u, float v, int cellsU, int cellsV, std::uint32_t seed) noexcept {
    const float x = u * static_cast<float>(cellsU), y = v * static_cast<float>(cellsV);
    const float fx = std::floor(x), fy = std::floor(y);
    const float tx = smooth(x - fx), ty = smooth(y - fy);
    const auto wrap = [](int i, int n) {
        const int r = i % n;
        return static_cast<std::uint32_t>(r < 0 ? r + n : r);
    };
    const auto next = [](std::uint32_t i, int n) { return i + 1 == static_cast<std::uint32_t>(n) ? 0u : i + 1; };
    const std::uint32_t x0 = wrap(static_cast<int>(fx), cellsU), x1 = next(x0, cellsU);
    const std::uint32_t y0 = wrap(static_cast<int>(fy), cellsV), y1 = next(y0, cellsV);
    const float a = hashUnit(x0, y0, seed), b = hashUnit(x1, y0, seed);
    const float c = hashUnit(x0, y1, seed), d = hashUnit(x1, y1, seed);
    return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

/// Fractal sum of `octaves` value noises, each with twice the cells and half the amplitude; in [0, 1).
inline float fbm(float u, float v, int cellsU, int cellsV, int octaves, std::uint32_t seed) noexcept {
    float sum = 0.0f, amplitude = 0.5f, norm = 0.0f;
    for (int octave = 0; octave < octaves; ++octave) {
        sum += amplitude * valueNoise(u, v, cellsU << octave, cellsV << octave, seed + static_cast<std::uint32_t>(octave) * 101u);
        norm += amplitude;
        amplitude *= 0.5f;
    }
    return sum / norm;
}

/// 0 below `edge0`, 1 above `edge1`, smooth between.
inline float smoothStep(float edge0, float edge1, float x) noexcept {
    const float t = std::fmin(1.0f, std::fmax(0.0f, (x - edge0) / (edge1 - edge0)));
    return smooth(t);
}

inline float mix(float a, float b, float t) noexcept { return a + (b - a) * t; }

}  // namespace cw::materials::detail
