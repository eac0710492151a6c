// The sky behind everything (common.glsl comes first).
in vec2 v_ndc;

uniform mat4 u_inverse_view_projection;
uniform vec3 u_eye;

out vec4 frag_colour;

void main() {
    vec4 far = u_inverse_view_projection * vec4(v_ndc, 1.0, 1.0);
    vec3 dir = normalize(far.xyz / far.w - u_eye);
    frag_colour = output_colour(sky_colour(dir));
}
