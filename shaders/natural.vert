#version 330 core
// The natural look's vertex: the petal layout (position, normal, patch parameters), as the
// petals, the stem, the receptacle, the obstacles and the ground all share it, with an
// ambient occlusion per vertex where one is given (1 where not).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_param;  // (s, t): s from base (0) to tip (1)
layout(location = 3) in float a_occlusion;

uniform mat4 u_view_projection;
uniform int u_vertices_per_petal;  // > 0 for the petals: which petal a vertex belongs to
uniform float u_hue_variation;     // the largest turn of a petal's hue, of the full circle
uniform int u_variation_seed;
uniform sampler2D u_whorls;  // per petal number: 1 for a sepal (Renderer::upload_whorls)
uniform float u_petaloid;  // 1: the sepals are tepals, drawn as the petals
uniform float u_bud_amount;  // how green a closed petal is (PetalBud), 0..1

out vec3 v_world;
out vec3 v_normal;
out vec2 v_param;
out float v_occlusion;
out vec3 v_colour;
flat out mat3 v_tint;
flat out float v_sepal;
flat out float v_bud;  // how much of the bud's green the petal shows

float hash(int n) {
    uint x = uint(n) * 747796405u + 2891336453u;
    x = ((x >> ((x >> 28u) + 4u)) ^ x) * 277803737u;
    x = (x >> 22u) ^ x;
    return float(x & 0xffffu) / 65535.0;
}

// No two petals alike: a seeded turn of hue about the grey axis (Rodrigues' rotation) and
// a little lighter or darker.
mat3 petal_tint(int petal) {
    float a = 6.2831853 * (hash(petal * 7919 + u_variation_seed) - 0.5) * 2.0 * u_hue_variation;
    float gain = 1.0 + 2.4 * u_hue_variation * (hash(petal * 104729 + u_variation_seed + 1) - 0.5);
    vec3 k = vec3(0.57735027);
    mat3 cross_k = mat3(0.0, k.z, -k.y, -k.z, 0.0, k.x, k.y, -k.x, 0.0);
    mat3 kk = outerProduct(k, k);
    return gain * (cos(a) * mat3(1.0) + sin(a) * cross_k + (1.0 - cos(a)) * kk);
}

void main() {
    v_world = a_position;
    v_normal = a_normal;
    v_param = a_param;
    v_occlusion = a_occlusion;
    int petal = u_vertices_per_petal > 0 ? gl_VertexID / u_vertices_per_petal : -1;
    v_tint = petal >= 0 ? petal_tint(petal) : mat3(1.0);
    vec2 whorl = petal >= 0 ? texelFetch(u_whorls, ivec2(petal % 256, petal / 256), 0).rg
                            : vec2(0.0);
    v_sepal = (1.0 - u_petaloid) * whorl.r;
    v_bud = u_bud_amount * whorl.g;
    v_colour = vec3(1.0);
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
