#version 330 core
// One vertex of the forward-differenced petal: position, unit normal, patch parameters.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_param;  // (s, t): s from base (0) to tip (1)

uniform mat4 u_view_projection;

out vec3 v_world;
out vec3 v_normal;
out vec2 v_param;

void main() {
    v_world = a_position;
    v_normal = a_normal;
    v_param = a_param;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
