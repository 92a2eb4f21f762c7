#version 330 core
// Grains: one instanced quad per disk (4 vertices from gl_VertexID, a triangle
// strip), just larger than the disk so the anti-aliased edge fits.
layout(location = 0) in vec3 a_disk;    // centre x, y and radius, in world units
layout(location = 1) in vec4 a_colour;  // RGBA8, normalised

uniform vec4 u_to_ndc;        // ndc = p * u_to_ndc.xy + u_to_ndc.zw
uniform float u_unit_per_px;  // world units per pixel

out vec2 v_local;  // from the centre, world units
out float v_radius;
out vec4 v_colour;

void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  float extent = a_disk.z + 1.0 * u_unit_per_px;  // the edge ramps over half a pixel either side
  v_local = corner * extent;
  v_radius = a_disk.z;
  v_colour = a_colour;
  vec2 p = a_disk.xy + v_local;
  gl_Position = vec4(p * u_to_ndc.xy + u_to_ndc.zw, 0.0, 1.0);
}
