#version 450 core
// The overlay lines' colour, written as it is (like the photo, no GL_FRAMEBUFFER_SRGB).

in vec3 vColour;
layout(location = 0) out vec4 outColor;

void main() { outColor = vec4(vColour, 1.0); }
