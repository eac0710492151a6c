#version 330 core
// Control-net lines and control-point markers, in one flat colour.
layout(location = 0) in vec3 a_position;

uniform mat4 u_view_projection;
uniform float u_point_size;

void main() {
    gl_Position = u_view_projection * vec4(a_position, 1.0);
    gl_PointSize = u_point_size;
}
