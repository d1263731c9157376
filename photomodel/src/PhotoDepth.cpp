#include "PhotoDepth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace cw::photomodel::detail {
namespace {

constexpr double kNear_m = 0.05;
// A point counts as seen when it is behind the nearest surface by at most what its own surface's
// slope gives over a map pixel (the map samples that surface half a pixel away at worst), plus this.
constexpr double kDepthTolerance_m = 0.01;
constexpr double kMaxSlope = 10.0;  // tan of 84 degrees: steeper views are feathered out anyway
constexpr double kRing_px = 3.0;  // the ring of neighbours for the feathering, in map pixels

// Sutherland-Hodgman against z = near: a triangle partly behind the camera keeps its front part.
std::vector<glm::dvec3> clipNear(const std::array<glm::dvec3, 3>& triangle) {
    std::vector<glm::dvec3> out;
    for (std::size_t i = 0; i < 3; ++i) {
        const glm::dvec3& a = triangle[i];
        const glm::dvec3& b = triangle[(i + 1) % 3];
        const bool aIn = a.z >= kNear_m, bIn = b.z >= kNear_m;
        if (aIn) out.push_back(a);
        if (aIn != bIn) out.push_back(a + (b - a) * ((kNear_m - a.z) / (b.z - a.z)));
    }
    return out;
}

}  // namespace

PhotoDepth::PhotoDepth(const PhotoCamera& camera, const std::vector<ModelMesh>& meshes, int maxSide_px) {
    const tracking::CameraIntrinsics& k = camera.intrinsics;
    m_scale = std::min(1.0, static_cast<double>(maxSide_px) / std::max(k.width, k.height));
    m_width = std::max(1, static_cast<int>(std::ceil(k.width * m_scale)));
    m_height = std::max(1, static_cast<int>(std::ceil(k.height * m_scale)));
    m_fx = k.fx * m_scale;
    m_fy = k.fy * m_scale;
    m_cx = (k.cx + 0.5) * m_scale - 0.5;
    m_cy = (k.cy + 0.5) * m_scale - 0.5;
    m_inverseDepth.assign(static_cast<std::size_t>(m_width) * m_height, 0.0f);
    for (const ModelMesh& mesh : meshes)
        for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            std::array<glm::dvec3, 3> triangle;
            for (std::size_t v = 0; v < 3; ++v) triangle[v] = camera.toCamera(glm::dvec3(mesh.positions_m[mesh.indices[i + v]]));
            const std::vector<glm::dvec3> polygon = clipNear(triangle);
            for (std::size_t v = 1; v + 1 < polygon.size(); ++v) rasterise(polygon[0], polygon[v], polygon[v + 1]);
        }
}

void PhotoDepth::rasterise(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const std::array<glm::dvec3, 3> p{a, b, c};
    std::array<glm::dvec2, 3> s;
    for (std::size_t i = 0; i < 3; ++i) s[i] = {m_fx * p[i].x / p[i].z + m_cx, m_fy * p[i].y / p[i].z + m_cy};
    const double area = (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[1].y - s[0].y) * (s[2].x - s[0].x);
    if (std::abs(area) < 1e-12) return;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({s[0].x, s[1].x, s[2].x}))));
    const int x1 = std::min(m_width - 1, static_cast<int>(std::ceil(std::max({s[0].x, s[1].x, s[2].x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({s[0].y, s[1].y, s[2].y}))));
    const int y1 = std::min(m_height - 1, static_cast<int>(std::ceil(std::max({s[0].y, s[1].y, s[2].y}))));
    // 1 / z is affine in screen space: interpolate it barycentrically. Both windings are drawn (a
    // depth map of a closed model needs no culling, and the nearest surface wins either way).
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const glm::dvec2 q{x, y};
            const auto edge = [&](const glm::dvec2& u, const glm::dvec2& v) { return (v.x - u.x) * (q.y - u.y) - (v.y - u.y) * (q.x - u.x); };
            const double w0 = edge(s[1], s[2]) / area, w1 = edge(s[2], s[0]) / area, w2 = edge(s[0], s[1]) / area;
            if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
            const auto inverse = static_cast<float>(w0 / p[0].z + w1 / p[1].z + w2 / p[2].z);
            float& stored = m_inverseDepth[static_cast<std::size_t>(y) * m_width + x];
            stored = std::max(stored, inverse);
        }
}

std::optional<glm::dvec2> PhotoDepth::mapPixel(const glm::dvec3& p_camera) const {
    if (p_camera.z < kNear_m) return std::nullopt;
    return glm::dvec2(m_fx * p_camera.x / p_camera.z + m_cx, m_fy * p_camera.y / p_camera.z + m_cy);
}

bool PhotoDepth::inFront(const glm::dvec2& map_px, double depth_m, double tolerance_m) const {
    const int x = static_cast<int>(std::lround(map_px.x)), y = static_cast<int>(std::lround(map_px.y));
    if (x < 0 || y < 0 || x >= m_width || y >= m_height) return true;  // nothing of the model there
    const float inverse = m_inverseDepth[static_cast<std::size_t>(y) * m_width + x];
    if (inverse <= 0.0f) return true;
    const double nearest_m = 1.0 / inverse;
    return depth_m <= nearest_m + tolerance_m;
}

double PhotoDepth::visibility(const glm::dvec3& p_camera, double cosine) const {
    const std::optional<glm::dvec2> centre = mapPixel(p_camera);
    if (!centre || centre->x < -0.5 || centre->y < -0.5 || centre->x > m_width - 0.5 || centre->y > m_height - 0.5) return 0.0;
    const double slope = std::min(kMaxSlope, std::sqrt(std::max(0.0, 1.0 - cosine * cosine)) / std::max(cosine, 1e-6));
    const double perPixel_m = p_camera.z * slope / std::min(m_fx, m_fy);  // depth change across a map pixel
    if (!inFront(*centre, p_camera.z, perPixel_m + kDepthTolerance_m)) return 0.0;
    int clear = 0;
    constexpr int kRing = 8;
    for (int i = 0; i < kRing; ++i) {
        const double a = i * (2.0 * std::numbers::pi / kRing);
        clear += inFront(*centre + kRing_px * glm::dvec2(std::cos(a), std::sin(a)), p_camera.z, (kRing_px + 1.0) * perPixel_m + kDepthTolerance_m) ? 1 : 0;
    }
    return static_cast<double>(clear) / kRing;
}

}  // namespace cw::photomodel::detail
