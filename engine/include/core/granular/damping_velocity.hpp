// Which velocity the dashpot sees: the one setting the core step reads from the
// scene's model, in a header of its own so that world.hpp and stability.hpp need
// not include the settings (a layer above them; docs/architecture.md).
#pragma once

#include "granular/enum_names.hpp"

namespace granular {

// Which velocity the dashpot sees when the force at t + dt is evaluated
// (docs/physics.md, Time stepping).
enum class DampingVelocity {
  HalfStep,   // v(t + dt/2): LAMMPS fix nve + gran/hooke; first order in the dashpot
  Predicted,  // v(t + dt/2) + a(t) dt/2: second order, one force pass
  Corrected,  // Predicted, then one corrector pass with v(t + dt): two force passes
};

inline constexpr EnumName<DampingVelocity> kDampingVelocityNames[] = {
    {DampingVelocity::HalfStep, "half-step", "half-step (LAMMPS)"},
    {DampingVelocity::Predicted, "predicted", "predicted"},
    {DampingVelocity::Corrected, "corrected", "corrected"},
};
template <>
inline constexpr std::span<const EnumName<DampingVelocity>> enum_names<DampingVelocity>{kDampingVelocityNames};

}  // namespace granular
