#version 330 core
// The natural look's disc florets: one floret mesh (florets.hpp, axis +z, mouth radius and
// height 1) instanced at each floret's foot, along its axis, at its radius; its colour
// from its stage (openness 0 bud, 1 open, 2 spent) and the mesh's part (body or pollen).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_part;  // 0 tube and lobes, 1 the style with its pollen
                                       // (a cap's colour runs from 1 to 0)
layout(location = 3) in float a_shade;  // 1, or a cap's darkening (natural_look.cpp)
layout(location = 4) in vec4 a_place;  // per instance: foot xyz, radius w
layout(location = 5) in vec4 a_axis;   // per instance: axis xyz, openness w
layout(location = 6) in float a_brightness;  // per instance: 0.88..1.12, no two florets alike

uniform mat4 u_view_projection;
uniform vec3 u_floret_bud, u_floret_open, u_floret_spent, u_floret_pollen;  // linear

out vec3 v_world;
out vec3 v_normal;
out vec2 v_param;
out float v_occlusion;
out vec3 v_colour;
flat out mat3 v_tint;
flat out float v_sepal;
flat out float v_bud;

void main() {
    // The floret's frame, as floret_basis() builds it.
    vec3 z = normalize(a_axis.xyz);
    vec3 helper = abs(z.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    vec3 y = normalize(cross(z, helper));
    vec3 x = cross(y, z);
    mat3 basis = mat3(x, y, z);
    v_world = a_place.xyz + a_place.w * (basis * a_position);
    v_normal = basis * a_normal;
    v_param = vec2(0.0);
    // Deep in the packed head the tube's foot sees little sky.
    v_occlusion = 0.3 + 0.7 * smoothstep(0.0, 0.9, a_position.z);
    float o = a_axis.w;
    vec3 body = o < 1.0 ? mix(u_floret_bud, u_floret_open, smoothstep(0.3, 0.9, o))
                        : mix(u_floret_open, u_floret_spent, smoothstep(1.1, 1.8, o));
    float pollen = smoothstep(0.6, 0.9, o) * (1.0 - smoothstep(1.3, 1.7, o));
    v_colour = a_brightness * a_shade * mix(body, u_floret_pollen, pollen * a_part);
    v_tint = mat3(1.0);
    v_sepal = 0.0;
    v_bud = 0.0;
    gl_Position = u_view_projection * vec4(v_world, 1.0);
}
