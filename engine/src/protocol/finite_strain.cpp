#include "finite_strain.hpp"

#include <fmt/format.h>

#include <functional>

#include "granular/fire.hpp"
#include "granular/moduli.hpp"
#include "granular/relaxation.hpp"

namespace granular {

FiniteStrainModuli finite_strain_moduli(const World& at_rest, const FiniteStrainOptions& o) {
  FiniteStrainModuli out;
  const ProtocolSettings p = fire_to_force_balance(o.force_tolerance, o.max_relax_steps);
  const UniformInertia minimiser = with_uniform_inertia(at_rest);
  const double k_n = at_rest.settings().law.k_n;
  const double e = o.strain;

  // The deformed state relaxed to rest, then measured.
  auto relaxed = [&](const std::function<void(World&)>& deform, const char* what) {
    World w = minimiser.world;
    deform(w);
    Relaxer r(p, minimiser.stability, w.settings());
    out.relax_steps += relax_until_rest(w, r, p, fmt::format("finite strain ({}, {:g})", what, e));
    return w;
  };
  auto stress = [&](const World& w) { return spring_stress(w.state(), w.box(), w.contacts(), k_n); };

  if (at_rest.box().periodic_y) {
    const double a0 = moduli_area(at_rest.box());
    const World up = relaxed([&](World& w) { w.scale_affine(1.0 + e, 1.0 + e); }, "bulk");
    const World down = relaxed([&](World& w) { w.scale_affine(1.0 - e, 1.0 - e); }, "bulk");
    const Stress su = stress(up), sd = stress(down);
    const double pu = -0.5 * (su.xx + su.yy), pd = -0.5 * (sd.xx + sd.yy);
    // B = -dP / d ln A.
    out.bulk = -(pu - pd) / (std::log(moduli_area(up.box()) / a0) - std::log(moduli_area(down.box()) / a0));
    const World sp = relaxed([&](World& w) { w.shear_affine(e); }, "simple shear");
    const World sm = relaxed([&](World& w) { w.shear_affine(-e); }, "simple shear");
    out.shear_simple = (stress(sp).xy - stress(sm).xy) / (2.0 * e);
    const World pp = relaxed([&](World& w) { w.scale_affine(1.0 + e, 1.0 - e); }, "pure shear");
    const World pm = relaxed([&](World& w) { w.scale_affine(1.0 - e, 1.0 + e); }, "pure shear");
    const Stress a = stress(pp), b = stress(pm);
    // The deviatoric stress (s_xx - s_yy) / 2 against the shear angle 2 e.
    out.shear_pure = (0.5 * (a.xx - a.yy) - 0.5 * (b.xx - b.yy)) / (4.0 * e);
  } else {
    const double width = at_rest.box().width, y_top = at_rest.box().y_top;
    const World down = relaxed([&](World& w) { w.move_top_wall(y_top - e); }, "wall normal");
    const World up = relaxed([&](World& w) { w.move_top_wall(y_top + e); }, "wall normal");
    out.wall_normal_stiffness = (down.wall_load().top - up.wall_load().top) / (2.0 * e) / width;
    const World right = relaxed([&](World& w) { w.shift_top_wall(e); }, "wall tangential");
    const World left = relaxed([&](World& w) { w.shift_top_wall(-e); }, "wall tangential");
    out.wall_shear_stiffness = -(right.wall_load().top_x - left.wall_load().top_x) / (2.0 * e) / width;
  }
  return out;
}

}  // namespace granular
