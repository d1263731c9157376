#version 450 core
// G-buffer pass: albedo + specular level (RGBA8) and octahedral view-space normal (RG16_SNORM). Abstract surfaces take one colour per draw; textured ones (facades, roofs,
// CAD models) compose their materials per pixel (facades.glsl) and bend the normal by the maps. Compiled with CW_DISCARD for draws that need the landmark clip zones or the
// LOA cross-fade; without it the shader never discards, so the depth test can run early.
// CW_NO_TEXTURES (the effect "textures" off) gives every surface its abstract colour and flat
// normal: the untextured reference the renderer benchmark compares the textured frame time with.
#include "common.glsl"
#include "landmarks.glsl"
#include "facades.glsl"

in vec3 vNormal_view;
in vec3 vTangentU_view;
in vec3 vTangentV_view;
in vec2 vPosition_m;
in vec2 vUv_m;
in float vWindowU;
flat in uint vMaterial;
flat in uint vSurface;

layout(location = 0) out vec4 oAlbedoSpecular;
layout(location = 1) out vec2 oNormal;

#ifdef CW_DISCARD
layout(location = 2) uniform int uDitherMode;     // 0: none, 1: the LOA faded out, 2: the LOA faded in
layout(location = 3) uniform float uLoaBlend;     // 0: only the LOA faded out, 1: only the one faded in
layout(location = 4) uniform int uClip;           // clear the landmark clip zones

float bayer4x4(ivec2 pixel) {
    const float kBayer[16] = float[16](0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0,
                                       3.0, 11.0, 1.0, 9.0, 15.0, 7.0, 13.0, 5.0);
    return (kBayer[(pixel.y & 3) * 4 + (pixel.x & 3)] + 0.5) / 16.0;
}
#endif

// Linear albedo and specular level per material: abstract and readable rather than realistic.
const vec4 kMaterialColour[12] = vec4[12](
    vec4(0.50, 0.47, 0.43, 0.12),   // block: light warm grey
    vec4(0.55, 0.14, 0.09, 0.25),   // landmark: brick red
    vec4(0.85, 0.52, 0.08, 0.45),   // dynamic landmark: gold / orange
    vec4(0.11, 0.11, 0.12, 0.08),   // road: dark grey
    vec4(0.10, 0.24, 0.50, 0.80),   // water: blue
    vec4(0.44, 0.41, 0.37, 0.10),   // cell: a little darker than blocks
    vec4(0.54, 0.52, 0.49, 0.15),   // building
    vec4(0.30, 0.35, 0.27, 0.03),   // ground: green-grey
    // The terrain's ground classes, as the flat areas and the ground plane they replace show them.
    vec4(0.30, 0.35, 0.27, 0.03),   // terrain, open: green-grey
    vec4(0.11, 0.11, 0.12, 0.08),   // terrain, street: asphalt grey
    vec4(0.36, 0.34, 0.31, 0.05),   // terrain under buildings: paved, lighter than streets
    vec4(0.10, 0.24, 0.50, 0.80));  // terrain, water: blue

void main() {
#ifdef CW_DISCARD
    if (uDitherMode != 0) {
        const float threshold = bayer4x4(ivec2(gl_FragCoord.xy));
        if (uDitherMode == 1 ? threshold < uLoaBlend : threshold >= uLoaBlend) discard;
    }
    if (uClip != 0 && clippedMaterial(vMaterial) && insideLandmarkClip(vPosition_m)) discard;
#endif
    // Blocks cut open by a clip zone are drawn double-sided: their inner walls face the viewer.
    vec3 normal_view = normalize(vNormal_view);
#ifdef CW_NO_TEXTURES
    oAlbedoSpecular = kMaterialColour[min(vMaterial, 11u)];
#else
    if (vSurface == kSurfaceAbstract) {
        oAlbedoSpecular = kMaterialColour[min(vMaterial, 11u)];
    } else {
        const Layer layer = surfaceLayer(vSurface, vUv_m, vWindowU);
        oAlbedoSpecular = vec4(layer.albedo.rgb * layer.orm.r, specularLevel(layer.orm));
        const vec3 bent = mat3(normalize(vTangentU_view), normalize(vTangentV_view), normal_view) * layer.normal;
        if (dot(bent, bent) > 1e-8) normal_view = normalize(bent);
    }
#endif
    if (!gl_FrontFacing) normal_view = -normal_view;
    oNormal = octEncode(normal_view);
}
