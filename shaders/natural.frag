// The natural look (common.glsl comes first): petals with a colour map, veins, a velvety
// matte finish and light that glows through them; solids (seeds, stem, receptacle,
// obstacles); and the ground fading into the haze. Lit by the sun with its soft shadow
// and by the sky's hemisphere.
in vec3 v_world;
in vec3 v_normal;
in vec2 v_param;
in float v_occlusion;
flat in int v_petal;

uniform vec3 u_eye;
uniform int u_material;  // 0 petal, 1 solid, 2 ground

// Petals (sRGB colours).
uniform vec3 u_petal_base, u_petal_middle, u_petal_tip, u_petal_margin, u_petal_eye;
uniform float u_eye_size, u_margin_width, u_vein_contrast, u_translucency, u_back_paler;
uniform float u_hue_variation;
uniform int u_variation_seed;
uniform sampler2D u_veins;  // vein strength over (t, s)

// Solids and the ground.
uniform vec3 u_albedo;  // sRGB
uniform vec3 u_focus;   // the flower's centre: the ground fades with distance from it
uniform float u_haze_near, u_haze_far;

out vec4 frag_colour;

float hash(int n) {
    uint x = uint(n) * 747796405u + 2891336453u;
    x = ((x >> ((x >> 28u) + 4u)) ^ x) * 277803737u;
    x = (x >> 22u) ^ x;
    return float(x & 0xffffu) / 65535.0;
}

// Turns a colour's hue by `turn` (a fraction of the full circle) about the grey axis.
vec3 hue_turn(vec3 c, float turn) {
    float a = 6.2831853 * turn;
    vec3 k = vec3(0.57735);
    return c * cos(a) + cross(k, c) * sin(a) + k * dot(k, c) * (1.0 - cos(a));
}

float value_noise(vec2 p) {
    vec2 i = floor(p), f = fract(p);
    vec2 u = f * f * (3.0 - 2.0 * f);
    float a = fract(sin(dot(i, vec2(127.1, 311.7))) * 43758.5453);
    float b = fract(sin(dot(i + vec2(1, 0), vec2(127.1, 311.7))) * 43758.5453);
    float c = fract(sin(dot(i + vec2(0, 1), vec2(127.1, 311.7))) * 43758.5453);
    float d = fract(sin(dot(i + vec2(1, 1), vec2(127.1, 311.7))) * 43758.5453);
    return mix(mix(a, b, u.x), mix(c, d, u.x), u.y);
}

vec3 petal_albedo(vec2 st, bool outer) {
    float s = st.x, across = abs(2.0 * st.y - 1.0);
    vec3 c = mix(u_petal_base, u_petal_middle, smoothstep(0.0, 0.5, s));
    c = mix(c, u_petal_tip, smoothstep(0.5, 1.0, s));
    float margin = max(smoothstep(1.0 - 2.0 * u_margin_width, 1.0, across),
                       smoothstep(1.0 - u_margin_width, 1.0, s));
    c = mix(c, u_petal_margin, margin);
    if (u_eye_size > 0.0) {
        c = mix(u_petal_eye, c, smoothstep(0.6 * u_eye_size, u_eye_size, s));
    }
    c = srgb_to_linear(c);
    // No two petals alike: a seeded turn of hue and a little lighter or darker.
    float h = hash(v_petal * 7919 + u_variation_seed);
    float g = hash(v_petal * 104729 + u_variation_seed + 1);
    c = max(hue_turn(c, (h - 0.5) * 2.0 * u_hue_variation), vec3(0.0)) *
        (1.0 + 0.6 * u_hue_variation * (g - 0.5) * 4.0);
    // Veins: deeper, more saturated lines (the pigment is denser over them).
    float vein = texture(u_veins, vec2(st.y, st.x)).r * u_vein_contrast;
    c = mix(c, c * c * 0.9, vein);
    if (outer) {
        c = mix(c, vec3(dot(c, vec3(0.2126, 0.7152, 0.0722))) * 1.1 + 0.05, u_back_paler);
    }
    return c;
}

void main() {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_eye - v_world);
    bool outer = dot(n, v) < 0.0;
    if (outer) {
        n = -n;  // two-sided: shade the side we see
    }
    vec3 l = u_sun_dir;
    if (u_material == 2) {  // the ground
        // Wide taps twice over: the flower is far above, its shadow soft.
        float sun = 0.25 * (sun_visibility(v_world, 24.0) + sun_visibility(v_world, 16.0) +
                            sun_visibility(v_world, 10.0) + sun_visibility(v_world, 5.0));
        vec2 p = v_world.xy;
        // Leaves and soil out of focus: broad blotches, lighter and darker, some browner.
        float pattern = 0.6 * value_noise(p * 0.12) + 0.4 * value_noise(p * 0.37 + 17.0);
        float soil = smoothstep(0.45, 0.8, value_noise(p * 0.08 + 41.0));
        vec3 albedo = mix(srgb_to_linear(u_albedo), srgb_to_linear(vec3(0.30, 0.24, 0.16)), soil) *
                      (0.45 + 1.1 * pattern);
        vec3 lit = albedo * (u_sun_colour * max(dot(n, l), 0.0) * sun + ambient(n));
        float dist = length(v_world.xy - u_focus.xy);
        float haze = smoothstep(u_haze_near, u_haze_far, dist);
        vec3 far = sky_colour(normalize(vec3(v_world.xy - u_eye.xy, 0.02)));
        frag_colour = output_colour(mix(lit, far, haze));
        return;
    }

    float sun = sun_visibility(v_world, 1.5);
    float occlusion = v_occlusion;
    if (u_material == 1) {  // a solid: matte, a faint sheen
        vec3 albedo = srgb_to_linear(u_albedo);
        float diffuse = max(dot(n, l), 0.0);
        vec3 h = normalize(l + v);
        float gloss = 0.04 * pow(max(dot(n, h), 0.0), 30.0) * sun;
        vec3 lit = albedo * (u_sun_colour * diffuse * sun + ambient(n) * occlusion) +
                   u_sun_colour * gloss;
        frag_colour = output_colour(lit);
        return;
    }

    // A petal.
    vec2 st = v_param;
    vec3 albedo = petal_albedo(st, outer);
    float across = abs(2.0 * st.y - 1.0);
    // Thinner towards the margin and the tip: more light comes through there.
    float thin = 1.0 - 0.55 * (1.0 - across * across) * (1.0 - st.x * st.x);
    // The crevice where the petal leaves the receptacle gets less of the sky.
    occlusion *= mix(0.45, 1.0, smoothstep(0.0, 0.3, st.x));
    // Matte: a little wrapped diffuse and no highlight; velvet brightens towards grazing.
    float nl = dot(n, l);
    float diffuse = max((nl + 0.2) / 1.2, 0.0);
    float through = max(-nl, 0.0) * u_translucency * thin;
    float grazing = pow(1.0 - max(dot(n, v), 0.0), 3.0);
    vec3 transmitted = pow(albedo, vec3(0.8));  // light through a petal is more saturated
    vec3 lit = albedo * (u_sun_colour * diffuse * sun + ambient(n) * occlusion) +
               transmitted * u_sun_colour * through * sun +
               transmitted * ambient(-n) * 0.35 * u_translucency * thin * occlusion +
               albedo * 0.25 * grazing * ambient(n) * occlusion;
    frag_colour = output_colour(lit);
}
