#version 330 core
uniform vec3 u_colour;
uniform bool u_round;  // markers: a disc with a dark rim instead of a square

out vec4 frag_colour;

void main() {
    vec3 c = u_colour;
    if (u_round) {
        float r = length(gl_PointCoord - vec2(0.5));
        if (r > 0.5) {
            discard;
        }
        if (r > 0.36) {
            c *= 0.35;
        }
    }
    frag_colour = vec4(c, 1.0);
}
