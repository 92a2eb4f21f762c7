#version 330 core
// Capsule from its signed distance, edge anti-aliased over one pixel.
in vec2 v_along_across;
in float v_length;
in float v_half_width;
in vec3 v_colour;

uniform float u_unit_per_px;

out vec4 frag_colour;

void main() {
  float beyond = max(max(-v_along_across.x, v_along_across.x - v_length), 0.0);
  float dist = length(vec2(beyond, v_along_across.y));
  float coverage = smoothstep(-0.5, 0.5, (v_half_width - dist) / u_unit_per_px);
  if (coverage <= 0.0) discard;
  frag_colour = vec4(v_colour, coverage);
}
