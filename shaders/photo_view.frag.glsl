#version 450 core
// citywall texture pick and model mark (render/PhotoView.h): the photo under a 2D view transform
// with (uShowQuad) the facade quad's edges and corner handles over it (uMode 0: the main view,
// and with uCrosshair the magnifier), or the quad rectified through its homography (uMode 1: the
// live preview). The photo's bytes are sRGB-encoded and written as they are (no
// GL_FRAMEBUFFER_SRGB).

layout(binding = 0) uniform sampler2D uPhoto;        // texel row 0 is the photo's top row
layout(location = 0) uniform int uMode;
layout(location = 1) uniform float uFramebufferHeight_px;
layout(location = 2) uniform float uScale;           // T_screen_image: screen = image * scale + offset
layout(location = 3) uniform vec2 uOffset_px;        // screen: pixels from the upper-left, y down
layout(location = 4) uniform vec2 uCorners_px[4];    // image pixels, UL UR LR LL; locations 4..7
layout(location = 8) uniform int uActiveCorner;      // -1: none
layout(location = 9) uniform int uCrosshair;
layout(location = 10) uniform vec4 uViewport_px;     // GL x, y (lower left), width, height
layout(location = 11) uniform mat3 uImageFromUnit;   // preview: image = H (u, v, 1), (0, 0) the upper left
layout(location = 14) uniform int uShowQuad;         // 0: no quad, no handles (model mark's overlays instead)

layout(location = 0) out vec4 outColor;

const float kHandleRadius_px = 7.0;
const vec3 kEdgeColour = vec3(1.0, 0.85, 0.1);
const vec3 kHandleColour = vec3(0.2, 0.9, 1.0);
const vec3 kActiveColour = vec3(1.0, 0.25, 0.2);

// Image pixel centres at integers; outside the photo a dark grey.
vec3 photoAt(vec2 image_px) {
    const vec2 size = vec2(textureSize(uPhoto, 0));
    if (any(lessThan(image_px, vec2(-0.5))) || any(greaterThan(image_px, size - 0.5))) return vec3(0.12);
    return texture(uPhoto, (image_px + 0.5) / size).rgb;
}

float segmentDistance(vec2 p, vec2 a, vec2 b) {
    const vec2 ab = b - a;
    const float t = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-9), 0.0, 1.0);
    return length(p - a - t * ab);
}

// The facade quad's edges and its corner handles over `colour` (texture pick).
vec3 withQuad(vec3 colour, vec2 screen_px) {
    vec2 corner_px[4];
    for (int i = 0; i < 4; ++i) corner_px[i] = uCorners_px[i] * uScale + uOffset_px;
    float edge_px = 1e9;
    for (int i = 0; i < 4; ++i) edge_px = min(edge_px, segmentDistance(screen_px, corner_px[i], corner_px[(i + 1) % 4]));
    colour = mix(colour, kEdgeColour, 1.0 - smoothstep(0.5, 1.5, edge_px));
    for (int i = 0; i < 4; ++i) {
        const float ring_px = abs(length(screen_px - corner_px[i]) - kHandleRadius_px);
        colour = mix(colour, i == uActiveCorner ? kActiveColour : kHandleColour, 1.0 - smoothstep(0.75, 1.75, ring_px));
    }
    return colour;
}

void main() {
    if (uMode == 1) {
        vec2 unit = (gl_FragCoord.xy - uViewport_px.xy) / uViewport_px.zw;
        unit.y = 1.0 - unit.y;
        const vec3 image = uImageFromUnit * vec3(unit, 1.0);
        outColor = vec4(photoAt(image.xy / image.z), 1.0);
        return;
    }
    const vec2 screen_px = vec2(gl_FragCoord.x, uFramebufferHeight_px - gl_FragCoord.y);
    vec3 colour = photoAt((screen_px - uOffset_px) / uScale);
    if (uShowQuad != 0) colour = withQuad(colour, screen_px);
    if (uCrosshair != 0) {
        // Through the inset's centre, open around it so the pixel under it stays visible.
        const vec2 centre_px = vec2(uViewport_px.x + 0.5 * uViewport_px.z, uFramebufferHeight_px - uViewport_px.y - 0.5 * uViewport_px.w);
        const vec2 off = abs(screen_px - centre_px);
        if (min(off.x, off.y) < 0.5 && max(off.x, off.y) > 4.0) colour = kActiveColour;
    }
    outColor = vec4(colour, 1.0);
}
