// The rest certificate: is a state at mechanical equilibrium? (docs/physics.md, "Rest"; docs/methods.md, "Rest,
// and counting constraints")
//
// Design note. The seed calls a state relaxed when the mean kinetic energy per
// grain is below a threshold (1e-6). Near nu_c that is not rest: a speed of 1e-3
// is as large as the overlaps there, and a packing that still creeps shows wall
// pressures that disagree and "rigid" backbones that are transients. Rest is force
// balance, so the certificate measures it:
// - force_balance_max / _rms: |net force| on each backbone grain (rattlers removed
//   repeatedly, find_rattlers) over the mean contact force of the backbone. With no
//   backbone every free grain is checked against the mean of all contacts. The
//   scale is never below protocol.force_floor (default 1e-6 k_n x0, the force of an
//   overlap of a millionth of a diameter): an unjammed packing relaxed by a
//   minimiser keeps contacts at overlaps of round-off size, whose forces balance to
//   no relative precision, and at rest it holds no load at all. With no contact at
//   all there is no force anywhere and both are 0.
// - wall_pressure_mismatch: |L_top - L_bottom| / mean(L), the two wall loads (the
//   mean never below the floor). Their difference is the sum of every free grain's
//   net force, so at rest it is 0. Undefined (NaN) in a periodic box.
// - isostatic_excess: backbone contacts minus the contacts rigidity needs. Each
//   frictionless disk has 2 degrees of freedom. Between fixed rough walls the wall
//   particles break both translations, so N' backbone grains need 2 N' contacts (a
//   free-wall contact is one constraint). In a periodic box the two translations
//   are trivial and a packing holding a pressure at finite N needs one more:
//   2 (N' - 1) + 1 (Goodrich, Liu & Nagel, PRL 109, 095704, 2012). Undefined
//   (NaN) without a backbone.
// Forces here are the springs' alone, k_n delta: rest is an equilibrium of the
// configuration (a minimum of E_p); the dashpot's share is proportional to the
// velocities, which the kinetic criterion bounds. A state is at rest when the mean
// kinetic energy is at or below the relaxation threshold, force_balance_max is at
// or below the force tolerance, and (with walls) so is wall_pressure_mismatch.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "granular/contact.hpp"
#include "granular/rattlers.hpp"
#include "granular/state.hpp"

namespace granular {

struct RestTolerance {
  double kinetic = 1e-6;  // mean kinetic energy per free grain (protocol.relaxation_threshold)
  double force = 1e-3;    // relative (protocol.force_tolerance)
  double floor = 1e-6;    // absolute, k_n x0: the smallest force scale (protocol.force_floor)
};

struct RestCertificate {
  double mean_kinetic_energy = 0.0;
  double force_balance_max = 0.0, force_balance_rms = 0.0;
  double wall_pressure_mismatch = NAN;  // NaN in a periodic box
  double mean_contact_force = 0.0;      // of the contacts checked
  double force_scale = 0.0;             // of force_balance_*: max(mean_contact_force, floor)
  double load_top = 0.0, load_bottom = 0.0;  // spring forces on the wall rows (walls)
  int backbone = 0;                     // grains on the backbone
  long long backbone_contacts = 0;      // contacts among them and with walls
  long long constraints_needed = 0;     // for rigidity (see above)
  double isostatic_excess = NAN;        // backbone_contacts - constraints_needed; NaN without a backbone
  bool balanced = false;                // the force criteria hold
  bool at_rest = false;                 // and the kinetic one

  // The backbone is at least isostatic: what the onset of rigidity is (nu_c.hpp).
  bool rigid() const { return backbone > 0 && isostatic_excess >= 0.0; }
};

// From a state, its contacts (Contact::overlap is all that is read) and its
// rattlers (find_rattlers of the same contacts).
RestCertificate certify_rest(const State& s, const Box& box, const std::vector<Contact>& contacts,
                             const Rattlers& rattlers, double k_n, double mean_kinetic_energy,
                             const RestTolerance& tolerance);

struct Measurement;
// A recorded state's certificate in one line, for pictures and status bars: "at
// rest: |F|/<f> 1.0e-03 (rms 1.1e-04), walls 3.4e-04, isostatic excess +12".
std::string rest_summary(const Measurement& m);

// The residual in words, for a relaxation that did not reach rest: "max |F| / <f> =
// 0.013 (tolerance 0.001), wall pressures differ by 2.1% (...), E_k per grain ...".
std::string describe_residual(const RestCertificate& c, const RestTolerance& tolerance);

}  // namespace granular
