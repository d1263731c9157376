// textureModel() on synthetic landmarks: photos rendered from the true cameras with a known pattern
// on every face (RenderedPhotos.h), the model textured from them, and the atlas sampled back at
// random points of the textured meshes against the pattern: what a viewer of the GLB would see.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <cw/core/Error.h>
#include <cw/core/Srgb.h>
#include <cw/photomodel/Texturing.h>

#include "RenderedPhotos.h"

namespace cw::test {
namespace {

struct Sampled {
    double mean = 0.0, p99 = 0.0;  // |atlas - truth| in sRGB 8-bit steps, over the seen samples
    int samples = 0;
    friend std::ostream& operator<<(std::ostream& out, const Sampled& s) {
        return out << "mean " << s.mean << ", 99th percentile " << s.p99 << " over " << s.samples << " samples";
    }
};

glm::dvec3 atlasAt(const photomodel::TexturedModel& t, glm::dvec2 uv, bool& seen) {
    const double x = std::clamp(uv.x * t.atlasWidth_px - 0.5, 0.0, t.atlasWidth_px - 1.0);
    const double y = std::clamp(uv.y * t.atlasHeight_px - 0.5, 0.0, t.atlasHeight_px - 1.0);
    const int x0 = std::min(static_cast<int>(x), t.atlasWidth_px - 2), y0 = std::min(static_cast<int>(y), t.atlasHeight_px - 2);
    seen = true;
    const auto at = [&](int px, int py) {
        const std::size_t i = static_cast<std::size_t>(py) * t.atlasWidth_px + px;
        seen = seen && t.seen[i] == 255;
        return glm::dvec3(t.atlasRgba[i * 4], t.atlasRgba[i * 4 + 1], t.atlasRgba[i * 4 + 2]);
    };
    const double fx = x - x0, fy = y - y0;
    return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), fx), glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy);
}

/// The atlas against `truthGain` x surfaceColour() at 4 random points per square metre of every
/// triangle, where the atlas says a photo saw it.
Sampled sampleBack(const photomodel::TexturedModel& textured, double truthGain, std::uint32_t seed = 5) {
    Noise noise(seed);
    std::vector<double> errors;
    for (const photomodel::ModelMesh& mesh : textured.meshes) {
        EXPECT_EQ(mesh.uvs.size(), mesh.positions_m.size());
        for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            const std::array<std::uint32_t, 3> v{mesh.indices[i], mesh.indices[i + 1], mesh.indices[i + 2]};
            const glm::dvec3 a(mesh.positions_m[v[0]]), b(mesh.positions_m[v[1]]), c(mesh.positions_m[v[2]]);
            const glm::dvec3 normal = glm::normalize(glm::cross(b - a, c - a));
            const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
            const int count = static_cast<int>(std::ceil(4.0 * area));
            for (int s = 0; s < count; ++s) {
                double u = noise.uniform(), w = noise.uniform();
                if (u + w > 1.0) u = 1.0 - u, w = 1.0 - w;
                const glm::dvec3 point = a + u * (b - a) + w * (c - a);
                const glm::dvec2 uv = glm::dvec2(mesh.uvs[v[0]]) + u * glm::dvec2(mesh.uvs[v[1]] - mesh.uvs[v[0]]) +
                                      w * glm::dvec2(mesh.uvs[v[2]] - mesh.uvs[v[0]]);
                bool seen = false;
                const glm::dvec3 atlas = atlasAt(textured, uv, seen);
                if (!seen) continue;
                const glm::dvec3 truth = truthGain * surfaceColour(point, normal);
                for (int ch = 0; ch < 3; ++ch)
                    errors.push_back(std::abs(atlas[ch] - 255.0 * linearToSrgb(static_cast<float>(truth[ch]))));
            }
        }
    }
    Sampled result;
    result.samples = static_cast<int>(errors.size() / 3);
    if (errors.empty()) return result;
    for (double e : errors) result.mean += e / static_cast<double>(errors.size());
    std::sort(errors.begin(), errors.end());
    result.p99 = errors[errors.size() * 99 / 100];
    return result;
}

/// `scene`'s photos at 0.4 of the synthetic camera's size (1200 x 800), photo `dark` (if any)
/// rendered `gain` times as bright.
std::vector<textures::PhotoPixels> photosOf(SyntheticScene& scene, int dark = -1, double gain = 1.0) {
    for (photomodel::Photo& photo : scene.truth.photos) photo.intrinsics = scaledCamera(0.4);
    const std::vector<photomodel::ModelMesh> meshes = photomodel::meshModel(scene.truth, photomodel::initialParameters(scene.truth));
    std::vector<textures::PhotoPixels> photos;
    for (std::size_t p = 0; p < scene.cameras.size(); ++p)
        photos.push_back(renderPhoto(meshes, scene.cameras[p], scene.truth.photos[p].intrinsics, static_cast<int>(p) == dark ? gain : 1.0));
    return photos;
}

