#version 330 core
// The natural look's seeds: a unit sphere instanced at each seed's centre and radius.
layout(location = 0) in vec3 a_position;  // unit sphere; also its normal
layout(location = 1) in vec4 a_seed;      // per instance: centre xyz, radius w

uniform mat4 u_view_projection;

out vec3 v_world;
out vec3 v_normal;
out vec2 v_param;
out float v_occlusion;
out vec3 v_colour;
flat out mat3 v_tint;
flat out float v_sepal;
flat out float v_bud;

void main() {
    v_normal = a_position;
    v_world = a_seed.xyz + a_seed.w * a_position;
    v_param = vec2(0.0);
    // The lower half sits among its neighbours and on the receptacle: darker.
    v_occlusion = 0.45 + 0.55 * smoothstep(-0.6, 0.7, a_position.z);
    v_tint = mat3(1.0);
    v_sepal = 0.0;
    v_bud = 0.0;
    v_colour = vec3(1.0);
    gl_Position = u_view_projection * vec4(v_world, 1.0);
}
