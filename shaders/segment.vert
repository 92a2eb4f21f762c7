#version 330 core
// Contacts: one instanced quad per segment between two grain centres, a capsule
// whose colour (the colour map at t) and half-width follow the force.
layout(location = 0) in vec4 a_ends;      // x0, y0, x1, y1, world units
layout(location = 1) in vec2 a_strength;  // t = |F| / scale in [0, 1]; half-width, world units

uniform vec4 u_to_ndc;
uniform float u_unit_per_px;
uniform sampler2D u_colormap;  // 256 x 1, RGBA8

out vec2 v_along_across;  // from the first end: along the segment, across it
out float v_length;
out float v_half_width;
out vec3 v_colour;

void main() {
  vec2 p0 = a_ends.xy, p1 = a_ends.zw;
  vec2 d = p1 - p0;
  float len = length(d);
  vec2 u = len > 0.0 ? d / len : vec2(1.0, 0.0);
  vec2 n = vec2(-u.y, u.x);
  // At least one pixel wide, so that the weakest contact still shows.
  float hw = max(a_strength.y, 0.5 * u_unit_per_px);
  float extent = hw + 1.0 * u_unit_per_px;  // the edge ramps over half a pixel either side
  int corner = gl_VertexID;
  float s = (corner & 1) == 0 ? -extent : len + extent;
  float q = (corner >> 1) == 0 ? -extent : extent;
  vec2 p = p0 + u * s + n * q;
  v_along_across = vec2(s, q);
  v_length = len;
  v_half_width = hw;
  int index = int(clamp(a_strength.x, 0.0, 1.0) * 255.0 + 0.5);
  v_colour = texelFetch(u_colormap, ivec2(index, 0), 0).rgb;
  gl_Position = vec4(p * u_to_ndc.xy + u_to_ndc.zw, 0.0, 1.0);
}
