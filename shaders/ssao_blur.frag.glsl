#version 450 core
// One axis of the depth-aware blur of the half-resolution obscurance (define SSAO_BLUR_VERTICAL
// for the second): a 3-tap box, so the separable pair averages the 9 phases of the SSAO's 3x3
// rotation pattern with equal weights and removes the pattern. A neighbour whose distance
// differs from the centre's by more than 1/kEdgeSharpness of it (a facade against the sky or a
// street far below) does not count, so occlusion does not bleed across silhouettes. Input and
// output are (obscurance, distance_view); distance 0 marks the sky, which stays 1.
//
// For llvmpipe (see ssao.frag.glsl): textureLodOffset through a nearest, clamp-to-edge sampler
// rather than texelFetch (and no border clamping in the shader), and no branch or loop: even a
// loop that sky pixels skip costs more than the two taps it saves.

layout(binding = 0) uniform sampler2D uAoDistance;  // RG32F, half resolution; nearest sampler
layout(location = 0) uniform vec2 uRcpSize;         // 1 / the size of uAoDistance

layout(location = 0) out vec2 outAoDistance;

#ifdef SSAO_BLUR_VERTICAL
const ivec2 kStep = ivec2(0, 1);
#else
const ivec2 kStep = ivec2(1, 0);
#endif
const float kEdgeSharpness = 4.0;

float weightOf(float tapDistance, float centreDistance, float rcpTolerance) {
    return max(0.0, 1.0 - abs(tapDistance - centreDistance) * rcpTolerance);
}

void main() {
    const vec2 uv = gl_FragCoord.xy * uRcpSize;
    const vec2 centre = textureLod(uAoDistance, uv, 0.0).rg;
    const vec2 before = textureLodOffset(uAoDistance, uv, 0.0, -kStep).rg;
    const vec2 after = textureLodOffset(uAoDistance, uv, 0.0, kStep).rg;
    // A sky centre (distance 0) makes the factor infinite and the weights meaningless; its
    // result is replaced below.
    const float rcpTolerance = kEdgeSharpness / centre.g;
    const float weightBefore = weightOf(before.g, centre.g, rcpTolerance);
    const float weightAfter = weightOf(after.g, centre.g, rcpTolerance);
    const float ao = (centre.r + before.r * weightBefore + after.r * weightAfter) / (1.0 + weightBefore + weightAfter);
    outAoDistance = vec2(centre.g <= 0.0 ? 1.0 : ao, centre.g);
}
