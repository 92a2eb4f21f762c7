#version 330 core
// Axis-aligned quads in pixel coordinates: filled rectangles (solid.frag) and
// glyphs from the font atlas (glyph.frag).
layout(location = 0) in vec4 a_rect;    // x0, y0, x1, y1
layout(location = 1) in vec4 a_uv;      // u0, v0 (at x0, y0), u1, v1 (at x1, y1)
layout(location = 2) in vec4 a_colour;  // RGBA8, normalised

uniform vec4 u_to_ndc;

out vec2 v_uv;
out vec4 v_colour;

void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
  vec2 p = mix(a_rect.xy, a_rect.zw, corner);
  v_uv = mix(a_uv.xy, a_uv.zw, corner);
  v_colour = a_colour;
  gl_Position = vec4(p * u_to_ndc.xy + u_to_ndc.zw, 0.0, 1.0);
}
