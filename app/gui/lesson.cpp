#include "gui/lesson.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "granular/nu_c.hpp"

namespace granular::gui {

namespace {

// The shear stiffness a class watches: G of a periodic box (simple shear; pure
// shear is beside it in the panel), the top wall's shear stiffness between walls.
double shear_of(const MechanicsPoint& p) { return std::isnan(p.shear_simple) ? p.wall_shear : p.shear_simple; }

const char* const kLoose =
    "The grains are squeezed together a step at a time, and after each step they settle until at rest. Lines are "
    "contacts, coloured by how hard they push. Below nu_c nothing holds: as nu grows more grains touch and Z, the "
    "contacts per grain, climbs, but no rigid backbone spans the box yet, so any grain can still be moved without "
    "moving the others. Watch Z.";
const char* const kJamming =
    "A backbone has just formed: chains of forces span the box and every grain on them is held in place by its "
    "neighbours. Remove the loose grains (rattlers, faint) and count again: the backbone has about 4 contacts per "
    "grain, just enough to be rigid. Watch Z rattler-free.";
const char* const kRigid =
    "Now the packing pushes back. The pressure P grows in step with nu - nu_c, and the forces spread through a "
    "network of chains. Drag a grain with the mouse: it barely moves, and the pull spreads along the chains. When "
    "the sweep ends, press Decompress (under the messages) to see what rigid means. Watch P.";
const char* const kShearPeriodic =
    "Decompressing, step by step back towards nu_J. Rigid means that the packing resists a shear: G > 0. At each "
    "state at rest the Mechanics measure G and the bulk modulus B: B stays nearly constant while G falls as "
    "(nu - nu_J)^1/2, to 0 at nu_J, where the backbone comes apart. Near nu_J the softest vibration (arrows on the "
    "grains) spreads over the whole packing.";
const char* const kShearWalls =
    "Decompressing, step by step back towards nu_J. Rigid means that the packing resists a shear: G > 0. Between "
    "walls, G is the top wall's shear stiffness, measured at each state at rest (Mechanics). Watch it fall to 0 at "
    "nu_J, where the backbone comes apart. Near nu_J the softest vibration (arrows on the grains) spreads over the "
    "whole packing.";

// Chapter 4's line: G at the newest decompressed state, against the highest one.
std::string shear_line(const LiveStatus& st, bool periodic) {
  const MechanicsPoint* newest = nullptr;
  const MechanicsPoint* top = nullptr;
  for (const MechanicsPoint& p : st.mechanics.history)
    if (p.direction < 0) {
      newest = &p;
      if (!top || p.nu > top->nu) top = &p;
    }
  if (!newest) return "Measuring each state as it comes to rest...";
  const char* g = periodic ? "G" : "the wall's shear stiffness";
  if (newest->backbone == 0 || !(shear_of(*newest) > 0.0))
    return fmt::format("At nu = {:.3f}: {} = 0{}. Nothing resists a shear any more: the packing has unjammed.{}",
                       newest->nu, g, newest->backbone == 0 ? " (no backbone left)" : "",
                       st.done ? " Compress again (under the messages) to jam it again." : "");
  return fmt::format("At nu = {:.3f}: {} = {:.3g} > 0, still rigid", newest->nu, g, shear_of(*newest)) +
         (top != newest ? fmt::format(" (it was {:.3g} at nu = {:.3f}).", shear_of(*top), top->nu) : ".");
}

// Chapter 1's line: how far the newest state at rest is from rigid.
std::string loose_line(const LiveStatus& st) {
  if (st.rows.empty())
    return fmt::format("Compressing to the first state, nu = {:.2f} (the approach is not recorded).",
                       st.settings.protocol.nu_start);
  const Measurement& m = st.rows.back();
  const long long grains = st.settings.grains.count;
  if (std::isnan(m.isostatic_excess) || m.rattlers >= grains)
    return fmt::format("At rest at nu = {:.3f}: Z = {:.2f}; no grain is held in place yet (all {} are rattlers).", m.nu,
                       m.z, grains);
  return fmt::format("At rest at nu = {:.3f}: Z = {:.2f}, and a backbone of {} grains, {:.0f} contacts short of "
                     "rigid.",
                     m.nu, m.z, grains - m.rattlers, -m.isostatic_excess);
}

// Chapter 2's line and the drawing's note: the state the engine holds at.
std::string edge_line(const LiveStatus& st) {
  const EdgeStatus& e = st.edge;
  const Measurement& m = st.rows.back();
  if (e.finding) {
    const std::string bracket = std::isnan(e.nu_loose) ? fmt::format("below {:.4f}", e.nu_rigid)
                                                       : fmt::format("{:.4f} to {:.4f}", e.nu_loose,
                                                                     std::isnan(e.nu) ? e.nu_rigid : e.nu);
    return fmt::format("The state at nu = {:.3f} is rigid, the one a step below was not: finding the edge of "
                       "rigidity between them by bisection ({})...",
                       e.nu_rigid, bracket);
  }
  if (e.shown)
    return fmt::format("On screen: the edge of rigidity, nu_J = {:.4f} (bisected down from the sweep's {:.3f}): Z "
                       "rattler-free = {:.2f}, {:+.0f} contacts against the isostatic count (the sweep's state had "
                       "{:+.0f}).",
                       e.nu, e.nu_rigid, e.at.z_rattler_free, e.at.isostatic_excess, m.isostatic_excess);
  return fmt::format("On screen: the first rigid state, nu = {:.3f}: Z rattler-free = {:.2f}, {:+.0f} contacts "
                     "against the isostatic count.",
                     m.nu, m.z_rattler_free, m.isostatic_excess);
}

}  // namespace

Chapter Lesson::first() { return {1, "1. Loose: below nu_c", kLoose, Watch::Z, {}}; }

std::vector<const char*> Lesson::texts() { return {kLoose, kJamming, kRigid, kShearPeriodic, kShearWalls}; }

void Lesson::update(const LiveStatus& st) {
  const bool periodic = st.settings.box.boundary == Boundary::Periodic;
  const Measurement* m = st.rows.empty() ? nullptr : &st.rows.back();
  annotation_.clear();
  if (st.paused_at_rigidity && m) {
    chapter_ = {2, "2. Jamming: at nu_c", kJamming, Watch::ZRattlerFree, edge_line(st)};
    const EdgeStatus& e = st.edge;
    if (e.finding) {
      annotation_ = chapter_.now;
      return;
    }
    const Measurement& at = e.shown ? e.at : *m;
    // Its measured rigidity, once the Mechanics have it.
    std::string shear;
    if (const auto& r = st.mechanics.latest;
        r && r->ok && (e.shown ? r->of.row < 0 && r->of.nu == e.nu : r->of.step == m->step)) {
      const ElasticModuli& g = r->mechanics.moduli;
      shear = periodic ? fmt::format("It resists a shear: G = {:.3g} > 0 (Mechanics).\n", g.shear_simple)
                       : fmt::format("It resists a shear: the top wall's shear stiffness is {:.3g} > 0 (Mechanics).\n",
                                     g.wall_shear_stiffness);
    }
    annotation_ = fmt::format(
        "The packing has just become rigid at nu = {:.4f}{}.\n"
        "Its backbone holds every grain on it with as many contacts as it needs ({} of {} grains are rattlers, "
        "drawn faint): Z rattler-free = {:.2f}, {:+.0f} contacts against the isostatic count.\n{}Press Play to "
        "compress on.",
        e.shown ? e.nu : m->nu, e.shown ? fmt::format(" (nu_J, bisected from the sweep's {:.3f})", e.nu_rigid) : "",
        at.rattlers, st.settings.grains.count, at.z_rattler_free, at.isostatic_excess, shear);
    return;
  }
  if (st.direction < 0) {
    chapter_ = {4, "4. Rigid means G > 0", periodic ? kShearPeriodic : kShearWalls, Watch::Shear, shear_line(st, periodic)};
    return;
  }
  if (m && m->direction > 0 && m->at_rest && rigid_backbone(*m)) {
    chapter_ = {3, "3. Rigid: above nu_c", kRigid, Watch::Pressure,
                fmt::format("At rest at nu = {:.3f}: P = {:.3g}, Z rattler-free = {:.2f}.", m->nu,
                            row_pressure(*m, periodic), m->z_rattler_free)};
    return;
  }
  chapter_ = first();
  chapter_.now = loose_line(st);
}

void Lesson::restart() {
  chapter_ = first();
  annotation_.clear();
}

}  // namespace granular::gui
