#version 450 core
// Shadow pass: depth only. With CW_CLIP the blocks inside enlarged landmarks' clip zones cast no
// shadow, as they are not drawn either.
#ifdef CW_CLIP
#include "landmarks.glsl"
#endif

in vec2 vPosition_m;
flat in uint vMaterial;

void main() {
#ifdef CW_CLIP
    if (clippedMaterial(vMaterial) && insideLandmarkClip(vPosition_m)) discard;
#endif
}
