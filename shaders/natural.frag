// The natural look (common.glsl comes first): petals with a colour map, veins, a velvety
// matte finish and light that glows through them; solids (seeds, stem, receptacle,
// obstacles); and the ground fading into the haze. Lit by the sun with its soft shadow
// and by the sky's hemisphere. Every colour uniform here is linear already. What a
// software rasteriser shades a million times a frame is kept to a few texture reads.
//
// Each material is its own program: the renderer defines MATERIAL before this text, so
// the compiler drops the other materials' code (llvmpipe runs both sides of a branch it
// cannot prove uniform, so one program for all would shade every pixel as all four).
in vec3 v_world;
in vec3 v_normal;
in vec2 v_param;
in float v_occlusion;
in vec3 v_colour;  // a floret's colour (its stage and part)
flat in mat3 v_tint;  // the petal's own turn of hue (identity elsewhere)
flat in float v_sepal;  // 1 on a sepal (or bract), 0 elsewhere
flat in float v_bud;    // how much of the bud's green a petal shows

uniform vec3 u_eye;
const int kMaterial = MATERIAL;  // 0 petal, 1 solid, 2 ground, 3 floret

// Petals.
uniform vec3 u_petal_base, u_petal_middle, u_petal_tip, u_petal_margin, u_petal_eye;
uniform float u_eye_size, u_margin_width, u_vein_contrast, u_translucency, u_back_paler;
uniform vec3 u_midrib, u_spot;  // the band along the midrib from the base, the spots
uniform vec3 u_bud;             // the petals' green in the bud
uniform float u_midrib_width, u_midrib_length;
uniform sampler2D u_veins;  // over (t, s): r the veins' strength, g the spots'
uniform vec3 u_bract;       // the sepals' green

// Solids and the ground.
uniform vec3 u_albedo;
uniform vec3 u_soil;
uniform sampler2D u_ground_pattern;  // r: lighter or darker, g: soil instead of leaves
uniform sampler2D u_ground_shadow;   // how much of the flower stands between sun and ground
uniform mat4 u_ground_shadow_matrix; // world to that map's (u, v)
uniform vec3 u_focus;                // the flower's centre: the ground fades with distance from it
uniform float u_haze_near, u_haze_far;

out vec4 frag_colour;

// A sepal: the bract's green, darker at the base, its veins fainter, no eye or margin; its
// outer side paler and greyer than a petal's.
vec3 sepal_albedo(vec2 st, bool outer, vec2 marks) {
    vec3 c = u_bract * mix(0.7, 1.1, smoothstep(0.0, 0.8, st.x));
    c = max(v_tint * c, vec3(0.0));
    float vein = sqrt(marks.r) * 0.5 * u_vein_contrast;
    c = mix(c, c * 0.7, vein);
    if (outer) {
        c = mix(c, vec3(dot(c, vec3(0.2126, 0.7152, 0.0722))) * 1.2 + 0.04, 0.4);
    }
    return c;
}

vec3 petal_albedo(vec2 st, bool outer) {
    vec2 marks = texture(u_veins, vec2(st.y, st.x)).rg;
    if (v_sepal > 0.5) {
        return sepal_albedo(st, outer, marks);
    }
    float s = st.x, across = abs(2.0 * st.y - 1.0);
    vec3 c = mix(u_petal_base, u_petal_middle, smoothstep(0.0, 0.5, s));
    c = mix(c, u_petal_tip, smoothstep(0.5, 1.0, s));
    float margin = max(smoothstep(1.0 - 2.0 * u_margin_width, 1.0, across),
                       smoothstep(1.0 - u_margin_width, 1.0, s));
    c = mix(c, u_petal_margin, margin);
    if (u_eye_size > 0.0) {
        c = mix(u_petal_eye, c, smoothstep(0.6 * u_eye_size, u_eye_size, s));
    }
    // The midrib's band: widest at the base, narrowing to a point at its length.
    float band = u_midrib_width * max(1.0 - s / u_midrib_length, 0.0);
    c = mix(c, u_midrib, band > 0.0 ? 1.0 - smoothstep(0.6 * band, band, across) : 0.0);
    c = max(v_tint * c, vec3(0.0));
    // Veins: deeper, more saturated lines (the pigment is denser over them).
    // (The square root widens each vein's falloff, so that a vein thinner than a pixel far
    // off still reads as a line rather than vanishing into the mipmap's average.)
    float vein = sqrt(marks.r) * u_vein_contrast;
    c = mix(c, c * c * 0.55, vein);
    if (outer) {
        c = mix(c, vec3(dot(c, vec3(0.2126, 0.7152, 0.0722))) * 1.1 + 0.05, u_back_paler);
    } else {
        c = mix(c, u_spot, marks.g);  // the spots are on the inner face only
    }
    // Green while it is closed, on both faces (its veins a little darker).
    return mix(c, u_bud * (1.0 - 0.3 * vein), v_bud);
}

