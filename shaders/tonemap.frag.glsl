#version 450 core
// The HDR lighting result (RGBA16F, linear) to 8-bit sRGB-encoded colour (tonemap.glsl), plus
// the bloom chain's half-size sum (BloomPass::runChain(): one bilinear tap, scaled by
// intensity / levels), which this pass adds instead of a blended full-size pass of its own. Reads
// one texel per pixel, so it can write straight into an eye's viewport of the composed image
// (uOrigin: the viewport's lower-left corner).
#include "tonemap.glsl"

in vec2 vUv;
layout(location = 0) out vec4 oColour;

layout(binding = 0) uniform sampler2D uHdr;
layout(location = 0) uniform ivec2 uOrigin;
layout(location = 1) uniform float uExposure;
layout(binding = 1) uniform sampler2D uBloom;   // bilinear, clamp-to-edge
layout(location = 2) uniform float uBloomScale;

void main() {
    vec3 colour = texelFetch(uHdr, ivec2(gl_FragCoord.xy) - uOrigin, 0).rgb;
    colour += uBloomScale * textureLod(uBloom, vUv, 0.0).rgb;
    oColour = toneMapped(colour * uExposure);
}
