#pragma once
// Synthetic landmarks for the photomodel tests: a true model seen from known upright cameras,
// edges from the true model's visible edges (back-face rule, clipped to the image) with Gaussian
// pixel noise from a fixed seed, and a start perturbed as issue 15's tests ask.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <cw/photomodel/Geometry.h>
#include <cw/photomodel/Project.h>

namespace cw::test {

using photomodel::Block;
using photomodel::EdgeKind;
using photomodel::EdgeObservation;
using photomodel::PrimitiveType;
using photomodel::Project;

struct TrueCamera {
    glm::dvec3 centre_m;
    glm::dvec3 lookAt_m;
    /// R_camera_world rows: the camera axes (x right, y down, z forward) in the world; upright.
    glm::dmat3 axes() const {
        const glm::dvec3 z = glm::normalize(lookAt_m - centre_m);
        const glm::dvec3 x = glm::normalize(glm::cross(z, glm::dvec3(0, 0, 1)));
        return glm::dmat3(x, glm::cross(z, x), z);  // columns x, y, z
    }
    glm::dvec3 toCamera(const glm::dvec3& p) const {
        const glm::dmat3 a = axes();
        const glm::dvec3 d = p - centre_m;
        return {glm::dot(a[0], d), glm::dot(a[1], d), glm::dot(a[2], d)};
    }
};

/// A portable standard normal (std::normal_distribution differs between standard libraries).
class Noise {
public:
    explicit Noise(std::uint32_t seed) : m_random(seed) {}
    double uniform() { return (static_cast<double>(m_random()) + 0.5) / 4294967296.0; }
    double normal() { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * std::numbers::pi * uniform()); }
    double sign() { return uniform() < 0.5 ? -1.0 : 1.0; }
    glm::dvec3 unitVector() {
        glm::dvec3 v{normal(), normal(), normal()};
        return glm::normalize(v);
    }

private:
    std::mt19937 m_random;
};

inline tracking::CameraIntrinsics syntheticCamera() {
    tracking::CameraIntrinsics camera;
    camera.width = 3000;
    camera.height = 2000;
    camera.fx = camera.fy = 2200.0;
    camera.cx = 1499.5;
    camera.cy = 999.5;
    return camera;
}

struct SyntheticScene {
    Project truth;                    ///< true parameters, photos without guesses, noisy edges
    std::vector<TrueCamera> cameras;
};

/// Cameras on a ring around the model, at eye to first-floor height above `base_m`.
inline std::vector<TrueCamera> ringOfCameras(double radius_m, double lookAtHeight_m, int count = 6, double base_m = 0.0) {
    std::vector<TrueCamera> cameras;
    const double azimuths_deg[8] = {20, 75, 140, 200, 255, 320, 105, 290};
    for (int i = 0; i < count; ++i) {
        const double a = azimuths_deg[i] * std::numbers::pi / 180.0;
        cameras.push_back({{radius_m * std::cos(a), radius_m * std::sin(a), base_m + 1.6 + 2.0 * (i % 3)}, {0.0, 0.0, lookAtHeight_m}});
    }
    return cameras;
}

/// Clips segment a-b (pixels) to the image; false when nothing of it is left.
inline bool clipToImage(glm::dvec2& a, glm::dvec2& b, const tracking::CameraIntrinsics& camera) {
    double t0 = 0.0, t1 = 1.0;
    const glm::dvec2 d = b - a;
    const double p[4] = {-d.x, d.x, -d.y, d.y};
    const double q[4] = {a.x, camera.width - 1.0 - a.x, a.y, camera.height - 1.0 - a.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0) {
            if (q[i] < 0.0) return false;
            continue;
        }
        const double t = q[i] / p[i];
        if (p[i] < 0.0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
    }
    if (t0 >= t1) return false;
    const glm::dvec2 start = a + t0 * d;
    b = a + t1 * d;
    a = start;
    return true;
}

