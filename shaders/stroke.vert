#version 330 core
// Lines of a plot: one instanced quad per stroke in pixel coordinates, a capsule
// of its own colour (segment.frag shapes it, as it shapes the contacts).
layout(location = 0) in vec4 a_ends;    // x0, y0, x1, y1, pixels
layout(location = 1) in vec4 a_width;   // half-width in pixels (x); the rest unused
layout(location = 2) in vec4 a_colour;  // RGBA8, normalised

uniform vec4 u_to_ndc;
uniform float u_unit_per_px;  // 1: pixels are the unit

out vec2 v_along_across;
out float v_length;
out float v_half_width;
out vec3 v_colour;

void main() {
  vec2 p0 = a_ends.xy, p1 = a_ends.zw;
  vec2 d = p1 - p0;
  float len = length(d);
  vec2 u = len > 0.0 ? d / len : vec2(1.0, 0.0);
  vec2 n = vec2(-u.y, u.x);
  float hw = max(a_width.x, 0.5 * u_unit_per_px);
  float extent = hw + 1.0 * u_unit_per_px;
  int corner = gl_VertexID;
  float s = (corner & 1) == 0 ? -extent : len + extent;
  float q = (corner >> 1) == 0 ? -extent : extent;
  vec2 p = p0 + u * s + n * q;
  v_along_across = vec2(s, q);
  v_length = len;
  v_half_width = hw;
  v_colour = a_colour.rgb;
  gl_Position = vec4(p * u_to_ndc.xy + u_to_ndc.zw, 0.0, 1.0);
}
