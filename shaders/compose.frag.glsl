#version 450 core
// The red-cyan anaglyph of two eye images (8-bit, sRGB-encoded): Dubois' least-squares matrices
// on linear colour, clamped, encoded again.
in vec2 vUv;
layout(location = 0) out vec4 oColour;

layout(binding = 0) uniform sampler2D uLeft;
layout(binding = 1) uniform sampler2D uRight;
layout(location = 0) uniform mat3 uDuboisLeft;
layout(location = 1) uniform mat3 uDuboisRight;

vec3 decodeSrgb(vec3 encoded) {
    const vec3 low = encoded / 12.92;
    const vec3 high = pow((encoded + 0.055) / 1.055, vec3(2.4));
    return mix(high, low, lessThanEqual(encoded, vec3(0.04045)));
}

vec3 encodeSrgb(vec3 linear) {
    const vec3 low = linear * 12.92;
    const vec3 high = 1.055 * pow(linear, vec3(1.0 / 2.4)) - 0.055;
    return mix(high, low, lessThanEqual(linear, vec3(0.0031308)));
}

void main() {
    const ivec2 pixel = ivec2(gl_FragCoord.xy);
    const vec3 left = decodeSrgb(texelFetch(uLeft, pixel, 0).rgb);
    const vec3 right = decodeSrgb(texelFetch(uRight, pixel, 0).rgb);
    const vec3 anaglyph = clamp(uDuboisLeft * left + uDuboisRight * right, 0.0, 1.0);
    oColour = vec4(encodeSrgb(anaglyph), 1.0);
}
