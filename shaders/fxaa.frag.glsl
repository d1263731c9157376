#version 450 core
// FXAA 3.11 (Timothy Lottes, NVIDIA 2011), the "console" variant: the luma of the pixel's four
// corners (each the mean of the 2x2 texels around it) gives the local edge direction; the pixel
// is replaced by the average of two (or four, when that stays within the corners' luma range)
// bilinear taps along the edge. Pixels whose neighbourhood contrast is below the thresholds are
// returned exactly as they were. Input: sRGB-encoded RGBA8 with the luma of that encoded rgb in
// alpha (tonemap.glsl's toneMapped() writes it), so a tap costs no dot product; output alpha is 1.
//
// Chosen over the PC quality presets for Mesa llvmpipe, which runs both sides of every branch: no edge search, 9 nearest and 4 bilinear taps, where preset 12
// costs about twice as much there. The corners come from nearest taps of the 3x3 neighbourhood
// rather than FXAA's four bilinear corner taps: the same values, and about 15 % faster there
// (texelFetch with a clamp is no faster than a nearest tap there; four gathers of the luma are not
// either).

layout(binding = 0) uniform sampler2D uColorNearest;  // the image, nearest, clamp-to-edge
layout(binding = 1) uniform sampler2D uColorLinear;   // the same image, bilinear, clamp-to-edge
layout(location = 0) uniform vec2 uRcpFrame;          // 1 / the image size in pixels

in vec2 vUv;
layout(location = 0) out vec4 outColor;

const float kEdgeSharpness = 8.0;       // how far the outer taps reach along sharp edges (FXAA default)
const float kEdgeThreshold = 0.125;     // minimum local contrast, relative to the local maximum luma
const float kEdgeThresholdMin = 0.05;   // skips dark regions

void main() {
    const vec2 pos = vUv;
    const vec4 rgbyM = textureLod(uColorNearest, pos, 0.0);
    const float lumaM = rgbyM.a;
    const float lumaN = textureLodOffset(uColorNearest, pos, 0.0, ivec2(0, 1)).a;
    const float lumaS = textureLodOffset(uColorNearest, pos, 0.0, ivec2(0, -1)).a;
    const float lumaE = textureLodOffset(uColorNearest, pos, 0.0, ivec2(1, 0)).a;
    const float lumaW = textureLodOffset(uColorNearest, pos, 0.0, ivec2(-1, 0)).a;
    const float lumaNW = textureLodOffset(uColorNearest, pos, 0.0, ivec2(-1, 1)).a;
    const float lumaNE = textureLodOffset(uColorNearest, pos, 0.0, ivec2(1, 1)).a;
    const float lumaSW = textureLodOffset(uColorNearest, pos, 0.0, ivec2(-1, -1)).a;
    const float lumaSE = textureLodOffset(uColorNearest, pos, 0.0, ivec2(1, -1)).a;
    // The corners (lower case), each the mean luma of the 2x2 texels around it.
    const float lumaNw = 0.25 * (lumaM + lumaN + lumaW + lumaNW);
    const float lumaNe = 0.25 * (lumaM + lumaN + lumaE + lumaNE) + 1.0 / 384.0;
    const float lumaSw = 0.25 * (lumaM + lumaS + lumaW + lumaSW);
    const float lumaSe = 0.25 * (lumaM + lumaS + lumaE + lumaSE);
    const float lumaMax = max(max(lumaNe, lumaSe), max(lumaNw, lumaSw));
    const float lumaMin = min(min(lumaNe, lumaSe), min(lumaNw, lumaSw));
    const bool isFlat = max(lumaMax, lumaM) - min(lumaMin, lumaM) < max(kEdgeThresholdMin, lumaMax * kEdgeThreshold);

    vec3 colour = rgbyM.rgb;
    // Only pixels on an edge take the taps along it (a GPU skips them elsewhere; llvmpipe, which
    // runs both sides of a branch, pays them everywhere).
    if (!isFlat) {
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
        // Alpha of a bilinear tap is the mean luma of its texels, so that of rgbyB is its luma (nearly).
        const float lumaB = rgbyB.a;
        colour = (lumaB < lumaMin || lumaB > lumaMax) ? rgbyA.rgb : rgbyB.rgb;
    }
    outColor = vec4(colour, 1.0);
}
