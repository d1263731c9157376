#include "ShadowCascades.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace cw::render::detail {
namespace {

/// Rounds a sphere radius up to one of 16 steps per octave: the radius then stays put while a
/// head-tracked frustum changes a little, and whole texels stay whole.
double quantizedRadius(double radius_m) noexcept {
    if (!(radius_m > 0.0)) return 1.0;
    const double step = std::exp2(std::floor(std::log2(radius_m)) - 4.0);
    return std::ceil(radius_m / step) * step;
}

}  // namespace

namespace {

// Split i of count (practicalSplits()), the first and last exactly near_m and far_m.
double practicalSplit(double near_m, double far_m, int count, double lambda, int i) {
    if (i <= 0) return near_m;
    if (i >= count) return far_m;
    const double t = static_cast<double>(i) / count;
    const double logarithmic = near_m * std::pow(far_m / near_m, t);
    const double uniform = near_m + (far_m - near_m) * t;
    return lambda * logarithmic + (1.0 - lambda) * uniform;
}

// Calls visit(corner_city) for the eight corners of every eye's frustum slice between the eye
// depths depthNear_city and depthFar_city (city metres along each eye's -z).
template <typename Visit>
void forEachSliceCorner(std::span<const CascadeEye> eyes, double depthNear_city, double depthFar_city, Visit&& visit) {
    for (const CascadeEye& eye : eyes) {
        const double scale = glm::length(glm::dvec3(eye.T_eye_city[0]));  // wall metres per city metre
        const glm::dmat4 T_city_eye = glm::inverse(eye.T_eye_city);
        const Frustum& f = eye.frustum;
        for (const double depth_city : {depthNear_city, depthFar_city}) {
            // The frustum's near-plane rectangle scaled out to this eye depth.
            const double depth_eye = depth_city * scale;
            const double k = depth_eye / f.near_m;
            for (const double x : {f.left_m * k, f.right_m * k})
                for (const double y : {f.bottom_m * k, f.top_m * k})
                    visit(glm::dvec3(T_city_eye * glm::dvec4(x, y, -depth_eye, 1.0)));
        }
    }
}

}  // namespace

std::vector<double> practicalSplits(double near_m, double far_m, int count, double lambda) {
    count = std::max(count, 1);
    std::vector<double> splits(static_cast<std::size_t>(count) + 1);
    for (int i = 0; i <= count; ++i) splits[static_cast<std::size_t>(i)] = practicalSplit(near_m, far_m, count, lambda, i);
    return splits;
}

glm::dmat4 lightFrame(const glm::dvec3& towardSun_city) noexcept {
    const glm::dvec3 sun = glm::normalize(towardSun_city);
    // Any up that is not parallel to the sun: north, unless the sun stands (almost) in the north.
    const glm::dvec3 up = std::abs(sun.y) < 0.99 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(1.0, 0.0, 0.0);
    return glm::lookAtRH(glm::dvec3(0.0), -sun, up);
}

std::vector<ShadowCascade> fitCascades(std::span<const CascadeEye> eyes, const CascadeSettings& settings) {
    std::vector<ShadowCascade> cascades;
    fitCascades(eyes, settings, cascades);
    return cascades;
}

void fitCascades(std::span<const CascadeEye> eyes, const CascadeSettings& settings, std::vector<ShadowCascade>& cascades) {
    cascades.clear();
    if (eyes.empty()) return;
    const int count = std::max(settings.cascades, 1);
    const glm::dmat4 T_light_city = lightFrame(settings.towardSun_city);

    std::array<glm::dvec3, 8> casterCorners{};
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 corner((i & 1) ? settings.casterMax_m.x : settings.casterMin_m.x,
                                (i & 2) ? settings.casterMax_m.y : settings.casterMin_m.y,
                                (i & 4) ? settings.casterMax_m.z : settings.casterMin_m.z);
        casterCorners[static_cast<std::size_t>(i)] = glm::dvec3(T_light_city * glm::dvec4(corner, 1.0));
    }

    for (int c = 0; c < count; ++c) {
        const double sliceNear_m = practicalSplit(settings.near_m, settings.far_m, count, settings.lambda, c);
        const double sliceFar_m = practicalSplit(settings.near_m, settings.far_m, count, settings.lambda, c + 1);
        // Mean and largest distance of the corners move rigidly with the eyes, so a turning view
        // keeps the sphere's size (and the map's texel size) exactly. Two walks over the corners
        // rather than a list of them: a frame allocates nothing.
        glm::dvec3 centre(0.0);
        std::size_t corners = 0;
        forEachSliceCorner(eyes, sliceNear_m, sliceFar_m, [&](const glm::dvec3& corner) {
            centre += corner;
            ++corners;
        });
        centre /= static_cast<double>(corners);
        double radius = 0.0;
        forEachSliceCorner(eyes, sliceNear_m, sliceFar_m,
                           [&](const glm::dvec3& corner) { radius = std::max(radius, glm::distance(corner, centre)); });
        // Room for the snap below (the centre moves by up to sqrt(2) texels).
        radius = quantizedRadius(radius * (1.0 + 4.0 / std::max(settings.mapSize_px, 16)));

        ShadowCascade cascade;
        cascade.near_m = sliceNear_m;
        cascade.far_m = sliceFar_m;
        cascade.T_light_city = T_light_city;
        cascade.texel_m = 2.0 * radius / settings.mapSize_px;
        // Snap the centre to whole texels of a grid fixed in the light frame: the map then moves
        // in whole texels and a static edge rasterises the same every frame.
        glm::dvec3 centre_light = glm::dvec3(T_light_city * glm::dvec4(centre, 1.0));
        centre_light.x = std::floor(centre_light.x / cascade.texel_m) * cascade.texel_m;
        centre_light.y = std::floor(centre_light.y / cascade.texel_m) * cascade.texel_m;
        // Depth: from the sun side of everything that may cast to the far side of the slice.
        double zNear = centre_light.z + radius;  // light frame looks down -z: larger z is nearer the sun
        double zFar = centre_light.z - radius;
        for (const glm::dvec3& corner : casterCorners) {
            zNear = std::max(zNear, corner.z);
            zFar = std::min(zFar, corner.z);
        }
        const double margin = 1.0 + 1e-3 * (zNear - zFar);
        const glm::dmat4 ortho =
            glm::orthoRH_ZO(centre_light.x - radius, centre_light.x + radius, centre_light.y - radius,
                            centre_light.y + radius, -(zNear + margin), -(zFar - margin));
        cascade.clip_city = ortho * T_light_city;
        cascade.centre_city_m = glm::dvec3(glm::transpose(T_light_city) * glm::dvec4(centre_light, 0.0));
        cascade.radius_m = radius;
        cascades.push_back(cascade);
    }
}

double shadowDistance_m(double height_m, double minDistance_m, double maxDistance_m) noexcept {
    if (!std::isfinite(height_m)) return maxDistance_m;
    return std::clamp(3.0 * std::abs(height_m), minDistance_m, maxDistance_m);
}

}  // namespace cw::render::detail
