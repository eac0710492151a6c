#version 330 core
in vec3 v_world;
in vec3 v_normal;

uniform vec3 u_eye;
uniform vec3 u_key_dir;
uniform vec3 u_fill_dir;
uniform vec3 u_seed_colour;  // sRGB

out vec4 frag_colour;

void main() {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_eye - v_world);
    vec3 albedo = pow(u_seed_colour, vec3(2.2));
    float diffuse = max(dot(n, normalize(u_key_dir)), 0.0) * 0.8 +
                    max(dot(n, normalize(u_fill_dir)), 0.0) * 0.25;
    vec3 h = normalize(normalize(u_key_dir) + v);
    float specular = pow(max(dot(n, h), 0.0), 24.0) * 0.15;
    vec3 colour = albedo * (0.2 + diffuse) + vec3(specular);
    frag_colour = vec4(pow(clamp(colour, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
