#version 330 core
// The ground's shadow map: where the flower stands between the sun and the ground.
out vec4 frag_colour;

void main() { frag_colour = vec4(1.0); }
