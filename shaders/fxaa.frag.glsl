#version 450 core
// FXAA 3.11 (Timothy Lottes, NVIDIA 2011), the "console" variant: the luma of the pixel's four
// corners (each the mean of the 2x2 texels around it) gives the local edge direction; the pixel
// is replaced by the average of two (or four, when that stays within the corners' luma range)
// bilinear taps along the edge. Pixels whose neighbourhood contrast is below the thresholds are
// returned exactly as they were. Input: sRGB-encoded RGBA8 (luma from perceptual rgb, as FXAA
// expects).
//
// Chosen over the PC quality presets for Mesa llvmpipe, which runs both sides of every branch
// (an early exit saves nothing): no edge search, 9 nearest and 4 bilinear taps, where preset 12
// costs about twice as much there. The corners come from nearest taps of the 3x3 neighbourhood
// rather than FXAA's four bilinear corner taps: the same values, and about 15 % faster there.

layout(binding = 0) uniform sampler2D uColorNearest;  // the image, nearest, clamp-to-edge
layout(binding = 1) uniform sampler2D uColorLinear;   // the same image, bilinear, clamp-to-edge
layout(location = 0) uniform vec2 uRcpFrame;          // 1 / the image size in pixels

in vec2 vUv;
layout(location = 0) out vec4 outColor;

const float kEdgeSharpness = 8.0;       // how far the outer taps reach along sharp edges (FXAA default)
const float kEdgeThreshold = 0.125;     // minimum local contrast, relative to the local maximum luma
const float kEdgeThresholdMin = 0.05;   // skips dark regions

float luma(vec4 color) {
    return dot(color.rgb, vec3(0.299, 0.587, 0.114));
}

void main() {
    const vec2 pos = vUv;
    const vec4 rgbyM = textureLod(uColorNearest, pos, 0.0);
    const float lumaM = luma(rgbyM);
    const float lumaN = luma(textureLodOffset(uColorNearest, pos, 0.0, ivec2(0, 1)));
    const float lumaS = luma(textureLodOffset(uColorNearest, pos, 0.0, ivec2(0, -1)));
    const float lumaE = luma(textureLodOffset(uColorNearest, pos, 0.0, ivec2(1, 0)));
    const float lumaW = luma(textureLodOffset(uColorNearest, pos, 0.0, ivec2(-1, 0)));
    const float lumaNW = luma(textureLodOffset(uColorNearest, pos, 0.0, ivec2(-1, 1)));
    const float lumaNE = luma(textureLodOffset(uColorNearest, pos, 0.0, ivec2(1, 1)));
    const float lumaSW = luma(textureLodOffset(uColorNearest, pos, 0.0, ivec2(-1, -1)));
    const float lumaSE = luma(textureLodOffset(uColorNearest, pos, 0.0, ivec2(1, -1)));
    // The corners (lower case), each the mean luma of the 2x2 texels around it.
    const float lumaNw = 0.25 * (lumaM + lumaN + lumaW + lumaNW);
    const float lumaNe = 0.25 * (lumaM + lumaN + lumaE + lumaNE) + 1.0 / 384.0;
    const float lumaSw = 0.25 * (lumaM + lumaS + lumaW + lumaSW);
    const float lumaSe = 0.25 * (lumaM + lumaS + lumaE + lumaSE);
    const float lumaMax = max(max(lumaNe, lumaSe), max(lumaNw, lumaSw));
    const float lumaMin = min(min(lumaNe, lumaSe), min(lumaNw, lumaSw));
    const bool isFlat = max(lumaMax, lumaM) - min(lumaMin, lumaM) < max(kEdgeThresholdMin, lumaMax * kEdgeThreshold);

    // The direction along the edge: perpendicular to the luma gradient of the four corners.
    const vec2 halfTexel = 0.5 * uRcpFrame;
    const float dirNwMinusSe = lumaNw - lumaSe;
    const float dirNeMinusSw = lumaNe - lumaSw;
    const vec2 dir = vec2(dirNwMinusSe + dirNeMinusSw, dirNwMinusSe - dirNeMinusSw);
    const vec2 dir1 = dir * inversesqrt(max(dot(dir, dir), 1e-20));
    const vec4 rgbyN1 = textureLod(uColorLinear, pos - dir1 * halfTexel, 0.0);
    const vec4 rgbyP1 = textureLod(uColorLinear, pos + dir1 * halfTexel, 0.0);
    // The outer taps reach further along edges close to an axis (up to 4 texels).
    const float dirAbsMinTimesC = max(min(abs(dir1.x), abs(dir1.y)) * kEdgeSharpness, 1e-20);
    const vec2 dir2 = clamp(dir1 / dirAbsMinTimesC, -2.0, 2.0);
    const vec4 rgbyN2 = textureLod(uColorLinear, pos - dir2 * 2.0 * uRcpFrame, 0.0);
    const vec4 rgbyP2 = textureLod(uColorLinear, pos + dir2 * 2.0 * uRcpFrame, 0.0);
    const vec4 rgbyA = (rgbyN1 + rgbyP1) * 0.5;
    const vec4 rgbyB = (rgbyN2 + rgbyP2) * 0.25 + rgbyA * 0.5;
    // The four-tap average when it stays within the corners' luma range, else the two-tap one.
    const float lumaB = luma(rgbyB);
    const vec4 smoothed = (lumaB < lumaMin || lumaB > lumaMax) ? rgbyA : rgbyB;
    outColor = isFlat ? rgbyM : vec4(smoothed.rgb, rgbyM.a);
}
