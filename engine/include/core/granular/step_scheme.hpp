// How the step integrates: which velocity the dashpot sees and when a contact's
// force begins, the two settings the core step reads from the scene's model. In
// a header of their own, with their names, so that world.hpp and stability.hpp
// need not include the settings (a layer above them; docs/architecture.md).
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

// When a contact's force begins and ends within a step (time.contact_onset;
// contact_onset.hpp, beside the core's sources, has the pass that corrects it).
enum class ContactOnset {
  Step,      // at the step it is first seen: LAMMPS's; first order in e_n
  Crossing,  // from the moment its overlap crosses zero: second order
};
inline constexpr EnumName<ContactOnset> kContactOnsetNames[] = {
    {ContactOnset::Step, "step", "at the step (LAMMPS)"},
    {ContactOnset::Crossing, "crossing", "from the crossing"},
};
template <>
inline constexpr std::span<const EnumName<ContactOnset>> enum_names<ContactOnset>{kContactOnsetNames};

}  // namespace granular
