#version 450 core
// Screen-space ambient obscurance at half resolution, in the style of McGuire et al.'s Alchemy AO
// and Scalable Ambient Obscurance with HBAO+'s scale-free falloff: each sample is a real surface
// point Q taken on a screen-space spiral around the pixel's point P; it occludes by the cosine
// between P's normal and Q - P, fading to nothing at radius_view. Geometry farther than the radius
// (a facade in front of the sky, a tower far behind) therefore adds no halo, and the sky never
// occludes. Writes (obscurance, distance_view) for the depth-aware blur, (1, 0) on the sky.
//
// Written for Mesa llvmpipe as much as for GPUs: llvmpipe runs both sides of every branch with
// lanes masked, but leaves a loop once no lane of a pixel block is still in it. So there is no
// early return; the sample count is a uniform (a constant trip count would be unrolled), and
// sky pixels and pixels whose kernel is below a pixel get a trip count of zero, which costs a
// block of them about one masked iteration instead of eight. Constant arrays indexed per pixel
// are slow there too (the pattern and the spiral are computed), and texelFetch is slower than
// textureLod through a nearest, clamp-to-edge sampler, which the pass binds.
#include "common.glsl"

layout(binding = 0) uniform sampler2D uDepth;   // full resolution, D32F reversed Z; nearest sampler
layout(binding = 1) uniform sampler2D uNormal;  // full resolution, RG16_SNORM octahedral view-space normals; nearest

// From the reversed-Z projection P (GLM [column][row]): depth = (P22 z + P32) / -z, so the view
// distance -z = P32 / (depth + P22) (P22 = 0 with an infinite far plane), and a full-resolution
// texel t at distance d lies at xy_view = d * (t * uTexelToView.xy + uTexelToView.zw).
layout(location = 0) uniform vec4 uTexelToView;
layout(location = 1) uniform vec2 uDepthToDistance;   // (P22, P32)
layout(location = 2) uniform float uRadius_view;      // metres
layout(location = 3) uniform float uMaxRadius_px;     // full-resolution pixels, bounds the texture footprint
layout(location = 4) uniform int uSampleCount;
layout(location = 5) uniform ivec2 uFullSize;         // of uDepth and uNormal
layout(location = 6) uniform float uPixelsPerMetreAt1m; // full-resolution pixels per view metre at distance 1

layout(location = 0) out vec2 outAoDistance;

const float kCosineBias = 0.1;  // ignores surfaces within ~6 degrees of P's tangent plane
const float kIntensity = 3.0;

// The samples lie on a golden-angle spiral: each direction is the previous one turned by the
// golden angle, and a sample's radius grows with the square of its index, so the samples crowd
// near the pixel, where contact shadows are (and where a street seen at a grazing angle is only
// a few pixels high).
const float kGoldenAngle = 2.3999632;

// The 3x3 interleaved pattern that rotates the spiral and shifts its radii per pixel: the
// blur's 3x3 box averages its 9 phases away. Deterministic: nothing changes from frame to
// frame, so golden images are stable. (x mod 3 in floats: llvmpipe has no vector integer
// division.)
int interleavePhase(ivec2 pixel) {
    const vec2 residue = floor(fract(vec2(pixel) * (1.0 / 3.0)) * 3.0 + 0.5);
    return int(residue.x + 3.0 * residue.y);
}

float distanceFromDepth(float depth) {
    return uDepthToDistance.y / (depth + uDepthToDistance.x);
}

float depthAt(ivec2 texel, vec2 rcpFullSize) {
    return textureLod(uDepth, (vec2(texel) + 0.5) * rcpFullSize, 0.0).r;
}

vec3 viewPosition(ivec2 texel, float dist) {
    return vec3((vec2(texel) * uTexelToView.xy + uTexelToView.zw) * dist, -dist);
}

void main() {
    const ivec2 halfPixel = ivec2(gl_FragCoord.xy);
    const ivec2 texel = min(halfPixel * 2, uFullSize - 1);

    const vec2 rcpFullSize = 1.0 / vec2(uFullSize);
    const float depth = depthAt(texel, rcpFullSize);
    const bool sky = isSky(depth);
    const float dist = sky ? 1.0 : distanceFromDepth(depth);
    const vec3 p = viewPosition(texel, dist);
    const vec3 n = octDecode(textureLod(uNormal, (vec2(texel) + 0.5) * rcpFullSize, 0.0).xy);

    const float pixelsPerMetre = uPixelsPerMetreAt1m / dist;
    const float radius_px = min(uRadius_view * pixelsPerMetre, uMaxRadius_px);
    // The radius the clamp leaves, in view metres: the falloff then matches what was sampled.
    const float radius_view = radius_px / pixelsPerMetre;
    const float rcpRadius2 = 1.0 / (radius_view * radius_view);
    const float epsilon2 = 1e-6 * radius_view * radius_view;
    // A kernel within one half-resolution pixel sees nothing: such pixels take no samples.
    const int sampleCount = (sky || radius_px < 2.0) ? 0 : uSampleCount;

    const int phase = interleavePhase(halfPixel);
    const float angle = float(phase) * (6.2831853 / 9.0);
    vec2 direction = vec2(cos(angle), sin(angle));
    const mat2 turn = mat2(cos(kGoldenAngle), sin(kGoldenAngle), -sin(kGoldenAngle), cos(kGoldenAngle));
    // Sample i lies 1 + (radius - 1) alpha^2 pixels out, alpha = (i + shift) / count, so never
    // on the pixel itself: s = sqrt(radius - 1) alpha grows by a constant step.
    const float sStep = sqrt(radius_px - 1.0) / float(uSampleCount);
    const float radialPhase = mod(float(phase) * 4.0, 9.0);  // 0, 4, 8, 3, 7, 2, 6, 1, 5
    float s = (radialPhase + 0.5) / 9.0 * sStep;

    float obscurance = 0.0;
    for (int i = 0; i < sampleCount; ++i) {
        const ivec2 sampleTexel = texel + ivec2(round(direction * (1.0 + s * s)));
        direction = turn * direction;
        s += sStep;
        const bool inside = all(greaterThanEqual(sampleTexel, ivec2(0))) && all(lessThan(sampleTexel, uFullSize));
        const float sampleDepth = depthAt(sampleTexel, rcpFullSize);  // clamped to the edge
        const vec3 v = viewPosition(sampleTexel, distanceFromDepth(max(sampleDepth, 1e-30))) - p;
        const float vv = dot(v, v);
        const float cosine = dot(v, n) * inversesqrt(vv + epsilon2);
        const float occlusion = clamp(cosine - kCosineBias, 0.0, 1.0) * clamp(1.0 - vv * rcpRadius2, 0.0, 1.0);
        // Samples off the image or on the sky occlude nothing.
        obscurance += (inside && !isSky(sampleDepth)) ? occlusion : 0.0;
    }
    const float ao = clamp(1.0 - obscurance * (kIntensity / ((1.0 - kCosineBias) * float(uSampleCount))), 0.0, 1.0);
    outAoDistance = sky ? vec2(1.0, 0.0) : vec2(ao, dist);
}
