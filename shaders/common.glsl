// Shared by every pass: G-buffer encodings and the depth convention.
//
// Depth is reversed Z with an infinite far plane and glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE):
// depth = near / -z_view, 1 at the near plane, 0 at infinity; 0 is also the clear value (sky).

// Octahedral encoding of a unit vector into [-1, 1]^2 (Cigolle et al. 2014), stored in RG16_SNORM.
vec2 octEncode(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 folded = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    return n.z >= 0.0 ? n.xy : folded;
}

vec3 octDecode(vec2 e) {
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.x += n.x >= 0.0 ? -t : t;
    n.y += n.y >= 0.0 ? -t : t;
    return normalize(n);
}

// The view-space position of a pixel from its depth, with the inverse of the reversed-Z projection.
vec3 viewPositionFromDepth(vec2 uv, float depth, mat4 inverseProjection) {
    vec4 view = inverseProjection * vec4(uv * 2.0 - 1.0, depth, 1.0);
    return view.xyz / view.w;
}

// True for pixels no geometry covered (the sky).
bool isSky(float depth) {
    return depth <= 0.0;
}