void main() {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_eye - v_world);
    bool outer = dot(n, v) < 0.0;
    if (outer) {
        n = -n;  // two-sided: shade the side we see
    }
    vec3 l = u_sun_dir;
    if (kMaterial == 2) {  // the ground: leaves and soil out of focus
        vec2 p = v_world.xy;
        vec2 pattern = texture(u_ground_pattern, p * 0.021).rg;
        vec3 albedo = mix(u_albedo, u_soil, pattern.g) * (0.3 + 1.4 * pattern.r);
        // The flower's shadow, blurred by reading a coarser level of the map.
        vec2 uv = (u_ground_shadow_matrix * vec4(v_world, 1.0)).xy;
        float cover = u_shadows == 0 ? 0.0 : textureLod(u_ground_shadow, uv, 2.5).r;
        float sun = 1.0 - 0.85 * cover;
        vec3 lit = albedo * (u_sun_colour * l.z * sun + ambient(n) * (1.0 - 0.3 * cover));
        float dist = length(v_world.xy - u_focus.xy);
        float haze = smoothstep(u_haze_near, u_haze_far, dist);
        frag_colour = output_colour(mix(lit, u_sky_horizon, haze));
        return;
    }

    // (A floret is a few pixels across: one tap of the 2×2 filter shades it as well as four;
    // a lowered picture, moving and scaled up, takes one tap everywhere.)
#ifdef ONE_SHADOW_TAP
    float sun = sun_visibility(v_world, 0.0);
#else
    float sun = sun_visibility(v_world, kMaterial == 3 ? 0.0 : 1.5);
#endif
    float occlusion = v_occlusion;
    if (kMaterial == 3) {  // a floret: matte, thin lobes let a little light through
        float nl = dot(n, l);
        vec3 lit = v_colour * (u_sun_colour * (max(nl, 0.0) + 0.3 * max(-nl, 0.0)) * sun +
                               ambient(n) * occlusion);
        frag_colour = output_colour(lit);
        return;
    }
    if (kMaterial == 1) {  // a solid: matte, a faint sheen
        float diffuse = max(dot(n, l), 0.0);
        vec3 h = normalize(l + v);
        float gloss = 0.04 * pow(max(dot(n, h), 0.0), 30.0) * sun;
        vec3 lit = u_albedo * (u_sun_colour * diffuse * sun + ambient(n) * occlusion) +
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
    float translucency = v_sepal > 0.5 ? 0.3 * u_translucency : u_translucency;  // sepals: thicker
    float through = max(-nl, 0.0) * translucency * thin;
    float facing = 1.0 - max(dot(n, v), 0.0);
    float grazing = facing * facing * facing;  // (pow() costs llvmpipe an exp2 and a log2)
    vec3 transmitted = sqrt(albedo) * albedo;  // light through a petal is more saturated
    vec3 sky = ambient(n) * occlusion;
    vec3 lit = albedo * (u_sun_colour * diffuse * sun + sky * (1.0 + 0.25 * grazing)) +
               transmitted * (u_sun_colour * through * sun +
                              ambient(-n) * 0.35 * translucency * thin * occlusion);
    frag_colour = output_colour(lit);
}
