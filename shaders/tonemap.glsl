// Linear HDR colour to the 8-bit sRGB-encoded output: the ACES fit of Narkowicz (2015) with
// CW_TONEMAP, a clamp without. Shared by the tone-mapping pass and the lighting pass, which tone maps
// its own output when no bloom needs the HDR image in between.

vec3 encodeSrgb(vec3 linear) {
    const vec3 low = linear * 12.92;
    const vec3 high = 1.055 * pow(linear, vec3(1.0 / 2.4)) - 0.055;
    return mix(high, low, lessThanEqual(linear, vec3(0.0031308)));
}

vec3 acesFitted(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

// The output pixel of linear colour `hdr`: sRGB-encoded rgb; alpha 1, or with CW_LUMA_IN_ALPHA (the
// image FXAA reads) the luma of the encoded colour, as FXAA expects it, so FXAA need not compute it
// for each of its taps.
vec4 toneMapped(vec3 hdr) {
#ifdef CW_TONEMAP
    const vec3 encoded = encodeSrgb(acesFitted(hdr));
#else
    const vec3 encoded = encodeSrgb(clamp(hdr, 0.0, 1.0));
#endif
#ifdef CW_LUMA_IN_ALPHA
    return vec4(encoded, dot(encoded, vec3(0.299, 0.587, 0.114)));
#else
    return vec4(encoded, 1.0);
#endif
}
