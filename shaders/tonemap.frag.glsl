#version 450 core
// HDR (RGBA16F, linear) to 8-bit sRGB-encoded colour: the ACES fit of Narkowicz (2015) with
// CW_TONEMAP, a clamp without. Reads one texel per pixel, so it can write straight into an eye's
// viewport of the composed image (uOrigin: the viewport's lower-left corner).
in vec2 vUv;
layout(location = 0) out vec4 oColour;

layout(binding = 0) uniform sampler2D uHdr;
layout(location = 0) uniform ivec2 uOrigin;
layout(location = 1) uniform float uExposure;

vec3 encodeSrgb(vec3 linear) {
    const vec3 low = linear * 12.92;
    const vec3 high = 1.055 * pow(linear, vec3(1.0 / 2.4)) - 0.055;
    return mix(high, low, lessThanEqual(linear, vec3(0.0031308)));
}

vec3 acesFitted(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

void main() {
    vec3 colour = texelFetch(uHdr, ivec2(gl_FragCoord.xy) - uOrigin, 0).rgb * uExposure;
#ifdef CW_TONEMAP
    colour = acesFitted(colour);
#else
    colour = clamp(colour, 0.0, 1.0);
#endif
    oColour = vec4(encodeSrgb(colour), 1.0);
}
