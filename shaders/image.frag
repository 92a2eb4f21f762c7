#version 330 core
// The dense layer (dense_layer.hpp): a premultiplied RGBA image, pixel for pixel.
in vec2 v_uv;
in vec4 v_colour;
uniform sampler2D u_image;
out vec4 frag_colour;

void main() { frag_colour = texture(u_image, v_uv); }
