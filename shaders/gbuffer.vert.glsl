#version 450 core
// G-buffer pass: the scene's vertices unchanged (SceneVertex, 20 bytes), dynamic landmarks scaled
// and displaced, and the material of the draw from an instanced attribute (baseInstance = material).
#include "landmarks.glsl"

layout(location = 0) in vec3 aPosition_m;   // city frame
layout(location = 1) in vec4 aNormal;       // GL_INT_2_10_10_10_REV, normalized
layout(location = 2) in uint aNormalAndFlags;  // the same bytes as an integer: flags in bits 30-31
layout(location = 3) in uint aFeatureId;
layout(location = 4) in uint aMaterial;     // divisor 1, read at baseInstance

layout(location = 0) uniform mat4 uClipFromCity;   // projection * view, from doubles
layout(location = 1) uniform mat3 uViewFromCityNormal;  // rotation part of the view (scale removed)

out vec3 vNormal_view;
out vec2 vPosition_m;  // city xy, for the landmark clip zones
flat out uint vMaterial;
flat out uint vFeatureId;

void main() {
    const vec3 position_m = landmarkPosition(aPosition_m, aFeatureId, aNormalAndFlags >> 30);
    gl_Position = uClipFromCity * vec4(position_m, 1.0);
    vNormal_view = uViewFromCityNormal * aNormal.xyz;
    vPosition_m = position_m.xy;
    vMaterial = aMaterial;
    vFeatureId = aFeatureId;
}
