#version 330 core
// Control-net lines, control-point markers and force arrows, in one flat colour. An arrow's
// vertices are the mass's position plus its offset (a force, dyn) times u_offset_scale
// (cm per dyn); the other overlays have no offset array, so a_offset reads as zero.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_offset;

uniform mat4 u_view_projection;
uniform float u_point_size;
uniform float u_offset_scale;

void main() {
    gl_Position = u_view_projection * vec4(a_position + u_offset_scale * a_offset, 1.0);
    gl_PointSize = u_point_size;
}