inline glm::dvec2 pixelOf(const tracking::CameraIntrinsics& k, const glm::dvec3& p_camera) {
    return {k.fx * p_camera.x / p_camera.z + k.cx, k.fy * p_camera.y / p_camera.z + k.cy};
}

/// Adds the edge a-b (world) seen by `camera` where it is in front of it and in the image.
inline void observe(Project& project, int photo, int block, EdgeKind kind, std::array<int, 2> vertices, const glm::dvec3& a,
                    const glm::dvec3& b, const TrueCamera& camera, Noise& noise, double noise_px, bool clip = true) {
    const tracking::CameraIntrinsics& k = project.photos[static_cast<std::size_t>(photo)].intrinsics;
    glm::dvec3 pa = camera.toCamera(a), pb = camera.toCamera(b);
    if (pa.z < 0.5 || pb.z < 0.5) return;
    glm::dvec2 ia = pixelOf(k, pa), ib = pixelOf(k, pb);
    if (clip && !clipToImage(ia, ib, k)) return;
    if (glm::length(ib - ia) < 30.0) return;
    EdgeObservation edge;
    edge.photo = photo;
    edge.block = block;
    edge.kind = kind;
    edge.vertices = vertices;
    edge.segment_px = {ia.x + noise_px * noise.normal(), ia.y + noise_px * noise.normal(), ib.x + noise_px * noise.normal(),
                       ib.y + noise_px * noise.normal()};
    project.edges.push_back(edge);
}

inline glm::dvec3 vec(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }

