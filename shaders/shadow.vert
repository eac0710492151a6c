#version 330 core
// Depth from the sun: the petal layout, or a unit sphere instanced per seed.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_seed;

uniform mat4 u_light_view_projection;
uniform int u_instanced;

void main() {
    vec3 p = u_instanced != 0 ? a_seed.xyz + a_seed.w * a_position : a_position;
    gl_Position = u_light_view_projection * vec4(p, 1.0);
}
