#include "AtlasCharts.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace cw::photomodel::detail {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

Chart planarChart(const PlanarSurface& surface, double texel_m) {
    Chart chart;
    const glm::dvec3 n = surface.normal;
    glm::dvec3 up = glm::dvec3(0.0, 0.0, 1.0) - n.z * n;
    // A roof or a base: north up, as a map shows it.
    if (glm::length(up) < 0.1) up = glm::dvec3(0.0, 1.0, 0.0) - n.y * n;
    chart.axisV = glm::normalize(up);
    chart.axisU = glm::cross(chart.axisV, n);  // to the right, seen from outside
    chart.origin_m = surface.corners_m.front();
    glm::dvec2 low(1e300), high(-1e300);
    for (const glm::dvec3& c : surface.corners_m) {
        const glm::dvec2 uv{glm::dot(c - chart.origin_m, chart.axisU), glm::dot(c - chart.origin_m, chart.axisV)};
        chart.polygon_uv_m.push_back(uv);
        low = glm::min(low, uv);
        high = glm::max(high, uv);
    }
    chart.uMin_m = low.x;
    chart.vMax_m = high.y;
    chart.texel_m = texel_m;
    chart.interior_px = glm::max(glm::ivec2(1), glm::ivec2(glm::ceil((high - low) / texel_m)));
    return chart;
}

Chart roundChart(const RoundSide& side, double texel_m) {
    Chart chart;
    chart.texel_m = texel_m;
    const double slant_m = std::hypot(side.height_m(), side.round.radiusBottom_m - side.round.radiusTop_m);
    chart.interior_px = {std::max(4, static_cast<int>(std::ceil(kTwoPi * side.round.radiusBottom_m / texel_m))),
                         std::max(1, static_cast<int>(std::ceil(slant_m / texel_m)))};
    return chart;
}

// Shelves, tallest charts first, in an atlas about as wide as it is tall; false when it exceeds
// `maxAtlas_px`.
bool pack(std::vector<Chart>& charts, int maxAtlas_px, int& width_px, int& height_px) {
    std::vector<std::size_t> order(charts.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return charts[a].size_px().y > charts[b].size_px().y; });
    double area = 0.0;
    int widest = 0;
    for (const Chart& c : charts) {
        area += static_cast<double>(c.size_px().x) * c.size_px().y;
        widest = std::max(widest, c.size_px().x);
    }
    width_px = (std::max(widest, static_cast<int>(std::ceil(std::sqrt(area * 1.15)))) + 3) / 4 * 4;
    if (width_px > maxAtlas_px) return false;
    int x = 0, y = 0, shelf = 0;
    for (std::size_t i : order) {
        Chart& chart = charts[i];
        if (x + chart.size_px().x > width_px) {
            x = 0;
            y += shelf;
            shelf = 0;
        }
        chart.origin_px = {x, y};
        x += chart.size_px().x;
        shelf = std::max(shelf, chart.size_px().y);
    }
    height_px = (y + shelf + 3) / 4 * 4;
    return height_px <= maxAtlas_px;
}

bool insideConvex(const std::vector<glm::dvec2>& polygon, const glm::dvec2& p) {
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
        if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) < 0.0) return false;
    }
    return true;
}

}  // namespace

AtlasLayout layoutAtlas(const std::vector<BlockSurfaces>& surfaces, double texel_m, int maxAtlas_px) {
    AtlasLayout layout;
    for (;; texel_m *= 1.1) {
        layout.charts.clear();
        for (std::size_t b = 0; b < surfaces.size(); ++b) {
            for (std::size_t s = 0; s < surfaces[b].planar.size(); ++s) {
                layout.charts.push_back(planarChart(surfaces[b].planar[s], texel_m));
                layout.charts.back().block = static_cast<int>(b);
                layout.charts.back().surface = static_cast<int>(s);
            }
            if (surfaces[b].side) {
                layout.charts.push_back(roundChart(*surfaces[b].side, texel_m));
                layout.charts.back().block = static_cast<int>(b);
            }
        }
        if (pack(layout.charts, maxAtlas_px, layout.width_px, layout.height_px)) break;
    }
    layout.texel_m = texel_m;
    return layout;
}

SurfacePoint surfacePoint(const Chart& chart, const BlockSurfaces& block, double x, double y) {
    const double xi = x - kGutter_px, yi = y - kGutter_px;  // from the interior's upper-left corner
    SurfacePoint result;
    if (chart.surface < 0) {
        const RoundSide& side = *block.side;
        const double angle = kTwoPi * xi / chart.interior_px.x;
        const double t = std::clamp(1.0 - yi / chart.interior_px.y, 0.0, 1.0);
        result.point_m = side.point(angle, t);
        result.normal = side.normal(angle);
        result.onSurface = xi >= 0.0 && xi <= chart.interior_px.x && yi >= 0.0 && yi <= chart.interior_px.y;
        return result;
    }
    const PlanarSurface& surface = block.planar[static_cast<std::size_t>(chart.surface)];
    const glm::dvec2 uv{chart.uMin_m + xi * chart.texel_m, chart.vMax_m - yi * chart.texel_m};
    result.point_m = chart.origin_m + uv.x * chart.axisU + uv.y * chart.axisV;
    result.normal = surface.normal;
    result.onSurface = insideConvex(chart.polygon_uv_m, uv);
    result.hidden = surface.onParent;
    return result;
}

glm::vec2 planarUv(const Chart& chart, const AtlasLayout& atlas, const glm::dvec3& point_m) {
    const double u = glm::dot(point_m - chart.origin_m, chart.axisU), v = glm::dot(point_m - chart.origin_m, chart.axisV);
    const double x = chart.origin_px.x + kGutter_px + (u - chart.uMin_m) / chart.texel_m;
    const double y = chart.origin_px.y + kGutter_px + (chart.vMax_m - v) / chart.texel_m;
    return {static_cast<float>(x / atlas.width_px), static_cast<float>(y / atlas.height_px)};
}

glm::vec2 roundUv(const Chart& chart, const AtlasLayout& atlas, double angle_rad, double t) {
    const double x = chart.origin_px.x + kGutter_px + angle_rad / kTwoPi * chart.interior_px.x;
    const double y = chart.origin_px.y + kGutter_px + (1.0 - t) * chart.interior_px.y;
    return {static_cast<float>(x / atlas.width_px), static_cast<float>(y / atlas.height_px)};
}

}  // namespace cw::photomodel::detail