/// The visible edges of every block in every photo of `scene.truth`, noisy.
inline void observeAll(SyntheticScene& scene, double noise_px, std::uint32_t seed) {
    Project& project = scene.truth;
    Noise noise(seed);
    const std::vector<double> params = photomodel::initialParameters(project);
    const std::vector<int> offsets = photomodel::parameterOffsets(project);
    const auto frames = photomodel::blockFrames(project, offsets, params.data());
    for (std::size_t p = 0; p < scene.cameras.size(); ++p) {
        const TrueCamera& camera = scene.cameras[p];
        const int photo = static_cast<int>(p);
        for (std::size_t b = 0; b < project.blocks.size(); ++b) {
            const Block& block = project.blocks[b];
            const int bi = static_cast<int>(b);
            const auto vertex = [&](int v) { return vec(photomodel::worldVertex(project, offsets, frames, params.data(), bi, v)); };
            if (photomodel::vertexCount(block.type) > 0) {
                // Back-face rule: an edge shows where one of its faces faces the camera.
                std::vector<bool> facing;
                for (const photomodel::Face& face : photomodel::primitiveFaces(block.type)) {
                    const glm::dvec3 n = glm::cross(vertex(face[1]) - vertex(face[0]), vertex(face[2]) - vertex(face[0]));
                    facing.push_back(glm::dot(n, camera.centre_m - vertex(face[0])) > 1e-9);
                }
                for (const auto& e : photomodel::primitiveEdges(block.type)) {
                    bool visible = false;
                    const auto faces = photomodel::primitiveFaces(block.type);
                    for (std::size_t f = 0; f < faces.size(); ++f)
                        for (std::size_t i = 0; i < faces[f].size(); ++i) {
                            const int a = faces[f][i], c = faces[f][(i + 1) % faces[f].size()];
                            if (facing[f] && std::min(a, c) == e[0] && std::max(a, c) == e[1]) visible = true;
                        }
                    if (visible) observe(project, photo, bi, EdgeKind::Vertices, e, vertex(e[0]), vertex(e[1]), camera, noise, noise_px);
                }
                continue;
            }
            // Round blocks: silhouettes and the visible arcs of the rims (endpoints on the rim).
            const auto round = photomodel::roundBlock(project, offsets, frames, params.data(), bi);
            const glm::dvec3 bottom = vec(round.bottom_m), top = vec(round.top_m);
            const bool cone = block.type == PrimitiveType::Cone;
            glm::dvec2 from{camera.centre_m.x, camera.centre_m.y};
            if (cone) from = glm::dvec2(top) + (glm::dvec2(camera.centre_m) - glm::dvec2(top)) * ((bottom.z - top.z) / (camera.centre_m.z - top.z));
            const glm::dvec2 u = glm::normalize(from - glm::dvec2(bottom));
            const double cosA = round.radiusBottom_m / glm::length(from - glm::dvec2(bottom)), sinA = std::sqrt(1 - cosA * cosA);
            const glm::dvec2 w{-u.y, u.x};
            const glm::dvec3 right = camera.axes()[0];
            const double side = glm::dot(glm::dvec3(w, 0.0), right) > 0 ? 1.0 : -1.0;
            for (const auto& [kind, sign] : {std::pair{EdgeKind::SilhouetteRight, side}, std::pair{EdgeKind::SilhouetteLeft, -side}}) {
                const glm::dvec2 t = glm::dvec2(bottom) + round.radiusBottom_m * (cosA * u + sign * sinA * w);
                const glm::dvec3 a{t, bottom.z};
                const glm::dvec3 b = cone ? top : glm::dvec3(t, top.z);
                observe(project, photo, bi, kind, {}, a, b, camera, noise, noise_px);
            }
            const glm::dvec2 toCamera = glm::normalize(glm::dvec2(camera.centre_m) - glm::dvec2(bottom));
            const double theta = std::atan2(toCamera.y, toCamera.x), spread = 25.0 * std::numbers::pi / 180.0;
            const auto rimPoint = [&](const glm::dvec3& centre, double radius, double angle) {
                return centre + radius * glm::dvec3(std::cos(angle), std::sin(angle), 0.0);
            };
            observe(project, photo, bi, EdgeKind::RimBottom, {}, rimPoint(bottom, round.radiusBottom_m, theta - spread),
                    rimPoint(bottom, round.radiusBottom_m, theta + spread), camera, noise, noise_px, false);
            if (!cone && camera.centre_m.z < top.z)  // seen from below, the near arc of the top rim
                observe(project, photo, bi, EdgeKind::RimTop, {}, rimPoint(top, round.radiusTop_m, theta - spread),
                        rimPoint(top, round.radiusTop_m, theta + spread), camera, noise, noise_px, false);
        }
    }
    // A rim arc's endpoints must both be in the image; drop those that are not (no clipping on a curve).
    std::erase_if(project.edges, [&](const EdgeObservation& e) {
        const auto& k = project.photos[static_cast<std::size_t>(e.photo)].intrinsics;
        for (int i = 0; i < 2; ++i)
            if (e.segment_px[2 * i] < 0 || e.segment_px[2 * i] > k.width - 1 || e.segment_px[2 * i + 1] < 0 || e.segment_px[2 * i + 1] > k.height - 1)
                return true;
        return false;
    });
}

/// One photo a camera, each naming camera.json: photomodel::projectJson() writes the project for a
/// folder where the test writes syntheticCamera() (or its scaled copy) as camera.json.
inline void addPhotos(SyntheticScene& scene) {
    for (std::size_t p = 0; p < scene.cameras.size(); ++p) {
        photomodel::Photo photo;
        photo.id = "p" + std::to_string(p);
        photo.image = photo.id + ".jpg";
        photo.camera = "camera.json";
        photo.intrinsics = syntheticCamera();
        scene.truth.photos.push_back(photo);
    }
}

inline Block block(std::string id, PrimitiveType type, std::vector<double> params, int parent = -1, glm::dvec2 offset = {}) {
    Block b;
    b.id = std::move(id);
    b.type = type;
    b.params = std::move(params);
    b.parent = parent;
    b.offset_m = offset;
    return b;
}

using Ties = std::vector<std::array<photomodel::ParameterRef, 2>>;

