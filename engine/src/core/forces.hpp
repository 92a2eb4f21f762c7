// Contact forces over the neighbour list (docs/physics.md, The contact force).
#pragma once

#include <memory>
#include <vector>

#include "granular/contact.hpp"
#include "granular/contact_law.hpp"
#include "granular/state.hpp"
#include "force_kernel_choice.hpp"
#include "neighbour_list.hpp"
#include "thread_pool.hpp"

namespace granular {

// Sums over all touching pairs, computed only when asked for (the kernel is
// compiled without them otherwise).
struct ForceTotals {
  double potential = 0.0;    // E_p = 1/2 k_n sum delta^2
  double dissipation = 0.0;  // dashpot power, sum of -F_damp v_n (>= 0)
  long long contacts = 0;
};

// Threads and buffers for a parallel force pass (WorldSettings::threads).
struct ForceWorkspace {
  explicit ForceWorkspace(int threads);
  ~ForceWorkspace();
  std::unique_ptr<ThreadPool> pool;
  std::vector<Eigen::ArrayXd> fx, fy;  // one pair per thread after the first
  std::vector<ForceTotals> totals;
};

// Overwrites s.fx, s.fy for every particle (walls too: their force is the wall
// load). The dashpot sees the velocity (vx, vy), which the integrator chooses
// (DampingVelocity); wall particles have velocity 0. With a workspace of T > 1
// threads and at least kParallelPairs listed pairs the pass is split (deterministic
// for a given T).
constexpr std::size_t kParallelPairs = 8192;
// kernel: FourLane runs the four-lane kernel where the vector path is AVX2 or
// AVX-512, the scalar one on the baseline path; Scalar always the scalar one.
// Both give the same bits (force_kernel_choice.hpp).
ForceTotals compute_contact_forces(State& s, const Box& box, const NeighbourList& list,
                                   const ContactLaw& law, const Eigen::ArrayXd& vx,
                                   const Eigen::ArrayXd& vy, bool want_totals,
                                   ForceWorkspace* workspace = nullptr,
                                   ForceKernelKind kernel = ForceKernelKind::FourLane);

// The touching pairs now, recomputed from positions and velocities (s.vx, s.vy).
std::vector<Contact> find_contacts(const State& s, const Box& box, const NeighbourList& list,
                                   const ContactLaw& law);

}  // namespace granular
