#version 450 core
// Deferred lighting of one eye into RGBA16F: the sun (Lambert and a little Blinn-Phong by the
// specular level) with cascaded shadows, the sky mirrored by the specular level (with CW_SKY), hemisphere ambient times SSAO, the sky where nothing was
// drawn, and exponential distance fog toward the sky. Effects are compile-time switches
// (CW_SHADOWS with CW_CASCADES, CW_SSAO, CW_SKY, CW_FOG), so what is off costs nothing.
// CW_ONLY_SKY and CW_ONLY_GEOMETRY compile the two halves as programs of their own, drawn where the
// depth test lets them (LightingPass): a software rasterizer runs both sides of the sky's branch in
// every block of pixels, but skips a block the early depth test rejects as a whole.
// CW_TONEMAP_OUTPUT (no bloom needs the HDR image) tone maps here (tonemap.glsl, with its CW_TONEMAP
// and CW_LUMA_IN_ALPHA), into an 8-bit target or straight into an eye's viewport of the composed
// image (uOrigin: its lower-left corner): one full-screen pass less.
#include "common.glsl"
#include "sky.glsl"
#include "tonemap.glsl"

in vec2 vUv;
layout(location = 0) out vec4 oColour;

layout(binding = 0) uniform sampler2D uDepth;
layout(binding = 1) uniform sampler2D uAlbedoSpecular;
layout(binding = 2) uniform sampler2D uNormal;

// The reversed-Z projection as a ray: view x / -z = (ndc.x + zw.x) * xy.x, likewise y.
layout(location = 0) uniform vec4 uRay;
layout(location = 1) uniform mat3 uCityFromView;      // rotation only
layout(location = 2) uniform vec3 uSun_view;          // toward the sun, unit
layout(location = 3) uniform vec3 uUp_view;           // city up, unit
layout(location = 4) uniform vec3 uSun_city;
layout(location = 5) uniform float uNear;             // the projection's near distance, view metres
layout(location = 6) uniform float uFogDensityLog2_perView;  // fog density * log2(e), per view metre
layout(location = 7) uniform ivec2 uOrigin;           // the target viewport's lower-left corner

// The pixel's colour: HDR, or tone mapped with CW_TONEMAP_OUTPUT.
vec4 outputColour(vec3 colour) {
#ifdef CW_TONEMAP_OUTPUT
    return toneMapped(colour);
#else
    return vec4(colour, 1.0);
#endif
}

const vec3 kSunColour = vec3(1.05, 0.98, 0.88);
const vec3 kAmbientSky = vec3(0.30, 0.34, 0.40);
const vec3 kAmbientGround = vec3(0.16, 0.15, 0.13);

#ifdef CW_SSAO
layout(binding = 3) uniform sampler2D uAo;
#endif

#ifdef CW_SHADOWS
layout(binding = 4) uniform sampler2DArrayShadow uShadowMap;
layout(location = 8) uniform vec2 uShadowTexel;                      // 1 / map size
layout(location = 9) uniform float uShadowFadeStart_view;            // view distance where shadows fade out
layout(location = 10) uniform float uShadowFadeEnd_view;
layout(location = 11) uniform float uShadowNormalOffset_view[CW_CASCADES];
layout(location = 16) uniform mat4 uShadowFromView[CW_CASCADES];   // view -> [0,1]^3 of each map

// 1 lit, 0 shadowed: from the first cascade whose map holds the point, one bilinear comparison
// (the hardware's 2x2 PCF: four depth tests blended by the sub-texel position). A loop that
// leaves at the first hit, with the shadow distance in its condition: a software rasterizer, which
// runs both sides of an if, still skips a loop once no pixel of a block needs it.
float sunVisibility(vec3 position_view, vec3 normal_view, float distance_view) {
    const vec2 low = uShadowTexel * 2.0, high = 1.0 - uShadowTexel * 2.0;
    for (int c = 0; c < CW_CASCADES && distance_view < uShadowFadeEnd_view; ++c) {
        const vec3 p = position_view + normal_view * uShadowNormalOffset_view[c];
        const vec3 coord = (uShadowFromView[c] * vec4(p, 1.0)).xyz;
        if (any(lessThan(coord.xy, low)) || any(greaterThan(coord.xy, high)) || coord.z > 1.0) continue;
        const float lit = texture(uShadowMap, vec4(coord.xy, float(c), coord.z));
        return mix(lit, 1.0, smoothstep(uShadowFadeStart_view, uShadowFadeEnd_view, distance_view));
    }
    return 1.0;
}
#endif

