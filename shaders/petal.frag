#version 330 core
// A thin, slightly translucent petal lit from both sides: the side facing the viewer takes
// the key and fill lights, light passing through from behind glows faintly, and the colour
// runs from the base colour to the tip colour along s.
in vec3 v_world;
in vec3 v_normal;
in vec2 v_param;
flat in float v_sepal;  // 1 on a sepal: a fixed green

uniform vec3 u_eye;
uniform vec3 u_key_dir;     // towards the key light
uniform vec3 u_fill_dir;    // towards the fill light
uniform vec3 u_base_colour; // sRGB
uniform vec3 u_tip_colour;  // sRGB

out vec4 frag_colour;

vec3 to_linear(vec3 c) { return pow(c, vec3(2.2)); }

void main() {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_eye - v_world);
    bool back = dot(n, v) < 0.0;
    if (back) {
        n = -n;  // two-sided: shade the side we see
    }
    float along = smoothstep(0.0, 1.0, v_param.x);
    vec3 albedo = v_sepal > 0.5 ? to_linear(mix(vec3(0.22, 0.36, 0.12), vec3(0.36, 0.52, 0.2), along))
                                : to_linear(mix(u_base_colour, u_tip_colour, along));
    if (back) {
        albedo = mix(albedo, vec3(1.0), 0.12);  // the outer side of a petal is paler
    }
    vec3 key = normalize(u_key_dir);
    vec3 fill = normalize(u_fill_dir);
    float diffuse = max(dot(n, key), 0.0) * 0.75 + max(dot(n, fill), 0.0) * 0.25;
    float through = max(dot(-n, key), 0.0) * 0.22;  // translucency
    vec3 h = normalize(key + v);
    float specular = pow(max(dot(n, h), 0.0), 40.0) * 0.12;
    // Grazing angles darken a little, which shows the petal's cup.
    float facing = 0.6 + 0.4 * max(dot(n, v), 0.0);
    vec3 colour = albedo * (0.18 + diffuse + through) * facing + vec3(specular);
    frag_colour = vec4(pow(clamp(colour, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