/// The scene of `blocks` seen by `cameras`, its edges observed with `noise_px` from `seed`;
/// `fixed` (a parameter set to its true value) gives the scale.
inline SyntheticScene landmark(std::string source, std::vector<TrueCamera> cameras, std::vector<Block> blocks, Ties equal,
                               photomodel::ParameterRef fixed, double noise_px, std::uint32_t seed) {
    SyntheticScene scene;
    scene.cameras = std::move(cameras);
    scene.truth.source = std::move(source);
    addPhotos(scene);
    scene.truth.blocks = std::move(blocks);
    scene.truth.equal = std::move(equal);
    const Block& scaled = scene.truth.blocks[static_cast<std::size_t>(fixed.block)];
    scene.truth.fixed = {{fixed, scaled.params[static_cast<std::size_t>(fixed.param)]}};
    observeAll(scene, noise_px, seed);
    return scene;
}

/// Box 20 x 12 x 15 with a gable roof 5 m high; the roof's footprint tied to the body's.
inline SyntheticScene gableHouse(double noise_px = 0.5, std::uint32_t seed = 1) {
    return landmark("gable.json", ringOfCameras(32.0, 9.0),
                    {block("body", PrimitiveType::Box, {20, 12, 15}), block("roof", PrimitiveType::Wedge, {20, 12, 5}, 0)},
                    {{{{1, 0}, {0, 0}}}, {{{1, 1}, {0, 1}}}}, {0, 0}, noise_px, seed);
}

/// Box 16 x 16 x 10, a hip roof 16 x 10 x 4, a cylinder spire r 1.5 h 12 on its ridge.
inline SyntheticScene hipWithSpire(double noise_px = 0.5, std::uint32_t seed = 2) {
    return landmark("hip.json", ringOfCameras(30.0, 11.0, 8),
                    {block("body", PrimitiveType::Box, {16, 16, 10}), block("roof", PrimitiveType::Hip, {16, 10, 4}, 0),
                     block("spire", PrimitiveType::Cylinder, {1.5, 12}, 1, {2.0, 0.0})},
                    {{{{1, 0}, {0, 0}}}}, {0, 0}, noise_px, seed);
}

/// A pyramid 30 x 24 x 20. From the ground only two faces show, and 3 of a view's 5 lines meet at
/// the apex, which leaves each pose weakly fixed (see PyramidFromARoughStart).
inline SyntheticScene pyramid(double noise_px = 0.5, std::uint32_t seed = 3) {
    return landmark("pyramid.json", ringOfCameras(36.0, 8.0, 6), {block("pyramid", PrimitiveType::Pyramid, {30, 24, 20})}, {},
                    {0, 0}, noise_px, seed);
}

/// The start issue 15 asks for: every free dimension 15 % off (random sense), every camera guess
/// 2 m off (random direction) and its view direction 10 degrees off (random tilt).
inline Project perturbedStart(const SyntheticScene& scene, std::uint32_t seed) {
    Project start = scene.truth;
    Noise noise(seed);
    for (Block& b : start.blocks)
        for (double& p : b.params) p *= 1.0 + 0.15 * noise.sign();
    for (std::size_t p = 0; p < scene.cameras.size(); ++p) {
        const TrueCamera& camera = scene.cameras[p];
        const glm::dvec3 forward = glm::normalize(camera.lookAt_m - camera.centre_m);
        glm::dvec3 tilt = glm::normalize(glm::cross(forward, noise.unitVector()));
        const double angle = 10.0 * std::numbers::pi / 180.0;
        const glm::dvec3 turned = std::cos(angle) * forward + std::sin(angle) * tilt;
        const glm::dvec3 centre = camera.centre_m + 2.0 * noise.unitVector();
        start.photos[p].guess = photomodel::PoseGuess{centre, centre + 30.0 * turned};
    }
    return start;
}

}  // namespace cw::test
