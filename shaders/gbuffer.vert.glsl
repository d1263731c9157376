#version 450 core
// G-buffer pass: the scene's vertices unchanged (SceneVertex, 36 bytes), dynamic landmarks scaled
// and displaced, and the material of the draw from an instanced attribute (baseInstance = material).
#include "landmarks.glsl"

layout(location = 0) in vec3 aPosition_m;   // city frame
layout(location = 1) in vec4 aNormal;       // GL_INT_2_10_10_10_REV, normalized
layout(location = 2) in uint aNormalAndFlags;  // the same bytes as an integer: flags in bits 30-31
layout(location = 3) in uint aFeatureId;
layout(location = 4) in uint aMaterial;     // divisor 1, read at baseInstance
layout(location = 5) in vec2 aUv_m;         // seed 001 §3: V up (up-slope), U = V x N, metres
layout(location = 6) in float aWindowU;     // window columns on walls
layout(location = 7) in uint aSurface;      // SurfaceKind << 24 | facade or material index

layout(location = 0) uniform mat4 uClipFromCity;   // projection * view, from doubles
layout(location = 1) uniform mat3 uViewFromCityNormal;  // rotation part of the view (scale removed)

out vec3 vNormal_view;
out vec3 vTangentU_view;   // the directions of growing U and V, for normal maps
out vec3 vTangentV_view;
out vec2 vPosition_m;  // city xy, for the landmark clip zones
out vec2 vUv_m;
out float vWindowU;
flat out uint vMaterial;
flat out uint vSurface;

void main() {
    const vec3 position_m = landmarkPosition(aPosition_m, aFeatureId, aNormalAndFlags >> 30);
    gl_Position = uClipFromCity * vec4(position_m, 1.0);
    // The tangent frame by the rule the texture coordinates were made with: V the direction of
    // greatest ascent in the face (north on a flat one), U = V x N (facades.h says why not N x V).
    const vec3 normal = normalize(aNormal.xyz);
    const vec3 ascent = vec3(0.0, 0.0, 1.0) - normal * normal.z;
    const vec3 v = dot(ascent, ascent) > 1e-6 ? normalize(ascent) : vec3(0.0, 1.0, 0.0);
    vNormal_view = uViewFromCityNormal * normal;
    vTangentU_view = uViewFromCityNormal * cross(v, normal);
    vTangentV_view = uViewFromCityNormal * v;
    vPosition_m = position_m.xy;
    vUv_m = aUv_m;
    vWindowU = aWindowU;
    vMaterial = aMaterial;
    vSurface = aSurface;
}
