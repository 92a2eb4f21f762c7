// The force pass's kernels (forces.cpp): one range of free grains, summed into
// fx, fy. Private to the engine.
#pragma once

#include "forces.hpp"
#include "vector_path.hpp"  // GRANULAR_X86_VECTOR_PATHS

namespace granular::detail {

// What a kernel reads, as plain pointers.
struct KernelArrays {
  KernelArrays(const State& s, const NeighbourList& list, const Eigen::ArrayXd& vx_a, const Eigen::ArrayXd& vy_a)
      : start(list.start().data()), partner(list.partner().data()), x(s.x.data()), y(s.y.data()),
        rad(s.radius.data()), mass(s.mass.data()), vx(vx_a.data()), vy(vy_a.data()) {}
  const int *start, *partner;
  const double *x, *y, *rad, *mass, *vx, *vy;
};

using ForceKernel = ForceTotals (*)(const State& s, const Box& box, const NeighbourList& list,
                                    const ContactLaw& law, const Eigen::ArrayXd& vx, const Eigen::ArrayXd& vy,
                                    int i_begin, int i_end, double* fx, double* fy);

// The kernel that takes a grain's partners four at a time in AVX2 lanes
// (forces_four_lanes.cpp), for these switches; nullptr where the build has no
// x86 vector paths. The caller checks that the processor has AVX2.
ForceKernel four_lane_kernel(bool periodic_y, bool damped, bool clamp, bool totals);

}  // namespace granular::detail
