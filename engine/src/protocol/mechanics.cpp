#include "granular/mechanics.hpp"

#include <algorithm>

#include "granular/fire.hpp"
#include "granular/rattlers.hpp"
#include "granular/relaxation.hpp"
#include "granular/world.hpp"
#include "hessian.hpp"

namespace granular {

namespace {

Mechanics from_contacts(const State& s, const Box& box, const std::vector<Contact>& contacts, double k_n,
                        const MechanicsOptions& o) {
  const Rattlers r = find_rattlers(s, contacts);
  const Hessian h = build_hessian(s, contacts, r, k_n);
  Mechanics m;
  m.z_rattler_free = r.z;
  m.moduli = elastic_moduli(s, box, h, o.solver);
  const long long n = m.moduli.backbone;
  if (n > 0) m.isostatic_excess = static_cast<double>(m.moduli.bonds - (box.periodic_y ? 2 * (n - 1) + 1 : 2 * n));
  m.negative_modes = m.moduli.negative_modes;
  m.note = m.moduli.note;
  const int available = h.dofs() - (box.periodic_y ? 2 : 0);
  if (available <= 0) return m;
  const bool counted = o.spectrum && o.count_modes;
  const bool whole = o.spectrum && !counted && static_cast<int>(h.grains.size()) <= kFullSpectrumGrains;
  if (whole) {
    m.modes = full_spectrum(s, box, h, o.mode_vectors, o.participation);
    m.dos = density_of_states(m.modes);
    m.dos_method = m.modes.method;
    m.omega_star = omega_star(m.dos);
  } else if (o.modes > 0) {
    m.modes = lowest_modes(s, box, h, o.modes, o.mode_vectors);
  }
  if (counted) {
    m.dos = density_of_states_by_counting(s, box, h, 8, &m.dos_method);
    m.omega_star = omega_star(m.dos);
  }
  if (!m.modes.eigenvalues.empty()) {
    m.lowest_eigenvalue = m.modes.eigenvalues.front();
    // The Hessian's own inertia counts the negative modes (independent of the
    // masses' scale); the spectrum's count stands in only where H is singular.
    if (m.moduli.singular) m.negative_modes = m.modes.negative_modes;
  }
  if (o.spectrum && !whole && !counted)
    m.note += std::string(m.note.empty() ? "" : "; ") + "the whole spectrum is computed for backbones up to " +
              std::to_string(kFullSpectrumGrains) + " grains: omega* left out";
  return m;
}

}  // namespace

Mechanics measure_mechanics(const World& w, const MechanicsOptions& o) {
  ProtocolSettings p = fire_to_force_balance(o.rest_tolerance, o.max_polish_steps);
  p.force_floor = o.force_floor;
  const double k_n = w.settings().law.k_n;
  RestCertificate before = Relaxer::certify(w, p);
  if (o.rest_tolerance <= 0.0 || before.balanced) {
    Mechanics m = from_contacts(w.state(), w.box(), w.contacts(), k_n, o);
    m.force_balance = before.force_balance_max;
    return m;
  }
  UniformInertia u = with_uniform_inertia(w);
  Relaxer r(p, u.stability, u.world.settings());
  const long long steps = relax_until_rest(u.world, r, p, "mechanics: relaxing the state on to the moduli's rest");
  // The polished positions with the state's own masses (the modes').
  State s = w.state();
  s.x = u.world.state().x;
  s.y = u.world.state().y;
  s.vx.setZero();
  s.vy.setZero();
  Mechanics m = from_contacts(s, u.world.box(), u.world.contacts(), k_n, o);
  m.polish_steps = steps;
  m.force_balance = r.certificate().force_balance_max;
  return m;
}

}  // namespace granular
