#version 450 core
// The legend panel, drawn 1:1 from its premultiplied-alpha RGBA8 raster (uploaded bottom row
// first) into a viewport that covers the visible part of the panel. Blend with
// (ONE, ONE_MINUS_SRC_ALPHA). Fetched per texel, so no filtering blurs the text.

layout(binding = 0) uniform sampler2D uPanel;
layout(location = 0) uniform ivec2 uPanelOrigin_px;  // lower-left corner of the panel, framebuffer pixels

layout(location = 0) out vec4 outColor;

void main() {
    const ivec2 pixel = ivec2(gl_FragCoord.xy) - uPanelOrigin_px;
    if (any(lessThan(pixel, ivec2(0))) || any(greaterThanEqual(pixel, textureSize(uPanel, 0)))) discard;
    outColor = texelFetch(uPanel, pixel, 0);
}
