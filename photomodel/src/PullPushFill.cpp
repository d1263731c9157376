#include "PullPushFill.h"

#include <algorithm>

namespace cw::photomodel::detail {
namespace {

// Bilinear, edges clamped: a nearest-neighbour push leaves the coarse levels' blocks in a large hole.
glm::vec3 bilinear(const std::vector<glm::vec3>& image, int width, int height, float x, float y) {
    x = std::clamp(x, 0.0f, static_cast<float>(width - 1));
    y = std::clamp(y, 0.0f, static_cast<float>(height - 1));
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const auto at = [&](int px, int py) { return image[static_cast<std::size_t>(py) * width + px]; };
    return glm::mix(glm::mix(at(x0, y0), at(x1, y0), fx), glm::mix(at(x0, y1), at(x1, y1), fx), fy);
}

}  // namespace

void pullPushFill(std::vector<glm::vec3>& colour, const std::vector<float>& weight, int width, int height) {
    if (width <= 1 && height <= 1) return;
    const int coarseWidth = (width + 1) / 2, coarseHeight = (height + 1) / 2;
    std::vector<glm::vec3> coarse(static_cast<std::size_t>(coarseWidth) * coarseHeight, glm::vec3(0.0f));
    std::vector<float> coarseWeight(coarse.size(), 0.0f);
    bool anyKnown = false;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t fine = static_cast<std::size_t>(y) * width + x;
            const std::size_t c = static_cast<std::size_t>(y / 2) * coarseWidth + x / 2;
            coarse[c] += weight[fine] * colour[fine];
            coarseWeight[c] += weight[fine];
            anyKnown = anyKnown || weight[fine] > 0.0f;
        }
    if (!anyKnown) return;
    for (std::size_t c = 0; c < coarse.size(); ++c) {
        if (coarseWeight[c] > 0.0f) coarse[c] /= coarseWeight[c];
        coarseWeight[c] = std::min(1.0f, coarseWeight[c]);
    }
    pullPushFill(coarse, coarseWeight, coarseWidth, coarseHeight);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t fine = static_cast<std::size_t>(y) * width + x;
            const float w = std::clamp(weight[fine], 0.0f, 1.0f);
            if (w >= 1.0f) continue;
            colour[fine] = w * colour[fine] + (1.0f - w) * bilinear(coarse, coarseWidth, coarseHeight, 0.5f * x - 0.25f, 0.5f * y - 0.25f);
        }
}

}  // namespace cw::photomodel::detail
