// The built-in windows, doors and glass curtain wall. Windows and doors are floor tiles whose alpha is
// the mask composed over the wall: frame, glass and leaf opaque, the wall around them alpha 0. Every
// opening keeps a transparent margin along the tile's border, so repeats of the tile meet in wall.

#include <algorithm>
#include <cmath>
#include <optional>

#include "detail/Noise.h"
#include "detail/Patterns.h"

namespace cw::materials::detail {
namespace {

using Colour = std::array<float, 3>;

/// A window: an opening rectangle in its floor tile (metres from the tile's top left), a frame, panes
/// separated by glazing bars, and an optional transom and stone sill.
struct WindowSpec {
    float tileW_m, tileH_m;
    float left_m, right_m, top_m, bottom_m;
    float frame_m;
    int columns, rows;
    float bar_m;
    float transom;   // a transom bar at this fraction of the glazed height from the top; 0: none
    Colour frameColour;
    float frameMetalness, frameRoughness;
    bool sill;
};

/// Reflective dark glass: a sky gradient, brighter towards the top of the pane, with a faint streak.
Sample glass(float paneV, float u, float v) {
    Sample s;
    const float sky = 1.0f - paneV;
    const float streak = 0.04f * valueNoise(u + v * 0.5f, 0.0f, 7, 1, 61u);
    s.colour = {0.09f + 0.16f * sky + streak, 0.11f + 0.19f * sky + streak, 0.14f + 0.24f * sky + streak};
    s.height_m = -0.05f;
    s.roughness = 0.05f;
    return s;
}

/// Distance from `t` (0..length) to the nearest of `count - 1` evenly spaced dividers inside.
float toDivider(float t, float length, int count) {
    if (count <= 1) return 1e9f;
    const float spacing = length / static_cast<float>(count);
    const float k = std::clamp(std::round(t / spacing), 1.0f, static_cast<float>(count - 1));
    return std::fabs(t - k * spacing);
}

Sample transparentWall(const Colour& colour) {
    Sample s;
    s.colour = colour;   // what bleeds into filtered edges: the frame's colour, not black
    s.alpha = 0.0f;
    return s;
}

Sample window(const WindowSpec& spec, float u, float v) {
    const float x_m = u * spec.tileW_m, y_m = v * spec.tileH_m;
    if (spec.sill && y_m >= spec.bottom_m && y_m < spec.bottom_m + 0.06f && x_m >= spec.left_m - 0.06f &&
        x_m < spec.right_m + 0.06f) {
        Sample s;
        const float grain = 0.93f + 0.1f * valueNoise(u, v, 64, 64, 62u);
        s.colour = {0.78f * grain, 0.76f * grain, 0.72f * grain};
        s.height_m = 0.03f * smoothStep(spec.bottom_m, spec.bottom_m + 0.015f, y_m);
        s.occlusion = mix(0.7f, 1.0f, smoothStep(spec.bottom_m, spec.bottom_m + 0.02f, y_m));
        return s;
    }
    if (x_m < spec.left_m || x_m >= spec.right_m || y_m < spec.top_m || y_m >= spec.bottom_m) return transparentWall(spec.frameColour);
    Sample frame;
    frame.colour = spec.frameColour;
    frame.metalness = spec.frameMetalness;
    frame.roughness = spec.frameRoughness;
    frame.height_m = -0.02f;
    const float toOuter_m = std::min(std::min(x_m - spec.left_m, spec.right_m - x_m), std::min(y_m - spec.top_m, spec.bottom_m - y_m));
    if (toOuter_m < spec.frame_m) return frame;
    const float paneX_m = x_m - spec.left_m - spec.frame_m, paneY_m = y_m - spec.top_m - spec.frame_m;
    const float glazedW_m = spec.right_m - spec.left_m - 2.0f * spec.frame_m;
    const float glazedH_m = spec.bottom_m - spec.top_m - 2.0f * spec.frame_m;
    const float half = spec.bar_m * 0.5f;
    const float toBar_m = std::min({toDivider(paneX_m, glazedW_m, spec.columns), toDivider(paneY_m, glazedH_m, spec.rows),
                                    spec.transom > 0.0f ? std::fabs(paneY_m - spec.transom * glazedH_m) : 1e9f});
    if (toBar_m < half) {
        frame.height_m = -0.03f;
        return frame;
    }
    Sample s = glass(paneY_m / glazedH_m, u, v);
    // The frame and bars shade the glass just inside them.
    s.occlusion = mix(0.75f, 1.0f, smoothStep(0.0f, 0.04f, std::min(toBar_m - half, toOuter_m - spec.frame_m)));
    return s;
}

constexpr Colour kWhiteFrame{0.92f, 0.92f, 0.90f};
constexpr Colour kCreamFrame{0.88f, 0.85f, 0.78f};
constexpr Colour kDarkFrame{0.20f, 0.21f, 0.23f};
constexpr Colour kShopFrame{0.14f, 0.15f, 0.16f};

// Upper floors: 2.5 x 3.0 m tiles, openings about half the width and 55 % of the height, sill at 0.8 m.
constexpr WindowSpec kCasement{2.5f, 3.0f, 0.625f, 1.875f, 0.55f, 2.2f, 0.06f, 2, 1, 0.05f, 0.3f, kWhiteFrame, 0.0f, 0.5f, true};
constexpr WindowSpec kSash{2.5f, 3.0f, 0.65f, 1.85f, 0.5f, 2.2f, 0.06f, 2, 3, 0.035f, 0.0f, kCreamFrame, 0.0f, 0.55f, true};
constexpr WindowSpec kModern{2.5f, 3.0f, 0.5f, 2.0f, 0.45f, 2.35f, 0.05f, 1, 1, 0.0f, 0.0f, kDarkFrame, 0.6f, 0.4f, false};
// Ground floors: 3.0 x 3.5 m tiles, larger openings; the shop window nearly fills the tile.
constexpr WindowSpec kShop{3.0f, 3.5f, 0.25f, 2.75f, 0.35f, 2.9f, 0.06f, 2, 1, 0.05f, 0.18f, kShopFrame, 0.8f, 0.4f, false};
constexpr WindowSpec kGroundCasement{3.0f, 3.5f, 0.6f, 2.4f, 0.55f, 2.8f, 0.07f, 2, 1, 0.06f, 0.3f, kWhiteFrame, 0.0f, 0.5f, true};

Sample casement(float u, float v) { return window(kCasement, u, v); }
Sample sash(float u, float v) { return window(kSash, u, v); }
Sample modern(float u, float v) { return window(kModern, u, v); }
Sample shop(float u, float v) { return window(kShop, u, v); }
Sample groundCasement(float u, float v) { return window(kGroundCasement, u, v); }

// Doors: 1.5 x 3.0 m tiles, the door 1.0 x 2.2 m standing on the bottom (2 cm of margin below).
constexpr float kDoorTileW_m = 1.5f, kDoorTileH_m = 3.0f;
constexpr float kDoorLeft_m = 0.25f, kDoorRight_m = 1.25f, kDoorTop_m = 0.78f, kDoorBottom_m = 2.98f, kDoorFrame_m = 0.06f;

/// The door's outline and frame; nullopt inside the leaf (its local coordinates in `leafX_m`, `leafY_m`).
std::optional<Sample> doorOutline(float u, float v, const Colour& frameColour, float& leafX_m, float& leafY_m) {
    const float x_m = u * kDoorTileW_m, y_m = v * kDoorTileH_m;
    if (x_m < kDoorLeft_m || x_m >= kDoorRight_m || y_m < kDoorTop_m || y_m >= kDoorBottom_m) return transparentWall(frameColour);
    if (std::min({x_m - kDoorLeft_m, kDoorRight_m - x_m, y_m - kDoorTop_m}) < kDoorFrame_m) {
        Sample frame;
        frame.colour = frameColour;
        frame.height_m = -0.015f;
        frame.roughness = 0.6f;
        return frame;
    }
    leafX_m = x_m - kDoorLeft_m - kDoorFrame_m;
    leafY_m = y_m - kDoorTop_m - kDoorFrame_m;
    return std::nullopt;
}

// A panelled wooden door: a glazed fanlight on top, then two columns of three raised panels, a brass knob.
Sample woodDoor(float u, float v) {
    constexpr Colour kWood{0.36f, 0.20f, 0.11f};
    float lx_m = 0.0f, ly_m = 0.0f;
    if (auto outline = doorOutline(u, v, {0.30f, 0.17f, 0.10f}, lx_m, ly_m)) return *outline;
    constexpr float kLeafW_m = kDoorRight_m - kDoorLeft_m - 2.0f * kDoorFrame_m, kLeafH_m = kDoorBottom_m - kDoorTop_m - kDoorFrame_m;
    constexpr float kFanlight_m = 0.32f;
    if (ly_m < kFanlight_m) {
        if (ly_m > kFanlight_m - 0.05f || toDivider(lx_m, kLeafW_m, 3) < 0.02f) {
            Sample bar;
            bar.colour = {0.30f, 0.17f, 0.10f};
            bar.height_m = -0.02f;
            return bar;
        }
        return glass(ly_m / kFanlight_m, u, v);
    }
    const float doorY_m = ly_m - kFanlight_m, doorH_m = kLeafH_m - kFanlight_m;
    Sample s;
    const float grain = fbm(u, v, 48, 3, 3, 71u);
    const float shade = 0.85f + 0.25f * grain;
    s.colour = {kWood[0] * shade, kWood[1] * shade, kWood[2] * shade};
    s.roughness = 0.6f;
    // Panels: inset 8 mm inside stiles and rails 0.1 m wide, with a bevelled edge.
    const float cellW_m = kLeafW_m / 2.0f, cellH_m = doorH_m / 3.0f;
    const float cx = lx_m - std::floor(lx_m / cellW_m) * cellW_m, cy = doorY_m - std::floor(doorY_m / cellH_m) * cellH_m;
    const float toRail_m = std::min({cx, cellW_m - cx, cy, cellH_m - cy}) - 0.05f;
    const float inset = smoothStep(0.0f, 0.02f, toRail_m);
    s.height_m = -0.008f * inset;
    s.occlusion = mix(1.0f, 0.85f, inset * (1.0f - smoothStep(0.02f, 0.04f, toRail_m)));
    const float knob_m = std::hypot(lx_m - (kLeafW_m - 0.1f), doorY_m - (doorH_m - 1.05f));
    if (knob_m < 0.03f) {
        s.colour = {0.72f, 0.56f, 0.26f};
        s.metalness = 1.0f;
        s.roughness = 0.3f;
        s.height_m = 0.02f * std::sqrt(1.0f - (knob_m / 0.03f) * (knob_m / 0.03f));
    }
    return s;
}

// A modern glass door: a wide aluminium frame around one pane and a horizontal push bar.
Sample glassDoor(float u, float v) {
    constexpr Colour kAluminium{0.55f, 0.57f, 0.60f};
    float lx_m = 0.0f, ly_m = 0.0f;
    if (auto outline = doorOutline(u, v, kAluminium, lx_m, ly_m)) {
        if (outline->alpha > 0.0f) {   // the frame; the wall around keeps the defaults
            outline->metalness = 1.0f;
            outline->roughness = 0.35f;
        }
        return *outline;
    }
    constexpr float kLeafW_m = kDoorRight_m - kDoorLeft_m - 2.0f * kDoorFrame_m, kLeafH_m = kDoorBottom_m - kDoorTop_m - kDoorFrame_m;
    constexpr float kRail_m = 0.08f;
    const float barY_m = kLeafH_m - 1.05f;
    const bool rail = std::min({lx_m, kLeafW_m - lx_m, ly_m}) < kRail_m || kLeafH_m - ly_m < 0.2f;
    const bool pushBar = std::fabs(ly_m - barY_m) < 0.02f && lx_m > 0.12f && lx_m < kLeafW_m - 0.12f;
    if (rail || pushBar) {
        Sample metal;
        metal.colour = kAluminium;
        metal.metalness = 1.0f;
        metal.roughness = pushBar ? 0.25f : 0.35f;
        metal.height_m = pushBar ? 0.03f : -0.01f;
        return metal;
    }
    return glass(ly_m / kLeafH_m, u, v);
}

// A glass curtain wall: one 1.5 x 3.0 m pane per floor, mullions 6 cm wide in the middle of the tile and
// transoms on its top and bottom (flat-topped, so the seam is inside the metal), an opaque darker
// spandrel across the floor slab.
Sample curtainWall(float u, float v) {
    constexpr float kW_m = 1.5f, kH_m = 3.0f, kMullionHalf_m = 0.03f, kSpandrelTop_m = 2.25f;
    const float x_m = u * kW_m, y_m = v * kH_m;
    const float toMullion_m = std::min({std::fabs(x_m - 0.5f * kW_m), y_m, kH_m - y_m});
    if (toMullion_m < kMullionHalf_m || std::fabs(y_m - kSpandrelTop_m) < 0.02f) {
        Sample metal;
        metal.colour = {0.35f, 0.37f, 0.40f};
        metal.metalness = 1.0f;
        metal.roughness = 0.35f;
        metal.height_m = 0.03f;
        return metal;
    }
    if (y_m > kSpandrelTop_m) {
        Sample spandrel = glass(0.9f, u, v);
        for (float& c : spandrel.colour) c *= 0.6f;
        spandrel.roughness = 0.12f;
        return spandrel;
    }
    Sample s = glass(y_m / kSpandrelTop_m, u, v);
    s.occlusion = mix(0.85f, 1.0f, smoothStep(kMullionHalf_m, kMullionHalf_m + 0.05f, toMullion_m));
    return s;
}

constexpr Pattern kOpeningPatterns[] = {
    {"window_casement", Category::UpperWindow, {kCasement.tileW_m, kCasement.tileH_m}, casement},
    {"window_sash", Category::UpperWindow, {kSash.tileW_m, kSash.tileH_m}, sash},
    {"window_modern", Category::UpperWindow, {kModern.tileW_m, kModern.tileH_m}, modern},
    {"shop_window", Category::GroundWindow, {kShop.tileW_m, kShop.tileH_m}, shop},
    {"ground_casement", Category::GroundWindow, {kGroundCasement.tileW_m, kGroundCasement.tileH_m}, groundCasement},
    {"door_wood", Category::Door, {kDoorTileW_m, kDoorTileH_m}, woodDoor},
    {"door_glass", Category::Door, {kDoorTileW_m, kDoorTileH_m}, glassDoor},
    {"glass_curtain", Category::Glass, {1.5f, 3.0f}, curtainWall},
};

}  // namespace

std::span<const Pattern> openingPatterns() noexcept { return kOpeningPatterns; }

}  // namespace cw::materials::detail
