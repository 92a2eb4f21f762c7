#include "gui/lesson.hpp"

#include <fmt/format.h>

#include <cmath>

#include "granular/nu_c.hpp"

namespace granular::gui {

namespace {

// The shear stiffness a class watches: G of a periodic box (simple shear; pure
// shear is beside it in the panel), the top wall's shear stiffness between walls.
double shear_of(const MechanicsPoint& p) { return std::isnan(p.shear_simple) ? p.wall_shear : p.shear_simple; }

}  // namespace

void Lesson::update(const LiveStatus& st) {
  if (st.rows.size() < rows_seen_) restart();  // a reset
  periodic_ = st.settings.box.boundary == Boundary::Periodic;
  for (; rows_seen_ < st.rows.size(); ++rows_seen_) {
    const Measurement& m = st.rows[rows_seen_];
    if (rigid_) decompressing_ = m.direction < 0;
    if (m.direction < 0 || !m.at_rest) continue;
    if (!rigid_ && rigid_backbone(m)) rigid_ = true, onset_nu_ = m.nu;
    else if (rigid_ && m.nu > onset_nu_ + 1e-9) beyond_ = true;
  }
  // Chapter 4's line: G at the newest decompressed state, against the highest one.
  now_.clear();
  const MechanicsPoint* newest = nullptr;
  const MechanicsPoint* top = nullptr;
  for (const MechanicsPoint& p : st.mechanics.history)
    if (p.direction < 0) {
      newest = &p;
      if (!top || p.nu > top->nu) top = &p;
    }
  if (newest) {
    const char* g = periodic_ ? "G" : "the wall's shear stiffness";
    if (newest->backbone == 0 || !(shear_of(*newest) > 0.0))
      now_ = fmt::format("At nu = {:.3f}: {} = 0{}. Nothing resists a shear any more: the packing has unjammed.",
                         newest->nu, g, newest->backbone == 0 ? " (no backbone left)" : "");
    else
      now_ = fmt::format("At nu = {:.3f}: {} = {:.3g} > 0, still rigid", newest->nu, g, shear_of(*newest)) +
             (top != newest ? fmt::format(" (it was {:.3g} at nu = {:.3f}).", shear_of(*top), top->nu) : ".");
  }
  if (!st.paused_at_rigidity || st.rows.empty()) {
    annotation_.clear();
    return;
  }
  const Measurement& m = st.rows.back();  // the engine holds at this state
  // Its measured rigidity, once the Mechanics have it.
  std::string shear;
  if (const auto& r = st.mechanics.latest; r && r->ok && r->of.step == m.step) {
    const ElasticModuli& e = r->mechanics.moduli;
    shear = periodic_ ? fmt::format("It resists a shear: G = {:.3g} > 0 (Mechanics).\n", e.shear_simple)
                      : fmt::format("It resists a shear: the top wall's shear stiffness is {:.3g} > 0 (Mechanics).\n",
                                    e.wall_shear_stiffness);
  }
  annotation_ = fmt::format(
      "The packing has just become rigid at nu = {:.3f}.\n"
      "Its backbone holds every grain on it with as many contacts as it needs ({} of {} grains are rattlers, drawn "
      "faint): Z rattler-free = {:.2f}, near 4.\n{}Press Play to compress on.",
      m.nu, m.rattlers, st.settings.grains.count, m.z_rattler_free, shear);
}

Chapter Lesson::chapter() const {
  if (rigid_ && decompressing_) {
    Chapter c{4, "4. Rigid means G > 0",
              periodic_
                  ? "Decompressing, step by step back towards nu_J. Rigid means that the packing resists a shear: "
                    "G > 0. At each state at rest the Mechanics measure G and the bulk modulus B: B stays nearly "
                    "constant while G falls as (nu - nu_J)^1/2, to 0 at nu_J, where the backbone comes apart. Near "
                    "nu_J the softest vibration (arrows on the grains) spreads over the whole packing."
                  : "Decompressing, step by step back towards nu_J. Rigid means that the packing resists a shear: "
                    "G > 0. Between walls, G is the top wall's shear stiffness, measured at each state at rest "
                    "(Mechanics). Watch it fall to 0 at nu_J, where the backbone comes apart. Near nu_J the softest "
                    "vibration (arrows on the grains) spreads over the whole packing.",
              Watch::Shear, {}};
    c.now = now_.empty() ? "Measuring each state as it comes to rest..." : now_;
    return c;
  }
  if (!rigid_)
    return {1, "1. Loose: below nu_c",
            "The grains are squeezed together a little at a time, and each time they settle until at rest. Lines "
            "are contacts, coloured by how hard they push. Few grains touch yet: Z, the contacts per grain, stays "
            "small, and every grain can still be moved without moving the others. Watch Z.",
            Watch::Z, {}};
  if (!beyond_)
    return {2, "2. Jamming: at nu_c",
            "A backbone has just formed: chains of forces span the box and every grain on them is held in place by "
            "its neighbours. Remove the loose grains (rattlers, faint) and count again: the backbone has about 4 "
            "contacts per grain, just enough to be rigid. Watch Z rattler-free.",
            Watch::ZRattlerFree, {}};
  return {3, "3. Rigid: above nu_c",
          "Now the packing pushes back. The wall pressure P grows in step with nu - nu_c, and the forces spread "
          "through a network of chains. Drag a grain with the mouse: it resists, and the pull spreads along the "
          "chains. When the sweep ends, press Decompress (in the message box) to see what rigid means. Watch P.",
          Watch::Pressure, {}};
}

void Lesson::restart() {
  rows_seen_ = 0;
  rigid_ = beyond_ = decompressing_ = false;
  now_.clear();
  onset_nu_ = 0.0;
  annotation_.clear();
}

}  // namespace granular::gui
