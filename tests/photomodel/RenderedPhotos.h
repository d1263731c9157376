#pragma once
// Photos of a synthetic landmark for the texturing tests: the true model rasterised from each true
// camera (z-buffered, each pixel's colour the exact surface point its ray meets), every surface
// painted with a known pattern (`surfaceColour`), the background a flat sky. A test textures the
// model from these and samples the atlas back against the same pattern.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include <cw/core/Srgb.h>
#include <cw/photomodel/Mesh.h>
#include <cw/photomodel/Solver.h>
#include <cw/textures/PhotoPixels.h>

#include "SyntheticLandmark.h"

namespace cw::test {

/// The linear colour of the model's surface at `point_m` on a face whose geometric normal is
/// `normal`: a tint per face direction times a smooth two-way wave (wavelengths of metres, so that
/// a texel of centimetres samples it faithfully).
inline glm::dvec3 surfaceColour(const glm::dvec3& point_m, const glm::dvec3& normal) {
    const glm::dvec3 tint = 0.35 + 0.3 * glm::abs(normal) + 0.15 * glm::max(normal, glm::dvec3(0.0));
    const double wave = std::sin(2.0 * std::numbers::pi * (point_m.x + 0.6 * point_m.y) / 2.3) *
                        std::sin(2.0 * std::numbers::pi * (point_m.z + 0.3 * point_m.x) / 1.7);
    return glm::clamp(tint * (0.6 + 0.3 * wave), 0.0, 1.0);
}

inline const glm::dvec3 kSkyLinear{0.55, 0.7, 0.95};

/// The photo camera at `scale` of the synthetic one (fewer pixels, the same field of view).
inline tracking::CameraIntrinsics scaledCamera(double scale) {
    tracking::CameraIntrinsics camera = syntheticCamera();
    camera.width = static_cast<int>(std::lround(camera.width * scale));
    camera.height = static_cast<int>(std::lround(camera.height * scale));
    camera.fx *= scale;
    camera.fy *= scale;
    camera.cx = (camera.cx + 0.5) * scale - 0.5;
    camera.cy = (camera.cy + 0.5) * scale - 0.5;
    return camera;
}

/// Photo `camera` of the meshes, each pixel's linear colour times `gain`, sRGB-encoded.
inline textures::PhotoPixels renderPhoto(const std::vector<photomodel::ModelMesh>& meshes, const TrueCamera& camera,
                                         const tracking::CameraIntrinsics& k, double gain = 1.0) {
    const std::size_t count = static_cast<std::size_t>(k.width) * k.height;
    std::vector<glm::dvec3> colour(count, kSkyLinear);
    std::vector<double> depth(count, std::numeric_limits<double>::infinity());
    const glm::dmat3 axes = camera.axes();  // columns: the camera's axes in the world
    for (const photomodel::ModelMesh& mesh : meshes)
        for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            std::array<glm::dvec3, 3> world, cam;
            std::array<glm::dvec2, 3> px;
            bool behind = false;
            for (std::size_t v = 0; v < 3; ++v) {
                world[v] = glm::dvec3(mesh.positions_m[mesh.indices[i + v]]);
                cam[v] = camera.toCamera(world[v]);
                behind = behind || cam[v].z < 0.5;
                px[v] = pixelOf(k, cam[v]);
            }
            if (behind) continue;  // the synthetic cameras stand well outside the model
            const glm::dvec3 normal = glm::normalize(glm::cross(world[1] - world[0], world[2] - world[0]));
            const int x0 = std::max(0, static_cast<int>(std::floor(std::min({px[0].x, px[1].x, px[2].x}))));
            const int x1 = std::min(k.width - 1, static_cast<int>(std::ceil(std::max({px[0].x, px[1].x, px[2].x}))));
            const int y0 = std::max(0, static_cast<int>(std::floor(std::min({px[0].y, px[1].y, px[2].y}))));
            const int y1 = std::min(k.height - 1, static_cast<int>(std::ceil(std::max({px[0].y, px[1].y, px[2].y}))));
            const double area = (px[1].x - px[0].x) * (px[2].y - px[0].y) - (px[1].y - px[0].y) * (px[2].x - px[0].x);
            if (std::abs(area) < 1e-9) continue;
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const auto edge = [&](const glm::dvec2& a, const glm::dvec2& b) { return ((b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)) / area; };
                    if (edge(px[1], px[2]) < 0 || edge(px[2], px[0]) < 0 || edge(px[0], px[1]) < 0) continue;
                    // The exact point: the pixel's ray meets the triangle's plane.
                    const glm::dvec3 ray = axes * glm::dvec3((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
                    const double t = glm::dot(world[0] - camera.centre_m, normal) / glm::dot(ray, normal);
                    const glm::dvec3 point = camera.centre_m + t * ray;
                    const double z = camera.toCamera(point).z;
                    const std::size_t index = static_cast<std::size_t>(y) * k.width + x;
                    if (z >= depth[index]) continue;
                    depth[index] = z;
                    colour[index] = surfaceColour(point, normal);
                }
        }
    textures::PhotoPixels photo{k.width, k.height, std::vector<std::uint8_t>(count * 4, 255)};
    for (std::size_t i = 0; i < count; ++i)
        for (std::size_t c = 0; c < 3; ++c)
            photo.rgba[i * 4 + c] = static_cast<std::uint8_t>(std::lround(linearToSrgb(static_cast<float>(gain * colour[i][static_cast<glm::length_t>(c)])) * 255.0f));
    return photo;
}

/// The true solution of `scene` (its parameters and cameras), at the photos' own intrinsics.
inline photomodel::ModelSolution trueSolution(const SyntheticScene& scene) {
    photomodel::ModelSolution solution;
    solution.params = photomodel::initialParameters(scene.truth);
    for (std::size_t p = 0; p < scene.cameras.size(); ++p) {
        photomodel::PhotoResult photo;
        photo.id = scene.truth.photos[p].id;
        photo.position_m = scene.cameras[p].centre_m;
        photo.rotation_wxyz = glm::quat_cast(scene.cameras[p].axes());  // R_world_camera: columns are the camera's axes
        photo.fx_px = scene.truth.photos[p].intrinsics.fx;
        photo.fy_px = scene.truth.photos[p].intrinsics.fy;
        solution.photos.push_back(photo);
    }
    return solution;
}

}  // namespace cw::test
