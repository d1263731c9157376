// The far-field program (facades.glsl CW_FAR_FIELD): a facade so far that its windows are below a
// pixel shows the same mean colour as the full program's mipmapped tiles.
#include <cw/render/Renderer.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "GlTestContext.h"
#include "RendererTestViews.h"
#include "TestScenes.h"

namespace {

using namespace cw::render;
namespace scene = cw::scene;
using cw::test::frameOf;
using cw::test::kHeight_px;
using cw::test::kWidth_px;
using cw::test::lookingNorth;
using cw::test::makeRenderer;

constexpr std::uint32_t kLayerSize = 16;
constexpr float kWindowColumn_m = 2.5f;

// One wall facing south at `y_m`, textured as a facade: a grey wall material and a red window
// tile whose opening (the middle half each way) is half transparent: an eighth of the wall's area
// red. Or, with `plain`, the same wall as a party wall (no openings) in that one colour.
scene::SceneData facadeWallAt(float y_m, float halfWidth_m, float height_m,
                              std::optional<std::array<std::uint8_t, 3>> plain = std::nullopt) {
    scene::SceneData data;
    data.crs = "local";
    data.loas.push_back({1, 1, 0, 0, 0, 0, 0, 0.0f});
    const std::uint32_t normal = scene::packNormalAndFlags(0.0f, -1.0f, 0.0f, 0);
    const std::uint32_t surface =
        scene::packSurface(plain ? scene::SurfaceKind::PartyWall : scene::SurfaceKind::Wall, 0);
    for (const auto& [x, z] : {std::pair{-halfWidth_m, 0.0f}, std::pair{halfWidth_m, 0.0f},
                               std::pair{halfWidth_m, height_m}, std::pair{-halfWidth_m, height_m}}) {
        data.vertices.push_back({{x, y_m, z}, normal, 1, {x, z}, x / kWindowColumn_m, surface});
    }
    for (const std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) data.indices.push_back(i);
    data.meshes.push_back({1, scene::SceneKind::Building, scene::loaBit(1), 0, 6, -1, {-halfWidth_m, y_m, 0.0f},
                           {halfWidth_m, y_m, height_m}, scene::SceneGroundClass::Open});

    scene::SceneFacade facade{};
    for (auto& material : facade.material) material = scene::kNoSceneMaterial;
    facade.material[static_cast<int>(scene::SceneMaterialCategory::Wall)] = 0;
    facade.material[static_cast<int>(scene::SceneMaterialCategory::GroundWindow)] = 1;
    facade.material[static_cast<int>(scene::SceneMaterialCategory::UpperWindow)] = 1;
    facade.doorColumn = 0xffffffffu;
    facade.groundFloor_m = 4.0f;
    facade.floorHeight_m = 3.0f;
    facade.wallTop_m = height_m;
    data.facades.push_back(facade);
    const auto material = [](std::int32_t layer, scene::SceneMaterialCategory category, float width_m, float height_m,
                             std::array<float, 4> box) {
        scene::SceneMaterial m{};
        m.albedoLayer = layer;
        m.normalLayer = m.ormLayer = -1;
        m.category = category;
        m.size_m[0] = width_m;
        m.size_m[1] = height_m;
        m.meanRoughnessMetalness[0] = 0.8f;
        m.tint[0] = m.tint[1] = m.tint[2] = m.tint[3] = 1.0f;
        for (int i = 0; i < 4; ++i) m.openingBox[i] = box[static_cast<std::size_t>(i)];
        return m;
    };
    data.materials.push_back(material(0, scene::SceneMaterialCategory::Wall, 4.0f, 4.0f, {0.0f, 0.0f, 1.0f, 1.0f}));
    data.materials.push_back(
        material(1, scene::SceneMaterialCategory::UpperWindow, kWindowColumn_m, 3.0f, {0.25f, 0.25f, 0.75f, 0.75f}));
    data.textures = {kLayerSize, 2, 0, 0};
    for (std::uint32_t layer = 0; layer < 2; ++layer) {
        for (std::uint32_t y = 0; y < kLayerSize; ++y) {
            for (std::uint32_t x = 0; x < kLayerSize; ++x) {
                const bool opening = x >= 4 && x < 12 && y >= 4 && y < 12;
                std::array<std::uint8_t, 4> texel{230, 30, 30, static_cast<std::uint8_t>(opening ? 128 : 0)};
                if (layer == 0) texel = plain ? std::array<std::uint8_t, 4>{(*plain)[0], (*plain)[1], (*plain)[2], 255}
                                              : std::array<std::uint8_t, 4>{128, 128, 128, 255};
                data.albedoTexels.insert(data.albedoTexels.end(), texel.begin(), texel.end());
            }
        }
    }
    return data;
}

// The mean linear colour of the image's middle third (the wall), from its sRGB bytes.
std::array<double, 3> meanLinearOfTheMiddle(const Image& image) {
    std::array<double, 3> sum{};
    int count = 0;
    for (int y = image.height / 3; y < 2 * image.height / 3; ++y) {
        for (int x = image.width / 3; x < 2 * image.width / 3; ++x, ++count) {
            const std::uint8_t* p = image.row(y) + static_cast<std::size_t>(x) * static_cast<std::size_t>(image.channels);
            for (int c = 0; c < 3; ++c) {
                const double v = p[c] / 255.0;
                sum[static_cast<std::size_t>(c)] += v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
            }
        }
    }
    for (double& channel : sum) channel /= count;
    return sum;
}

// The sRGB byte of linear `value`.
std::uint8_t srgbByte(double value) {
    const double encoded = value <= 0.0031308 ? 12.92 * value : 1.055 * std::pow(value, 1.0 / 2.4) - 0.055;
    return static_cast<std::uint8_t>(std::lround(255.0 * encoded));
}

double linear(std::uint8_t byte) {
    const double v = byte / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

TEST(FarField, AFarFacadeShowsTheMeanOfItsWindows) {
    CW_REQUIRE_GL();
    // 3 km ahead, 6 km wide and 1.2 km tall: its windows are a tenth of a pixel, far beyond where
    // the far field starts (a metre below a pixel). What a pixel there should show is the facade's
    // mean albedo: an eighth red (the opening's alpha 0.5 over a quarter of each tile) over grey.
    const double red = 0.125;
    const std::array<std::uint8_t, 3> mean{srgbByte((1.0 - red) * linear(128) + red * linear(230)),
                                           srgbByte((1.0 - red) * linear(128) + red * linear(30)),
                                           srgbByte((1.0 - red) * linear(128) + red * linear(30))};
    const FrameView view = frameOf(StereoMode::Mono, lookingNorth({0.0, 0.0, 600.0}));
    // Linear lighting to the output (no tone curve, fog, AO or FXAA): the mean of the pixels is
    // the lit mean of what the G-buffer held.
    const auto render = [&](const scene::SceneData& data, const char* effects, const char* name) {
        const scene::SceneFile scene = cw::test::sceneFileOf(data);
        auto renderer = makeRenderer(scene, StereoMode::Mono, parseEffects(effects));
        EXPECT_TRUE(renderer);
        if (!renderer) return std::array<double, 3>{};
        renderer->render(view);
        const Image image = renderer->readComposed();
        cw::test::dumpImage(name, image);
        return meanLinearOfTheMiddle(image);
    };
    const std::array<double, 3> far = render(facadeWallAt(3000.0f, 3000.0f, 1200.0f), "none,textures,farfield", "far_field");
    const std::array<double, 3> expected =
        render(facadeWallAt(3000.0f, 3000.0f, 1200.0f, mean), "none,textures,farfield", "far_field_expected");
    EXPECT_GT(expected[0], 1.2 * expected[1]) << "the windows redden the wall";
    for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(far[c], expected[c], 0.03 * expected[c] + 0.002) << "channel " << c;
}

}  // namespace