// x^48 by squaring: a few multiplies instead of pow's log and exp.
float pow48(float x) {
    const float x2 = x * x, x4 = x2 * x2, x8 = x4 * x4, x16 = x8 * x8;
    return x16 * x16 * x16;
}

void main() {
    const ivec2 pixel = ivec2(gl_FragCoord.xy) - uOrigin;
    const float depth = texelFetch(uDepth, pixel, 0).r;
    // The view ray through the pixel with z = -1, from the projection's scale and off-axis shift
    // (cheaper than the inverse projection per pixel).
    const vec3 ray_view = vec3((vUv * 2.0 - 1.0 + uRay.zw) * uRay.xy, -1.0);
    const float rayLength = length(ray_view);
    const vec3 dir_view = ray_view / rayLength;
#ifndef CW_ONLY_GEOMETRY
#ifndef CW_ONLY_SKY
    if (isSky(depth))
#endif
    {
#ifdef CW_SKY
        oColour = outputColour(skyWithSun(uCityFromView * dir_view, uSun_city));
#else
        oColour = outputColour(kSkyHorizon);
#endif
        return;
    }
#endif
    const vec4 albedoSpecular = texelFetch(uAlbedoSpecular, pixel, 0);
    const vec3 normal_view = octDecode(texelFetch(uNormal, pixel, 0).rg);
    // Reversed Z: depth = near / -z_view.
    const vec3 position_view = ray_view * (uNear / depth);
    const float distance_view = rayLength * (uNear / depth);

    const float nDotL = dot(normal_view, uSun_view);
    float visibility = nDotL > 0.0 ? 1.0 : 0.0;
#ifdef CW_SHADOWS
    if (nDotL > 0.0) visibility = sunVisibility(position_view, normal_view, distance_view);
#endif
    const float sun = max(nDotL, 0.0) * visibility;
    const vec3 halfway = normalize(uSun_view - dir_view);
    const float specular = albedoSpecular.a * pow48(max(dot(normal_view, halfway), 0.0)) * visibility;

    const float hemisphere = 0.5 + 0.5 * dot(normal_view, uUp_view);
    vec3 ambient = mix(kAmbientGround, kAmbientSky, hemisphere);
#ifdef CW_SSAO
    ambient *= texture(uAo, vUv).r;
#endif
    vec3 colour = albedoSpecular.rgb * (ambient + kSunColour * sun) + kSunColour * specular;
#ifdef CW_SKY
    // The environment: the sky mirrored in glossy surfaces (windows, water, wet tiles), stronger at
    // grazing angles (Schlick's Fresnel), by the specular level the G-buffer holds.
    const vec3 reflected_city = uCityFromView * reflect(dir_view, normal_view);
    const float grazing = 1.0 - max(dot(normal_view, -dir_view), 0.0);
    const float grazing2 = grazing * grazing;
    const float fresnel = albedoSpecular.a * (0.25 + 0.75 * grazing2 * grazing2 * grazing);
    colour += skyGradient(reflected_city) * fresnel * (reflected_city.z > 0.0 ? 1.0 : 0.3);
#endif

#ifdef CW_FOG
    const float fog = 1.0 - exp2(-uFogDensityLog2_perView * distance_view);
#ifdef CW_SKY
    const vec3 fogColour = skyGradient(uCityFromView * dir_view);
#else
    const vec3 fogColour = kSkyHorizon;
#endif
    colour = mix(colour, fogColour, fog);
#endif
    oColour = outputColour(colour);
}
