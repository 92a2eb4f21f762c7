#version 330 core
// A photoelastic disk between crossed circular polarisers (dark field), after
// Majmudar & Behringer (Nature 435, 1079, 2005). The stress at each point is the
// sum of Flamant's solution for each normal point load F_k on the rim,
//   sigma = -(2 F_k / pi) (cos theta_k / r_k) r_k^ (x) r_k^,
// r_k from the contact point, theta_k from the inward load direction; a disk in
// equilibrium adds only an isotropic term, which leaves sigma_1 - sigma_2 as it
// is. The light is I = sin^2(pi N), N = C (sigma_1 - sigma_2) D the fringe order
// (forces in units of the force scale, D the diameter). Where fringes crowd below
// a pixel (next to a contact) their mean, 1/2, is shown.
in vec2 v_local;
flat in float v_radius;
flat in float v_fringes;
flat in vec4 v_loads[4];

uniform float u_unit_per_px;

out vec4 frag_colour;

const float PI = 3.14159265358979;

void main() {
  float inside_px = (v_radius - length(v_local)) / u_unit_per_px;
  float coverage = smoothstep(-0.5, 0.5, inside_px);
  if (coverage <= 0.0) discard;
  vec3 s = vec3(0.0);  // sigma_xx, sigma_yy, sigma_xy
  for (int k = 0; k < 8; ++k) {
    vec4 pair = v_loads[k / 2];
    vec2 load = (k % 2 == 0) ? pair.xy : pair.zw;
    if (load.y <= 0.0) continue;
    vec2 e = vec2(cos(load.x), sin(load.x));  // centre -> contact point
    vec2 d = v_local - v_radius * e;
    float r = max(length(d), 1e-4 * v_radius);
    vec2 rh = d / r;
    float m = -2.0 * load.y / PI * max(dot(rh, -e), 0.0) / r;
    s += m * vec3(rh.x * rh.x, rh.y * rh.y, rh.x * rh.y);
  }
  float dsig = sqrt((s.x - s.y) * (s.x - s.y) + 4.0 * s.z * s.z);
  float n = v_fringes * dsig * 2.0 * v_radius;
  float light = sin(PI * n);
  light *= light;
  light = mix(light, 0.5, smoothstep(0.35, 1.0, fwidth(n)));
  vec3 colour = light * vec3(1.0, 0.97, 0.88);
  // A thin grey rim shows the dark (unloaded) grains against the background.
  float rim_px = min(1.5, 0.15 * v_radius / u_unit_per_px);
  float body = smoothstep(rim_px - 0.5, rim_px + 0.5, inside_px);
  frag_colour = vec4(mix(vec3(0.42, 0.43, 0.47), colour, body), coverage);
}
