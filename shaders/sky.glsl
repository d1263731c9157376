// The sky of the lighting pass, and the colour fog fades to. Linear colour; city frame (z up).
// Branch-free: a software rasterizer runs both sides of a branch anyway.

const vec3 kSkyHorizon = vec3(0.62, 0.72, 0.84);
const vec3 kSkyZenith = vec3(0.18, 0.36, 0.72);
const vec3 kSkyBelow = vec3(0.42, 0.45, 0.47);   // below the horizon, seen past the ground's edge
const vec3 kSunDisc = vec3(20.0, 18.0, 15.0);

// The sky gradient toward the unit direction dir_city (no sun): also the fog colour.
vec3 skyGradient(vec3 dir_city) {
    const float up = dir_city.z;
    const vec3 above = mix(kSkyHorizon, kSkyZenith, sqrt(max(up, 0.0)));
    const vec3 below = mix(kSkyHorizon, kSkyBelow, min(-up * 4.0, 1.0));
    return up >= 0.0 ? above : below;
}

// The sky with the sun's disc (about 1.1 degrees across) and a soft glow around it.
vec3 skyWithSun(vec3 dir_city, vec3 sun_city) {
    const float c = max(dot(dir_city, sun_city), 0.0), c2 = c * c, c4 = c2 * c2, c8 = c4 * c4, c16 = c8 * c8;
    const vec3 sky = skyGradient(dir_city) + vec3(1.0, 0.85, 0.6) * (0.25 * c16 * c16 * c16);  // glow: cos^48
    return mix(sky, kSunDisc, step(0.99995, c));
}
