#version 450 core
// citywall model mark (render/PhotoView.h): overlay lines over the photo, each segment a quad
// expanded on the CPU to its width, positions in screen pixels from the upper-left corner, y down.

layout(location = 0) in vec2 aScreen_px;
layout(location = 1) in vec3 aColour;
layout(location = 0) uniform vec2 uFramebuffer_px;  // the viewport is the whole framebuffer

out vec3 vColour;

void main() {
    vColour = aColour;
    gl_Position = vec4(2.0 * aScreen_px.x / uFramebuffer_px.x - 1.0, 1.0 - 2.0 * aScreen_px.y / uFramebuffer_px.y, 0.0, 1.0);
}