TEST(PhotomodelTexturing, TheGableHousesFacesMatchTheirPhotos) {
    SyntheticScene scene = gableHouse();
    const std::vector<textures::PhotoPixels> photos = photosOf(scene);
    const auto start = std::chrono::steady_clock::now();
    const photomodel::TexturedModel textured = photomodel::textureModel(scene.truth, trueSolution(scene), photos);
    std::printf("gable house: 6 photos 1200x800 textured in %.2f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());  // a figure, decides nothing
    // About the resolution of the photos: ~27 px/m on the walls at 1200 px, f = 880 px, 32 m away.
    EXPECT_GT(textured.texelSize_m, 0.02);
    EXPECT_LT(textured.texelSize_m, 0.06);
    const Sampled sampled = sampleBack(textured, 1.0);
    std::printf("gable house: atlas %dx%d at %.1f mm, sampled back %s\n", textured.atlasWidth_px, textured.atlasHeight_px,
                1000.0 * textured.texelSize_m, (std::ostringstream() << sampled).str().c_str());
    EXPECT_GT(sampled.samples, 3000);
    EXPECT_LT(sampled.mean, 1.0) << sampled;
    EXPECT_LT(sampled.p99, 5.0) << sampled;
    // The walls show; the base stands on the ground and the box's top is under the roof.
    ASSERT_EQ(textured.blockSeen.size(), 2u);
    EXPECT_NEAR(textured.blockSeen[0], 960.0 / 1440.0, 0.03);
    EXPECT_GT(textured.blockSeen[1], 0.95);  // the roof's slopes and ends (its base is inside the model)
    for (const photomodel::PhotoTexturing& p : textured.photos) {
        EXPECT_NEAR(p.gain.r, 1.0, 0.01) << p.id;
        EXPECT_GT(p.share, 0.05) << p.id;
    }
}

TEST(PhotomodelTexturing, TheSpireHidesTheRoofBehindItAndItsSideIsUnrolled) {
    // The spire stands in front of the roof in every photo from the side it is on: a roof texel it
    // hides must come from the photos that see the roof, not take the spire's colour.
    SyntheticScene scene = hipWithSpire();
    const std::vector<textures::PhotoPixels> photos = photosOf(scene);
    const photomodel::TexturedModel textured = photomodel::textureModel(scene.truth, trueSolution(scene), photos);
    const Sampled sampled = sampleBack(textured, 1.0);
    std::printf("hip + spire: atlas %dx%d at %.1f mm, sampled back %s\n", textured.atlasWidth_px, textured.atlasHeight_px,
                1000.0 * textured.texelSize_m, (std::ostringstream() << sampled).str().c_str());
    EXPECT_GT(sampled.samples, 2000);
    EXPECT_LT(sampled.mean, 1.0) << sampled;
    EXPECT_LT(sampled.p99, 5.0) << sampled;
    ASSERT_EQ(textured.blockSeen.size(), 3u);
    EXPECT_GT(textured.blockSeen[2], 0.85);  // the spire's side all round (its base on the roof is hidden)
}

TEST(PhotomodelTexturing, ADarkerPhotoIsLevelledToTheOthers) {
    SyntheticScene scene = gableHouse();
    const std::vector<textures::PhotoPixels> photos = photosOf(scene, 2, 0.6);
    const photomodel::TexturedModel textured = photomodel::textureModel(scene.truth, trueSolution(scene), photos);
    // The gains' geometric mean is 1: the five right photos get 0.6^(1/6), the dark one that / 0.6.
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(textured.photos[2].gain[c] / textured.photos[0].gain[c], 1.0 / 0.6, 0.03) << c;
        EXPECT_NEAR(textured.photos[0].gain[c], std::pow(0.6, 1.0 / 6.0), 0.02) << c;
    }
    const Sampled sampled = sampleBack(textured, textured.photos[0].gain.g);
    std::printf("gable house, one photo at 0.6: gains %.3f / %.3f, sampled back %s\n", textured.photos[2].gain.g,
                textured.photos[0].gain.g, (std::ostringstream() << sampled).str().c_str());
    EXPECT_LT(sampled.mean, 1.0) << sampled;
    EXPECT_LT(sampled.p99, 5.0) << sampled;
}

TEST(PhotomodelTexturing, APhotoOfAnotherSizeThanItsCameraIsOneLineNamingIt) {
    SyntheticScene scene = gableHouse();
    std::vector<textures::PhotoPixels> photos = photosOf(scene);
    photos[1].width_px = 600;
    photos[1].rgba.resize(600u * 800u * 4u);
    try {
        photomodel::textureModel(scene.truth, trueSolution(scene), photos);
        FAIL() << "no error";
    } catch (const Error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("photo 'p1' (p1.jpg) is 600x800 px but its camera camera.json is 1200x800"), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(PhotomodelTexturing, AFixedTexelSizeAndAnAtlasLimitAreKept) {
    SyntheticScene scene = gableHouse();
    const std::vector<textures::PhotoPixels> photos = photosOf(scene);
    const photomodel::TexturedModel fine = photomodel::textureModel(scene.truth, trueSolution(scene), photos, {.texelSize_m = 0.1});
    EXPECT_DOUBLE_EQ(fine.texelSize_m, 0.1);
    const photomodel::TexturedModel capped =
        photomodel::textureModel(scene.truth, trueSolution(scene), photos, {.texelSize_m = 0.01, .maxAtlas_px = 512});
    EXPECT_LE(capped.atlasWidth_px, 512);
    EXPECT_LE(capped.atlasHeight_px, 512);
    EXPECT_GT(capped.texelSize_m, 0.05);
    EXPECT_LT(sampleBack(capped, 1.0).mean, 3.0);
}

}  // namespace
}  // namespace cw::test
