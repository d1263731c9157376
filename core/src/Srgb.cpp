#include <cw/core/Srgb.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace cw {
namespace {

constexpr int kCurveSteps = 4096;

struct TransferCurves {
    std::array<float, kCurveSteps + 1> toLinear{}, toSrgb{};
    TransferCurves() {
        for (int i = 0; i <= kCurveSteps; ++i) {
            const float c = static_cast<float>(i) / kCurveSteps;
            toLinear[static_cast<std::size_t>(i)] = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
            toSrgb[static_cast<std::size_t>(i)] = c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
        }
    }
    static float lookUp(const std::array<float, kCurveSteps + 1>& table, float c) noexcept {
        return table[static_cast<std::size_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * kCurveSteps))];
    }
};

const TransferCurves& curves() noexcept {
    static const TransferCurves tables;
    return tables;
}

}  // namespace

float srgbToLinear(float encoded) noexcept { return TransferCurves::lookUp(curves().toLinear, encoded); }
float linearToSrgb(float linear) noexcept { return TransferCurves::lookUp(curves().toSrgb, linear); }

}  // namespace cw
