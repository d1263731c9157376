#version 450 core
// One step down the bloom chain (BloomPass): the 13-tap filter of Jimenez 2014 ("Next generation
// post processing in Call of Duty: Advanced Warfare", SIGGRAPH): five overlapping 2x2 boxes
// (weights 0.5 for the inner one, 0.125 for each corner one) from bilinear taps at 0, 1 and 2
// source texels, so a half-size target gets no aliasing from bright pixels that a plain 2x2 box
// would drop or keep depending on their parity. The weights sum to 1: the mean is preserved.
//
// With CW_BLOOM_PREFILTER (the first step, reading the HDR lighting result) it takes Jimenez's
// cheaper 4-tap box instead (see main()) and thresholds the result with a soft knee: nothing below
// threshold - knee, a quadratic ramp up to threshold + knee, then everything above the threshold.
// No Karis average: it would weigh a lone glinting pixel (a window or a wave catching the sun) down
// to nothing, and those are what should glow. Instead every input is clamped to kMaxRadiance
// (NaN to black), so no single pixel can flood the screen.
in vec2 vUv;
layout(location = 0) out vec4 oColour;

layout(binding = 0) uniform sampler2D uSource;       // bilinear, clamp-to-edge
layout(location = 0) uniform vec2 uSourceTexel;      // 1 / the source size in texels
#ifdef CW_BLOOM_PREFILTER
// (threshold, threshold - knee, 2 knee, 0.25 / knee): linear radiance.
layout(location = 1) uniform vec4 uThreshold;

const float kMaxRadiance = 64.0;  // three times the sun's disc (20): glints stay bounded

vec3 sanitized(vec3 c) {
    return any(isnan(c)) ? vec3(0.0) : min(c, vec3(kMaxRadiance));
}

vec3 softThreshold(vec3 c) {
    const float brightness = max(c.r, max(c.g, c.b));
    const float ramp = clamp(brightness - uThreshold.y, 0.0, uThreshold.z);
    const float soft = ramp * ramp * uThreshold.w;
    return c * (max(soft, brightness - uThreshold.x) / max(brightness, 1e-4));
}
#endif

vec3 tap(vec2 offset_texels) {
    const vec3 c = textureLod(uSource, vUv + offset_texels * uSourceTexel, 0.0).rgb;
#ifdef CW_BLOOM_PREFILTER
    return sanitized(c);
#else
    return c;
#endif
}

vec3 box(vec3 a, vec3 b, vec3 c, vec3 d) { return 0.25 * (a + b + c + d); }

void main() {
#ifdef CW_BLOOM_PREFILTER
    // The first step reads the full-size image, where 13 taps per texel cost more on llvmpipe than
    // the rest of the chain (about 25 ms of 75 per 1920x1080 stereo frame): the 4-tap box (each
    // bilinear tap the mean of a 2x2 box, together a 4x4 footprint).
    const vec3 colour = box(tap(vec2(-1.0, -1.0)), tap(vec2(1.0, -1.0)), tap(vec2(-1.0, 1.0)), tap(vec2(1.0, 1.0)));
    oColour = vec4(softThreshold(colour), 0.0);
#else
    const vec3 a = tap(vec2(-2.0, 2.0)), b = tap(vec2(0.0, 2.0)), c = tap(vec2(2.0, 2.0));
    const vec3 d = tap(vec2(-2.0, 0.0)), e = tap(vec2(0.0, 0.0)), f = tap(vec2(2.0, 0.0));
    const vec3 g = tap(vec2(-2.0, -2.0)), h = tap(vec2(0.0, -2.0)), i = tap(vec2(2.0, -2.0));
    const vec3 j = tap(vec2(-1.0, 1.0)), k = tap(vec2(1.0, 1.0));
    const vec3 l = tap(vec2(-1.0, -1.0)), m = tap(vec2(1.0, -1.0));
    const vec3 colour = 0.5 * box(j, k, l, m) + 0.125 * (box(a, b, d, e) + box(b, c, e, f) + box(d, e, g, h) + box(e, f, h, i));
    oColour = vec4(colour, 0.0);
#endif
}
