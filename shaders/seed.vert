#version 330 core
// One seed of the flower head: a unit sphere, instanced at each seed's centre and radius.
layout(location = 0) in vec3 a_position;  // unit sphere; also its normal
layout(location = 1) in vec4 a_seed;      // per instance: centre xyz, radius w

uniform mat4 u_view_projection;

out vec3 v_world;
out vec3 v_normal;

void main() {
    v_normal = a_position;
    v_world = a_seed.xyz + a_seed.w * a_position;
    gl_Position = u_view_projection * vec4(v_world, 1.0);
}
