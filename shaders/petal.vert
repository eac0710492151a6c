#version 330 core
// One vertex of the forward-differenced petal: position, unit normal, patch parameters.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_param;  // (s, t): s from base (0) to tip (1)

uniform mat4 u_view_projection;
uniform int u_vertices_per_petal;  // > 0 for the petals: which petal a vertex belongs to
uniform sampler2D u_whorls;        // per petal number: 1 for a sepal
uniform float u_petaloid;  // 1: the sepals are tepals, drawn as the petals

out vec3 v_world;
out vec3 v_normal;
out vec2 v_param;
flat out float v_sepal;

void main() {
    v_world = a_position;
    v_normal = a_normal;
    v_param = a_param;
    int petal = u_vertices_per_petal > 0 ? gl_VertexID / u_vertices_per_petal : -1;
    v_sepal = petal >= 0
                  ? (1.0 - u_petaloid) * texelFetch(u_whorls, ivec2(petal % 256, petal / 256), 0).r
                  : 0.0;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
