// Generating built-in maps, and the wall and roof patterns (windows, doors and glass: Openings.cpp).
// Each pattern works in metres inside its tile and puts every feature edge away from the tile's border
// (or symmetric about it), so that the first and last rows and columns are neighbours like any others.

#include <algorithm>
#include <cmath>
#include <vector>

#include "detail/Noise.h"
#include "detail/Patterns.h"

namespace cw::materials::detail {
namespace {

/// x mod period in [0, period).
float wrapMetres(float x, float period) { return x - period * std::floor(x / period); }

std::uint32_t wrapIndex(int i, int n) { return static_cast<std::uint32_t>(((i % n) + n) % n); }

// Running-bond bricks: 8 bricks of 0.24 m + 1 cm mortar across, 20 courses of 6.5 cm + 1 cm down
// (2.0 x 1.5 m). The mortar joints are centred on the tile border.
constexpr float kBrickW_m = 2.0f, kBrickH_m = 1.5f;
Sample brick(float u, float v) {
    constexpr int kColumns = 8, kCourses = 20;
    constexpr float kLength_m = kBrickW_m / kColumns, kCourse_m = kBrickH_m / kCourses, kMortarHalf_m = 0.005f;
    const float y_m = v * kBrickH_m;
    const int course = static_cast<int>(std::floor(y_m / kCourse_m));
    const float x_m = wrapMetres(u * kBrickW_m + (course % 2 ? kLength_m * 0.5f : 0.0f), kBrickW_m);
    const int column = static_cast<int>(std::floor(x_m / kLength_m));
    const float fx = x_m - column * kLength_m, fy = y_m - course * kCourse_m;
    const float toJoint_m = std::min(std::min(fx, kLength_m - fx), std::min(fy, kCourse_m - fy)) - kMortarHalf_m;
    const float brickness = smoothStep(0.0f, 0.004f, toJoint_m);
    const std::uint32_t id_u = wrapIndex(column, kColumns), id_v = wrapIndex(course, kCourses);
    // Per-brick colour: brightness and a shift between red and brown, as in a fired batch.
    const float shade = 0.78f + 0.36f * hashUnit(id_u, id_v, 11u);
    const float brown = hashUnit(id_u, id_v, 12u);
    const float grain = 0.9f + 0.2f * fbm(u, v, 64, 48, 2, 13u);
    const std::array<float, 3> brickColour{(0.56f - 0.08f * brown) * shade * grain, (0.25f + 0.04f * brown) * shade * grain,
                                           (0.17f + 0.02f * brown) * shade * grain};
    const float mortarGrain = 0.92f + 0.16f * valueNoise(u, v, 256, 192, 14u);
    const std::array<float, 3> mortar{0.70f * mortarGrain, 0.68f * mortarGrain, 0.63f * mortarGrain};
    Sample s;
    for (int c = 0; c < 3; ++c) s.colour[c] = mix(mortar[c], brickColour[c], brickness);
    s.height_m = brickness * 0.008f + 0.0015f * fbm(u, v, 96, 72, 2, 15u);
    s.occlusion = mix(0.75f, 1.0f, brickness);
    s.roughness = mix(0.95f, 0.86f, brickness);
    return s;
}

// Plaster (2.5 x 2.5 m): low-frequency stains and a fine troweled relief.
Sample plaster(float u, float v) {
    const float stains = fbm(u, v, 4, 4, 3, 21u);
    const float fine = fbm(u, v, 80, 80, 2, 22u);
    const float shade = 0.9f + 0.14f * stains + 0.05f * fine;
    Sample s;
    s.colour = {0.86f * shade, 0.83f * shade, 0.77f * shade};
    s.height_m = 0.0025f * fine + 0.001f * valueNoise(u, v, 320, 320, 23u);
    s.occlusion = 0.95f + 0.05f * fine;
    s.roughness = 0.9f;
    return s;
}

// Precast concrete panels (3.0 x 1.5 m: two panels of 1.5 x 1.5 m), 2 cm joints, four formwork tie holes
// per panel, blotches and pores. The tile starts in the middle of a panel.
Sample concrete(float u, float v) {
    constexpr float kW_m = 3.0f, kH_m = 1.5f, kPanel_m = 1.5f, kJointHalf_m = 0.01f;
    const float x_m = u * kW_m + 0.5f * kPanel_m, y_m = v * kH_m + 0.5f * kPanel_m;
    const float fx = wrapMetres(x_m, kPanel_m), fy = wrapMetres(y_m, kPanel_m);
    const float toJoint_m = std::min(std::min(fx, kPanel_m - fx), std::min(fy, kPanel_m - fy)) - kJointHalf_m;
    const float panel = smoothStep(0.0f, 0.003f, toJoint_m);
    float hole = 0.0f;
    for (const float hx : {0.25f, 1.25f}) {
        for (const float hy : {0.25f, 1.25f}) {
            const float r_m = std::hypot(fx - hx, fy - hy);
            hole = std::max(hole, 1.0f - smoothStep(0.010f, 0.014f, r_m));
        }
    }
    const float blotch = fbm(u, v, 12, 6, 3, 31u);
    const float pore = hashUnit(static_cast<std::uint32_t>(u * 768.0f), static_cast<std::uint32_t>(v * 384.0f), 32u) > 0.985f ? 1.0f : 0.0f;
    const float shade = (0.88f + 0.2f * blotch) * (1.0f - 0.25f * pore) * (1.0f - 0.45f * hole) * mix(0.55f, 1.0f, panel);
    Sample s;
    s.colour = {0.60f * shade, 0.60f * shade, 0.58f * shade};
    s.height_m = 0.01f * panel - 0.006f * hole - 0.001f * pore + 0.0008f * fbm(u, v, 120, 60, 2, 33u);
    s.occlusion = mix(0.7f, 1.0f, panel) * (1.0f - 0.3f * hole);
    s.roughness = 0.82f + 0.08f * blotch;
    return s;
}

// Horizontal clapboard siding (3.2 x 1.6 m, eight boards of 0.2 m): each board thicker at its lower edge,
// a shadow line under the board above, grain along the board, one butt joint per board. The tile starts
// in the middle of a board.
Sample woodSiding(float u, float v) {
    constexpr float kW_m = 3.2f, kH_m = 1.6f, kBoard_m = 0.2f;
    constexpr int kBoards = 8;
    const float y_m = wrapMetres(v * kH_m + kBoard_m * 0.5f, kH_m);
    const int board = std::min(kBoards - 1, static_cast<int>(y_m / kBoard_m));
    const float fy = y_m - board * kBoard_m;   // 0 at the top of the board, under the one above
    const float x_m = u * kW_m;
    const float joint_m = hashUnit(static_cast<std::uint32_t>(board), 0u, 41u) * kW_m;
    const float toJoint_m = std::fabs(wrapMetres(x_m - joint_m + kW_m * 0.5f, kW_m) - kW_m * 0.5f);
    const float joint = 1.0f - smoothStep(0.002f, 0.004f, toJoint_m);
    const float grain = fbm(u, v, 6, 96, 3, 42u);
    const float shade = (0.88f + 0.16f * grain + 0.08f * (hashUnit(static_cast<std::uint32_t>(board), 1u, 43u) - 0.5f)) *
                        (1.0f - 0.35f * joint) * mix(0.7f, 1.0f, smoothStep(0.0f, 0.02f, fy));
    Sample s;
    s.colour = {0.82f * shade, 0.80f * shade, 0.74f * shade};
    s.height_m = 0.018f * (fy / kBoard_m) - 0.002f * joint + 0.0005f * grain;
    s.occlusion = mix(0.6f, 1.0f, smoothStep(0.0f, 0.03f, fy));
    s.roughness = 0.72f + 0.1f * grain;
    return s;
}

// Beaver-tail roof tiles (2.4 x 2.0 m: 8 tiles of 0.3 m across, 8 courses of 0.25 m), each course
// offset by half a tile and lying over the top of the course below (image down = towards the eaves),
// its rounded tail reaching 4 cm into it. The tile starts in the middle of a course, a quarter tile
// into a row (so no gap between tiles lies on its border).
constexpr float kRoofW_m = 2.4f, kRoofH_m = 2.0f;
Sample roofTiles(float u, float v) {
    constexpr int kColumns = 8, kCourses = 8;
    constexpr float kTile_m = kRoofW_m / kColumns, kCourse_m = kRoofH_m / kCourses, kTail_m = 0.04f, kGapHalf_m = 0.003f;
    const float y_m = wrapMetres(v * kRoofH_m + kCourse_m * 0.5f, kRoofH_m);
    const int band = std::min(kCourses - 1, static_cast<int>(y_m / kCourse_m));
    // The course above reaches into this band with its tail: at this point, whose tile is on top?
    int course = band;
    const float below_m = y_m - band * kCourse_m;
    float depth_m = below_m + kTail_m;   // from where the tile emerges from under the one above
    float shadow_m = 1.0f;               // how far below the tail of the course above
    {
        const int above = band - 1;
        const float x_m = wrapMetres(u * kRoofW_m + kTile_m * (wrapIndex(above, kCourses) % 2 ? 0.75f : 0.25f), kRoofW_m);
        const float across = (wrapMetres(x_m, kTile_m) / kTile_m) * 2.0f - 1.0f;   // -1..1 across the tile
        const float tail_m = kTail_m * std::sqrt(std::max(0.0f, 1.0f - across * across));
        if (below_m < tail_m) {
            course = above;
            depth_m = below_m + kCourse_m + kTail_m;
        } else {
            shadow_m = below_m - tail_m;
        }
    }
    const std::uint32_t id_v = wrapIndex(course, kCourses);
    const float x_m = wrapMetres(u * kRoofW_m + kTile_m * (id_v % 2 ? 0.75f : 0.25f), kRoofW_m);
    const int column = static_cast<int>(x_m / kTile_m);
    const float fx = x_m - column * kTile_m;
    const float gap = 1.0f - smoothStep(kGapHalf_m, kGapHalf_m + 0.003f, std::min(fx, kTile_m - fx));
    const std::uint32_t id_u = wrapIndex(column, kColumns);
    const float t = std::clamp(depth_m / (kCourse_m + 2.0f * kTail_m), 0.0f, 1.0f);   // 0 under the course above, 1 at the tail
    const float shade = (0.8f + 0.35f * hashUnit(id_u, id_v, 51u)) * (0.9f + 0.2f * fbm(u, v, 48, 40, 2, 52u)) *
                        mix(0.6f, 1.0f, smoothStep(0.0f, 0.05f, shadow_m)) * (1.0f - 0.6f * gap);
    Sample s;
    s.colour = {0.62f * shade, 0.29f * shade, 0.19f * shade};
    s.height_m = 0.004f + 0.018f * t - 0.004f * gap;
    s.occlusion = mix(0.55f, 1.0f, smoothStep(0.0f, 0.06f, shadow_m)) * (1.0f - 0.4f * gap);
    s.roughness = 0.7f + 0.1f * hashUnit(id_u, id_v, 53u);
    return s;
}

constexpr Pattern kWallPatterns[] = {
    {"brick", Category::Wall, {kBrickW_m, kBrickH_m}, brick},
    {"plaster", Category::Wall, {2.5f, 2.5f}, plaster},
    {"concrete", Category::Wall, {3.0f, 1.5f}, concrete},
    {"wood_siding", Category::Wall, {3.2f, 1.6f}, woodSiding},
    {"roof_tiles", Category::Roof, {kRoofW_m, kRoofH_m}, roofTiles},
};

// Not std::lround: a libm call per channel was a fifth of the generation time.
std::uint8_t toByte(float value) {
    return static_cast<std::uint8_t>(std::clamp(value, 0.0f, 1.0f) * 255.0f + 0.5f);
}

// Normals from the height field by central differences that wrap around, so the normal map tiles
// too. Image rows go down while tangent-space +Y (green, OpenGL convention) goes up.
void writeNormals(const Pattern& pattern, std::uint32_t size, const std::vector<float>& height_m, std::uint8_t* normal) {
    const float pixelU_m = pattern.size_m[0] / static_cast<float>(size), pixelV_m = pattern.size_m[1] / static_cast<float>(size);
    for (std::uint32_t row = 0; row < size; ++row) {
        // Neighbours by comparison, not %: four divisions per pixel were most of a flat pattern's time.
        const std::size_t up = row == 0 ? size - 1 : row - 1, down = row + 1 == size ? 0 : row + 1;
        for (std::uint32_t column = 0; column < size; ++column) {
            const std::size_t left = column == 0 ? size - 1 : column - 1, right = column + 1 == size ? 0 : column + 1;
            const float dhdx = (height_m[row * size + right] - height_m[row * size + left]) / (2.0f * pixelU_m);
            const float dhdDown = (height_m[down * size + column] - height_m[up * size + column]) / (2.0f * pixelV_m);
            const float nx = -dhdx, ny = dhdDown, nz = 1.0f;
            const float inverse = 1.0f / std::sqrt(nx * nx + ny * ny + nz * nz);
            std::uint8_t* out = normal + (static_cast<std::size_t>(row) * size + column) * 4;
            out[0] = toByte(nx * inverse * 0.5f + 0.5f), out[1] = toByte(ny * inverse * 0.5f + 0.5f);
            out[2] = toByte(nz * inverse * 0.5f + 0.5f), out[3] = 255;
        }
    }
}

}  // namespace

std::span<const Pattern> wallPatterns() noexcept { return kWallPatterns; }

std::span<const Pattern> builtInPatterns() noexcept {
    static const std::vector<Pattern> all = [] {
        std::vector<Pattern> patterns(wallPatterns().begin(), wallPatterns().end());
        patterns.insert(patterns.end(), openingPatterns().begin(), openingPatterns().end());
        return patterns;
    }();
    return all;
}

std::optional<BuiltInMap> parseBuiltInMap(std::string_view map) noexcept {
    constexpr std::string_view kPrefix = "builtin:";
    if (!map.starts_with(kPrefix)) return std::nullopt;
    map.remove_prefix(kPrefix.size());
    const auto find = [](std::string_view name) -> const Pattern* {
        for (const Pattern& pattern : builtInPatterns()) {
            if (pattern.name == name) return &pattern;
        }
        return nullptr;
    };
    if (const Pattern* pattern = find(map)) return BuiltInMap{pattern, MapKind::Albedo};
    if (map.ends_with("_n")) {
        if (const Pattern* pattern = find(map.substr(0, map.size() - 2))) return BuiltInMap{pattern, MapKind::Normal};
    }
    if (map.ends_with("_orm")) {
        if (const Pattern* pattern = find(map.substr(0, map.size() - 4))) return BuiltInMap{pattern, MapKind::Orm};
    }
    return std::nullopt;
}

PatternMaps generatePattern(const Pattern& pattern, std::uint32_t size) {
    PatternMaps maps;
    for (Image* image : {&maps.albedo, &maps.normal, &maps.orm}) {
        image->width = image->height = size;
        image->rgba.resize(static_cast<std::size_t>(size) * size * 4);
    }
    generatePatternInto(pattern, size, maps.albedo.rgba.data(), maps.normal.rgba.data(), maps.orm.rgba.data());
    return maps;
}

void generatePatternInto(const Pattern& pattern, std::uint32_t size, std::uint8_t* albedo, std::uint8_t* normal,
                         std::uint8_t* orm) {
    const std::size_t pixels = static_cast<std::size_t>(size) * size;
    thread_local std::vector<float> height_m;   // reused: a fresh buffer per pattern costs its page faults
    height_m.resize(pixels);
    const float step = 1.0f / static_cast<float>(size);
    for (std::uint32_t row = 0; row < size; ++row) {
        const float v = (static_cast<float>(row) + 0.5f) * step;
        for (std::uint32_t column = 0; column < size; ++column) {
            const Sample s = pattern.sample((static_cast<float>(column) + 0.5f) * step, v);
            const std::size_t i = static_cast<std::size_t>(row) * size + column;
            if (albedo) {
                std::uint8_t* out = albedo + i * 4;
                out[0] = toByte(s.colour[0]), out[1] = toByte(s.colour[1]), out[2] = toByte(s.colour[2]), out[3] = toByte(s.alpha);
            }
            if (orm) {
                std::uint8_t* out = orm + i * 4;
                out[0] = toByte(s.occlusion), out[1] = toByte(s.roughness), out[2] = toByte(s.metalness), out[3] = 255;
            }
            height_m[i] = s.height_m;
        }
    }
    if (normal) writeNormals(pattern, size, height_m, normal);
}

}  // namespace cw::materials::detail
