#version 330 core
// Photoelastic grains: one instanced quad per disk, as disk.vert, with the grain's
// normal contact loads (angle of the contact point from the centre, force over the
// force scale), two to an attribute.
layout(location = 0) in vec4 a_disk;  // centre x, y, radius (world units), fringe constant
layout(location = 1) in vec4 a_load01;
layout(location = 2) in vec4 a_load23;
layout(location = 3) in vec4 a_load45;
layout(location = 4) in vec4 a_load67;

uniform vec4 u_to_ndc;
uniform float u_unit_per_px;

out vec2 v_local;
flat out float v_radius;
flat out float v_fringes;
flat out vec4 v_loads[4];

void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  float extent = a_disk.z + 1.0 * u_unit_per_px;
  v_local = corner * extent;
  v_radius = a_disk.z;
  v_fringes = a_disk.w;
  v_loads[0] = a_load01;
  v_loads[1] = a_load23;
  v_loads[2] = a_load45;
  v_loads[3] = a_load67;
  gl_Position = vec4((a_disk.xy + v_local) * u_to_ndc.xy + u_to_ndc.zw, 0.0, 1.0);
}
