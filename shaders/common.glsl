// Shared by the natural look's shaders (prepended after the #version line by the renderer):
// linear light, the sky, the sun's soft shadow and the filmic tone curve. Colours given as
// uniforms are sRGB and turned linear here; the picture is written as sRGB.

uniform vec3 u_sun_dir;       // towards the sun, unit
uniform vec3 u_sun_colour;    // linear, times its intensity
uniform vec3 u_sky_zenith;    // linear
uniform vec3 u_sky_horizon;   // linear
uniform vec3 u_ground_bounce; // linear: the light the ground throws back up
uniform float u_exposure;

uniform sampler2DShadow u_shadow_map;
uniform mat4 u_shadow_matrix;  // world to the shadow map's [0, 1]³
uniform int u_shadows;         // 0 off, 1 on
uniform float u_shadow_texel;  // one texel of the map, in its [0, 1] units

// sRGB's encoding, to within 0.007 (two square roots: a software rasteriser runs this for
// every pixel, and pow() costs it many times as much).
vec3 linear_to_srgb(vec3 c) {
    vec3 r = sqrt(clamp(c, 0.0, 1.0));
    return r * (1.14 - 0.14 * r);
}

// Narkowicz's fit of the ACES filmic curve: a soft shoulder instead of clipping.
vec3 filmic(vec3 x) {
    x *= u_exposure;
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec4 output_colour(vec3 linear) { return vec4(linear_to_srgb(filmic(linear)), 1.0); }

// The sky seen along a direction: a gradient from the horizon's haze to the zenith's blue,
// brighter round the sun.
vec3 sky_colour(vec3 dir) {
    float up = clamp(dir.z, 0.0, 1.0);
    vec3 sky = mix(u_sky_horizon, u_sky_zenith, sqrt(up));
    float sun = max(dot(dir, u_sun_dir), 0.0);
    sun *= sun;
    sun *= sun;
    return sky + u_sun_colour * (0.04 * sun * sun);
}

// Hemisphere ambient: the sky above, the ground's bounce below, for a normal n.
vec3 ambient(vec3 n) {
    float k = 0.5 + 0.5 * n.z;
    return mix(u_ground_bounce, 0.5 * (u_sky_zenith + u_sky_horizon), k);
}

// How much of the sun reaches a world point: 1 lit, 0 in shadow. Taps of the hardware's
// 2×2 comparison filter on a ring `spread` texels wide, so the edge is soft (a ground far
// below the flower takes a wide ring: the penumbra grows with the distance to the
// occluder).
// spread 0: one tap (what a disc floret a few pixels across takes).
float sun_visibility(vec3 world, float spread) {
    if (u_shadows == 0) {
        return 1.0;
    }
    vec4 p = u_shadow_matrix * vec4(world, 1.0);
    vec3 q = p.xyz / p.w;
    if (q.x < 0.0 || q.x > 1.0 || q.y < 0.0 || q.y > 1.0 || q.z > 1.0) {
        return 1.0;
    }
    if (spread == 0.0) {
        return texture(u_shadow_map, q);
    }
    float d = spread * u_shadow_texel;
    float s = texture(u_shadow_map, vec3(q.xy + vec2(-d, -0.4 * d), q.z)) +
              texture(u_shadow_map, vec3(q.xy + vec2(0.4 * d, -d), q.z)) +
              texture(u_shadow_map, vec3(q.xy + vec2(-0.4 * d, d), q.z)) +
              texture(u_shadow_map, vec3(q.xy + vec2(d, 0.4 * d), q.z));
    return 0.25 * s;
}
