// The step in which a contact begins or ends, integrated from the moment its
// overlap crosses zero (time.contact_onset = "crossing"; docs/physics.md, "A contact
// that begins within a step").
//
// The dashpot force of a contact jumps from 0 to -gamma_n m_ij v_n when the
// overlap becomes positive, and back when it returns to 0. Velocity Verlet samples
// the force at whole steps, so it places that jump at the step boundary rather
// than at the crossing: an impulse error of J dt (1/2 - u), J the jump and u the
// crossing's fraction of the step, first order in dt. This pass adds that impulse
// back for every contact whose touching state changed in the step, which leaves
// the error of the collision at second order.
#pragma once

#include <vector>

#include "granular/contact_law.hpp"
#include "granular/state.hpp"
#include "neighbour_list.hpp"

namespace granular {

// One contact that began or ended within the step: the impulse on i (j takes
// minus it unless it is a wall particle) and the dashpot energy the step's
// trapezoidal ledger missed (docs/physics.md).
struct OnsetImpulse {
  int i = 0, j = 0;
  double px = 0.0, py = 0.0;
  double dissipation = 0.0;
};

// The listed pairs of free grains [i_begin, i_end) whose touching state differs
// between the positions (x_prev, y_prev) at the start of a step of length dt and
// those in s at its end, in list order, appended to out. A pair is touching by the
// force kernel's own test on the same positions, so a contact the kernel saw
// begin is the contact corrected here. The crossing is found on the step's drift,
// along which the separation is linear in time.
void find_contact_crossings(const State& s, const Box& box, const NeighbourList& list, const ContactLaw& law,
                            const Eigen::ArrayXd& x_prev, const Eigen::ArrayXd& y_prev, double dt, int i_begin,
                            int i_end, std::vector<OnsetImpulse>& out);

// Adds the impulses to the velocities (in order; walls keep theirs) and returns
// the dissipation they account for.
double apply_onset_impulses(State& s, const std::vector<OnsetImpulse>& impulses);

}  // namespace granular
