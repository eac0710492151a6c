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

out vec3 v_world;
out vec3 v_normal;
out vec2 v_param;
out float v_occlusion;
flat out int v_petal;

void main() {
    v_world = a_position;
    v_normal = a_normal;
    v_param = a_param;
    v_occlusion = a_occlusion;
    v_petal = u_vertices_per_petal > 0 ? gl_VertexID / u_vertices_per_petal : 0;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
