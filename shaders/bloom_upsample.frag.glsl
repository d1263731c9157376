#version 450 core
// One step up the bloom chain (BloomPass), drawn with additive blending (GL_ONE, GL_ONE) onto the
// next larger level: four bilinear taps half a source texel off diagonally, each the mean of a
// 2x2 box, together the 3x3 tent (1 2 1 / 2 4 2 / 1 2 1, / 16) that Jimenez 2014 pairs with the
// 13-tap downsample, exactly at texel centres and a little tighter between them. Nine taps one
// texel apart cost 9 ms more per stereo 1920x1080 frame on llvmpipe, for a frame that differed
// by at most 2 (sum of rgb) with the sun in view. Each level thus ends up holding itself plus
// everything blurrier, and the largest one the sum of all.
//
// With CW_BLOOM_COMPOSITE (the last step, onto the full-size HDR image) it takes one bilinear tap
// instead: the half-size source is already smooth, and nine taps per full-size pixel would cost
// more on llvmpipe than the whole chain. uScale then holds intensity / levels, so the light added
// is `intensity` times the thresholded light, whatever the number of levels.
in vec2 vUv;
layout(location = 0) out vec4 oColour;

layout(binding = 0) uniform sampler2D uSource;       // bilinear, clamp-to-edge
layout(location = 0) uniform vec2 uSourceTexel;      // 1 / the source size in texels
layout(location = 1) uniform float uScale;

vec3 tap(vec2 offset_texels) { return textureLod(uSource, vUv + offset_texels * uSourceTexel, 0.0).rgb; }

void main() {
#ifdef CW_BLOOM_COMPOSITE
    const vec3 colour = tap(vec2(0.0));
#else
    const vec3 colour = 0.25 * (tap(vec2(-0.5, -0.5)) + tap(vec2(0.5, -0.5)) + tap(vec2(-0.5, 0.5)) + tap(vec2(0.5, 0.5)));
#endif
    // Alpha 0: the blend leaves the target's alpha as it was.
    oColour = vec4(uScale * colour, 0.0);
}
