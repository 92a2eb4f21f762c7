#version 330 core
// A disk from its signed distance: coverage ramps over one pixel at the edge, and
// a thin darker rim tells touching grains apart.
in vec2 v_local;
in float v_radius;
in vec4 v_colour;

uniform float u_unit_per_px;

out vec4 frag_colour;

void main() {
  float inside_px = (v_radius - length(v_local)) / u_unit_per_px;  // > 0 inside
  float coverage = smoothstep(-0.5, 0.5, inside_px);
  if (coverage <= 0.0) discard;
  float rim_px = min(1.5, 0.15 * v_radius / u_unit_per_px);
  float body = smoothstep(rim_px - 0.5, rim_px + 0.5, inside_px);
  vec3 colour = mix(v_colour.rgb * 0.55, v_colour.rgb, body);
  frag_colour = vec4(colour, v_colour.a * coverage);
}
