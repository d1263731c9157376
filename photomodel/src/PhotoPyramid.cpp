#include "PhotoPyramid.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <cw/core/Srgb.h>

namespace cw::photomodel::detail {
namespace {

const std::array<float, 256>& linearTable() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = srgbToLinear(static_cast<float>(i) / 255.0f);
        return t;
    }();
    return table;
}

std::uint8_t encode(float linear) { return static_cast<std::uint8_t>(std::lround(linearToSrgb(linear) * 255.0f)); }

}  // namespace

PhotoPyramid::PhotoPyramid(const textures::PhotoPixels& photo) {
    m_levels.push_back({photo.width_px, photo.height_px, photo.rgba.data()});
    const auto& table = linearTable();
    while (m_levels.back().width > 8 && m_levels.back().height > 8) {
        const Level& fine = m_levels.back();
        const int width = (fine.width + 1) / 2, height = (fine.height + 1) / 2;
        std::vector<std::uint8_t> coarse(static_cast<std::size_t>(width) * height * 4, 255);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                for (int c = 0; c < 3; ++c) {
                    float sum = 0.0f;
                    for (int dy = 0; dy < 2; ++dy)
                        for (int dx = 0; dx < 2; ++dx) {
                            const int fx = std::min(2 * x + dx, fine.width - 1), fy = std::min(2 * y + dy, fine.height - 1);
                            sum += table[fine.rgba[(static_cast<std::size_t>(fy) * fine.width + fx) * 4 + c]];
                        }
                    coarse[(static_cast<std::size_t>(y) * width + x) * 4 + c] = encode(0.25f * sum);
                }
        m_storage.push_back(std::move(coarse));
        m_levels.push_back({width, height, m_storage.back().data()});
    }
}

glm::dvec3 PhotoPyramid::linear(const glm::dvec2& p_px, double footprint_px) const {
    const int level = std::clamp(static_cast<int>(std::floor(std::log2(std::max(1.0, footprint_px)))), 0,
                                 static_cast<int>(m_levels.size()) - 1);
    const Level& l = m_levels[static_cast<std::size_t>(level)];
    const double scale = std::ldexp(1.0, -level);
    const double x = std::clamp((p_px.x + 0.5) * scale - 0.5, 0.0, l.width - 1.0);
    const double y = std::clamp((p_px.y + 0.5) * scale - 0.5, 0.0, l.height - 1.0);
    const int x0 = std::min(static_cast<int>(x), l.width - 2 < 0 ? 0 : l.width - 2);
    const int y0 = std::min(static_cast<int>(y), l.height - 2 < 0 ? 0 : l.height - 2);
    const int x1 = std::min(x0 + 1, l.width - 1), y1 = std::min(y0 + 1, l.height - 1);
    const double fx = x - x0, fy = y - y0;
    const auto& table = linearTable();
    const auto at = [&](int px, int py) {
        const std::uint8_t* p = l.rgba + (static_cast<std::size_t>(py) * l.width + px) * 4;
        return glm::dvec3(table[p[0]], table[p[1]], table[p[2]]);
    };
    return glm::mix(glm::mix(at(x0, y0), at(x1, y0), fx), glm::mix(at(x0, y1), at(x1, y1), fx), fy);
}

}  // namespace cw::photomodel::detail
