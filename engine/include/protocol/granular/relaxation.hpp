// Relaxation: bringing a compressed packing to rest (docs/physics.md, The protocol;
// "Rest, and counting constraints").
//
// Design note. Three ways to relax (protocol.relaxation), two ways to say when it
// is done (protocol.rest):
//   "dashpot"       the seed's molecular dynamics: the dashpots dissipate.
//   "fire"          FIRE on the springs alone (fire.hpp), from the compression on.
//   "dashpot-fire"  the seed's dynamics until the kinetic threshold, then FIRE.
//                   The dashpots decide which packing the grains fall into (gamma_n
//                   matters, as the seed's gamma_1 / gamma_2 runs need); FIRE only
//                   finishes the last, slow approach to force balance. A dashpot
//                   phase that has not reached the threshold after 200 of the
//                   slowest collision times hands over too: a grain that touches
//                   nothing coasts for ever, and no dashpot can stop it.
//   rest = "certified" (default): the mean kinetic energy per free grain at or
//       below protocol.relaxation_threshold and the rest certificate (rest.hpp) at
//       or below protocol.force_tolerance.
//   rest = "kinetic": the seed's literal criterion, the kinetic threshold alone;
//       the certificate is still measured and recorded, never required.
// The MD phase is never called relaxed before the slowest contact's collision time
// (min_steps): a wall jump leaves the velocities at 0 for a moment, with the
// overlap not yet felt. With the kinetic criterion FIRE's reset, which zeroes every
// velocity, would meet any threshold at once, so FIRE waits as long again after
// each reset; the certified criterion needs no such wait (a reset leaves the forces
// unbalanced).
//
// Cost. The certificate needs the contact list and the rattlers (about two force
// passes), so it is computed only when the kinetic criterion holds and either a
// cheap proxy passes (the largest net force on any free grain, from the forces the
// step already has, at most the tolerance times the last certificate's mean
// contact force) or the next scheduled check is due; scheduled checks back off
// from 16 to 512 steps while the proxy keeps failing.
#pragma once

#include <memory>
#include <string>

#include "granular/fire.hpp"
#include "granular/rest.hpp"
#include "granular/enum_names.hpp"
#include "granular/settings.hpp"
#include "granular/stability.hpp"
#include "granular/world.hpp"

namespace granular {

// Where a dashpot-fire relaxation is: its checkpoint stores the value, the live
// status shows the label.
enum class RelaxPhase { Dashpot = 0, Fire = 1 };
inline constexpr EnumName<RelaxPhase> kRelaxPhaseNames[] = {
    {RelaxPhase::Dashpot, "dashpot", "dashpot MD"},
    {RelaxPhase::Fire, "fire", "FIRE"},
};
template <>
inline constexpr std::span<const EnumName<RelaxPhase>> enum_names<RelaxPhase>{kRelaxPhaseNames};

// The protocol's tolerances as the certificate reads them.
inline RestTolerance rest_tolerance(const ProtocolSettings& p) {
  return {p.relaxation_threshold, p.force_tolerance, p.force_floor};
}

class Relaxer {
 public:
  // Everything a checkpoint needs to continue a relaxation bit for bit.
  struct Progress {
    RelaxPhase phase = RelaxPhase::Dashpot;
    long long next_check = 0;    // relaxation step at which a scheduled certificate is due
    long long interval = 16;     // steps to the next scheduled check after a failed one
    double force_scale = 0.0;    // mean contact force of the last certificate (for the proxy)
    FireRelaxation::Progress fire;
  };

  // Throws Error(Scene) when FIRE's parameters cannot work; a FIRE step that would
  // pass the stability bound is capped, and warning() says so.
  Relaxer(const ProtocolSettings& protocol, const StabilityInfo& stability, const WorldSettings& world);

  // A new relaxation from the state the world is in (after every compression).
  void restart(const World& w, const ProtocolSettings& protocol);

  // One step of the world (MD or FIRE); `steps` is the number of relaxation
  // steps including this one. True when the state it leaves is relaxed: then
  // certificate() is that state's.
  bool step(World& w, const ProtocolSettings& protocol, long long steps);

  // The certificate of the state the world is in now, computed afresh.
  static RestCertificate certify(const World& w, const ProtocolSettings& protocol);

  const RestCertificate& certificate() const { return certificate_; }  // of the last check
  long long min_steps() const { return min_steps_; }
  RelaxPhase phase() const { return progress_.phase; }
  const FireRelaxation* fire() const { return fire_ ? &*fire_ : nullptr; }
  long long checks() const { return checks_; }  // certificates computed since the restart
  const std::string& warning() const { return warning_; }  // "" or why FIRE's step is capped

  Progress progress() const;
  void restore(const Progress& p);

  // Why a relaxation that reached protocol.max_relax_steps is not at rest, in words.
  std::string residual(const World& w, const ProtocolSettings& protocol) const;

 private:
  bool relaxed(World& w, const ProtocolSettings& protocol, long long steps);
  bool kinetic_met(const World& w, const ProtocolSettings& protocol, long long steps) const;
  bool check(const World& w, const ProtocolSettings& protocol, long long steps);
  void start_fire(World& w);

  StabilityInfo stability_;
  long long min_steps_ = 1;
  double fire_dt_cap_ = 0.0;  // below the stability bound without the dashpot
  std::unique_ptr<FireRelaxation> fire_;
  Progress progress_;
  RestCertificate certificate_;
  long long checks_ = 0;
  std::string warning_;
};

// FIRE to the certified rest at a force tolerance, the kinetic threshold out of
// the way (1e-16: a speed of 1e-8): minimisations that only want a minimum (the
// moduli's polish and finite strain).
ProtocolSettings fire_to_force_balance(double force_tolerance, long long max_steps);

// Steps w with r from a restart until r calls it relaxed; the steps taken.
// Throws Error(Relaxation) naming `what` and the residual after
// protocol.max_relax_steps.
long long relax_until_rest(World& w, Relaxer& r, const ProtocolSettings& protocol, const std::string& what);

}  // namespace granular
