// Materials and procedural facades (seed 001 §3, §5), per pixel: a wall material, and over it the
// window and door tiles of the facade's floors, composed by the tiles' alpha. Geometry is never
// split: which tile a pixel shows follows from its texture coordinates (V metres above the base,
// windowU in window columns) and the facade's floor layout, so a whole city's hundreds of
// materials cost three texture arrays and a few table lookups.
//
// The tables are std430 mirrors of render::detail::GpuMaterial (GpuMaterials.h: the scene's
// material with its normal and ORM maps combined into one detail layer) and scene::SceneFacade.
//
// CW_FAR_FIELD compiles the variant for geometry so far that a window is a few pixels (Renderer
// draws it as a range of its own): the opening tiles' mean colours instead of their fetch, and no
// detail maps.

struct GpuMaterial {
    ivec4 layersCategory;   // albedo layer, detail layer (-1: none), unused, category
    vec4 size_m;            // xy: one repeat, zw: the ORM map's mean roughness and metalness
    vec4 tint;              // rgb: tint, a: the ORM map's mean occlusion
    vec4 openingBox;        // s0, t0, s1, t1: where the albedo's alpha is above zero
    vec4 openingMean;       // the tile inside its box: linear tinted rgb, a: mean alpha
};

struct SceneFacade {
    uvec4 materialsDoor;    // xyz: two 16-bit material indices each (wall, ground window | upper window,
                            // door | roof, glass), w: the door's window column
    vec4 floors_m;          // ground floor height, upper floor height, wall top
};

layout(std430, binding = 2) readonly buffer MaterialTable { GpuMaterial uMaterials[]; };
layout(std430, binding = 3) readonly buffer FacadeTable { SceneFacade uFacades[]; };
layout(binding = 8) uniform sampler2DArray uAlbedoMaps;   // sRGB: read as linear
layout(binding = 9) uniform sampler2DArray uDetailMaps;

const uint kSurfaceAbstract = 0u;
const uint kSurfaceWall = 1u;
const uint kSurfacePartyWall = 2u;
const uint kSurfaceRoof = 3u;
const uint kSurfaceTextured = 4u;
const uint kNoMaterial = 0xffffu;

// What one material gives a pixel.
struct Layer {
    vec4 albedo;        // linear, alpha: the tile's mask
    vec3 normal;        // tangent space
    vec3 orm;           // occlusion, roughness, metalness
};

// Where a pixel covers more texels than this (squared, along its longer axis), a normal map's relief
// and an ORM map's variation are below the pixel: the material's mean roughness and metalness
// stand in, and only the albedo is fetched. That is most of a city seen from above the street.
const float kDetailTexels2 = 3.0 * 3.0;

// One material at `uv` (in its repeats) with explicit gradients, so tiles restarted by fract()
// keep the mip level of the continuous coordinate and show no seam.
Layer sampleMaterial(GpuMaterial m, vec2 uv, vec2 dUvdx, vec2 dUvdy) {
    Layer layer;
    layer.albedo = textureGrad(uAlbedoMaps, vec3(uv, float(m.layersCategory.x)), dUvdx, dUvdy) * vec4(m.tint.rgb, 1.0);
    layer.normal = vec3(0.0, 0.0, 1.0);
    layer.orm = vec3(m.tint.a, m.size_m.zw);
#ifndef CW_FAR_FIELD
    const float layerSize = float(textureSize(uAlbedoMaps, 0).x);
    if (max(dot(dUvdx, dUvdx), dot(dUvdy, dUvdy)) * layerSize * layerSize < kDetailTexels2) {
        if (m.layersCategory.y >= 0) {
            const vec4 detail = textureGrad(uDetailMaps, vec3(uv, float(m.layersCategory.y)), dUvdx, dUvdy);
            const vec2 slope = detail.xy * 2.0 - 1.0;
            layer.normal = vec3(slope, sqrt(max(1.0 - dot(slope, slope), 0.0)));
            layer.orm = vec3(detail.a, detail.b, m.size_m.w);
        }
    }
#endif
    return layer;
}

uint facadeMaterial(SceneFacade facade, uint category) {
    const uint pair = facade.materialsDoor[category >> 1];
    return (category & 1u) == 0u ? pair & 0xffffu : pair >> 16;
}

Layer over(Layer base, Layer top) {
    const float a = top.albedo.a;
    Layer result;
    result.albedo = vec4(mix(base.albedo.rgb, top.albedo.rgb, a), 1.0);
    result.normal = mix(base.normal, top.normal, a);
    result.orm = mix(base.orm, top.orm, a);
    return result;
}

// A surface whose style names no material for it (a library may leave a category empty): plain
// light plaster, never a lookup past the material table.
Layer plainLayer() {
    Layer layer;
    layer.albedo = vec4(0.54, 0.52, 0.49, 1.0);
    layer.normal = vec3(0.0, 0.0, 1.0);
    layer.orm = vec3(1.0, 0.8, 0.0);
    return layer;
}

