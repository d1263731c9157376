#version 450 core
// Shadow pass: depth of the scene in one cascade's light clip space, with dynamic landmarks
// transformed as in the G-buffer pass.
#include "landmarks.glsl"

layout(location = 0) in vec3 aPosition_m;
layout(location = 2) in uint aNormalAndFlags;
layout(location = 3) in uint aFeatureId;
layout(location = 4) in uint aMaterial;

layout(location = 0) uniform mat4 uLightClipFromCity;

out vec2 vPosition_m;
flat out uint vMaterial;

void main() {
    const vec3 position_m = landmarkPosition(aPosition_m, aFeatureId, aNormalAndFlags >> 30);
    gl_Position = uLightClipFromCity * vec4(position_m, 1.0);
    vPosition_m = position_m.xy;
    vMaterial = aMaterial;
}
