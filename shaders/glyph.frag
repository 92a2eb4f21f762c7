#version 330 core
// Text: the glyph's coverage from ImGui's font atlas (one channel, GL_R8).
in vec2 v_uv;
in vec4 v_colour;
uniform sampler2D u_atlas;
out vec4 frag_colour;

void main() {
  float coverage = texture(u_atlas, v_uv).r;
  if (coverage <= 0.0) discard;
  frag_colour = vec4(v_colour.rgb, v_colour.a * coverage);
}