// The window or door tile over a wall pixel, if its floor has one: the ground floor has the door
// in its column and ground windows elsewhere, each full upper floor below the wall top its
// windows, and what remains (an attic, a floor cut short) the wall alone. `tileUv` and `tileScale`
// (the tile's repeats per window column and per metre up the wall) are set where it returns a
// material other than kNoMaterial.
uint facadeOpening(SceneFacade facade, vec2 uv_m, float windowU, out vec2 tileUv, out vec2 tileScale) {
    const float groundFloor_m = facade.floors_m.x, floor_m = facade.floors_m.y, wallTop_m = facade.floors_m.z;
    tileUv = vec2(fract(windowU), 0.0);
    tileScale = vec2(1.0, 1.0 / groundFloor_m);
    if (uv_m.y < groundFloor_m) {
        const uint doorMaterial = facadeMaterial(facade, 3u);
        if (uint(floor(windowU)) != facade.materialsDoor.w || doorMaterial == kNoMaterial) {
            tileUv.y = uv_m.y / groundFloor_m;
            return facadeMaterial(facade, 1u);
        }
        // The door keeps its own width in the middle of its column (about a window wide): wall
        // on both sides of it, and above it.
        const uint window = facadeMaterial(facade, 2u);
        const float columnWidth_m = window != kNoMaterial ? uMaterials[window].size_m.x : 2.5;
        const vec2 doorSize_m = uMaterials[doorMaterial].size_m.xy;
        const float widen = columnWidth_m / doorSize_m.x;
        tileUv = vec2((tileUv.x - 0.5) * widen + 0.5, uv_m.y / doorSize_m.y);
        tileScale = vec2(widen, 1.0 / doorSize_m.y);
        return tileUv.x < 0.0 || tileUv.x > 1.0 || tileUv.y > 1.0 ? kNoMaterial : doorMaterial;
    }
    const float above_m = uv_m.y - groundFloor_m;
    const float level = floor(above_m / floor_m);
    tileUv.y = above_m / floor_m - level;
    tileScale.y = 1.0 / floor_m;
    return groundFloor_m + (level + 1.0) * floor_m <= wallTop_m + 0.01 ? facadeMaterial(facade, 2u) : kNoMaterial;
}

// The layer of a textured surface (not Abstract): one base material (the wall's, the roof's or a
// CAD model's own) and over a wall's floors its window or door tile. Each is fetched at one place
// only: software rasterizers (llvmpipe) run every branch of a shader under a lane mask, so the cost
// of a pixel is all the fetches written, taken or not; a GPU is spared the divergence. The
// gradients are taken first, before any branch of this function.
Layer surfaceLayer(uint surface, vec2 uv_m, float windowU) {
    const uint kind = surface >> 24, index = surface & 0xffffffu;
    const vec2 dUvdx_m = dFdx(uv_m), dUvdy_m = dFdy(uv_m);
    const vec2 dWindowdx = vec2(dFdx(windowU), dUvdx_m.y), dWindowdy = vec2(dFdy(windowU), dUvdy_m.y);
    const bool textured = kind == kSurfaceTextured;
    const SceneFacade facade = uFacades[textured ? 0u : index];
    uint base = index;
    if (!textured) {
        // A roof without a roof material wears the wall's, without openings.
        const uint roof = kind == kSurfaceRoof ? facadeMaterial(facade, 4u) : kNoMaterial;
        base = roof != kNoMaterial ? roof : facadeMaterial(facade, 0u);
    }
    const bool plain = base == kNoMaterial;
    const GpuMaterial material = uMaterials[plain ? 0u : base];
    // Facade materials tile by their real size; layers are stored as images are, top row first,
    // so t = 0 is an image's top: up the wall (V) is down the image (-t), which keeps windows
    // upright and normal maps' green (image up) pointing up the wall. CAD models bring their own.
    // The gradients scale with the coordinates: derivatives are taken of interpolated inputs only,
    // never of values read from a table, which a quad's helper lanes need not load.
    const vec2 scale = textured ? vec2(1.0) : vec2(1.0, -1.0) / material.size_m.xy;
    if (plain) return plainLayer();
    const Layer layer = sampleMaterial(material, uv_m * scale, dUvdx_m * scale, dUvdy_m * scale);
    if (kind != kSurfaceWall) return layer;

    vec2 tileUv, tileScale;
    const uint tile = facadeOpening(facade, uv_m, windowU, tileUv, tileScale);
    if (tile == kNoMaterial) return layer;
    const GpuMaterial opening = uMaterials[tile];
    // Tiles run up the wall from their bottom row (as the base material).
    tileUv.y = 1.0 - tileUv.y;
    tileScale.y = -tileScale.y;
    // Most of a window tile is the wall around the opening: compose the tile only where it is not clear.
    const vec4 box = opening.openingBox;
    if (any(lessThan(tileUv, box.xy)) || any(greaterThan(tileUv, box.zw))) return layer;
#ifdef CW_FAR_FIELD
    Layer mean;
    mean.albedo = opening.openingMean;
    mean.normal = vec3(0.0, 0.0, 1.0);
    mean.orm = vec3(opening.tint.a, opening.size_m.zw);
    return over(layer, mean);
#else
    return over(layer, sampleMaterial(opening, tileUv, dWindowdx * tileScale, dWindowdy * tileScale));
#endif
}

// The G-buffer's specular level from a roughness: glossy glass and metal high, rough brick low
// (the lighting pass scales its highlight and sky reflection by it).
float specularLevel(vec3 orm) {
    const float gloss = 1.0 - clamp(orm.g, 0.0, 1.0);
    return mix(0.02 + 0.6 * gloss * gloss, 0.9 * gloss, clamp(orm.b, 0.0, 1.0));
}
