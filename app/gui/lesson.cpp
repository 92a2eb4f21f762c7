#include "gui/lesson.hpp"

#include <fmt/format.h>


#include "granular/nu_c.hpp"

namespace granular::gui {

void Lesson::update(const LiveStatus& st) {
  if (st.rows.size() < rows_seen_) restart();  // a reset
  for (; rows_seen_ < st.rows.size(); ++rows_seen_) {
    const Measurement& m = st.rows[rows_seen_];
    if (m.direction < 0 || !m.at_rest) continue;
    if (!rigid_ && rigid_backbone(m)) rigid_ = true, onset_nu_ = m.nu;
    else if (rigid_ && m.nu > onset_nu_ + 1e-9) beyond_ = true;
  }
  if (!st.paused_at_rigidity || st.rows.empty()) {
    annotation_.clear();
    return;
  }
  const Measurement& m = st.rows.back();  // the engine holds at this state
  annotation_ = fmt::format(
      "The packing has just become rigid at nu = {:.3f}.\n"
      "Its backbone holds every grain on it with as many contacts as it needs ({} of {} grains are rattlers, drawn "
      "faint): Z rattler-free = {:.2f}, near 4.\nPress Play to compress on.",
      m.nu, m.rattlers, st.settings.grains.count, m.z_rattler_free);
}

Chapter Lesson::chapter() const {
  if (!rigid_)
    return {1, "1. Loose: below nu_c",
            "The grains are squeezed together a little at a time, and each time they settle until at rest. Lines "
            "are contacts, coloured by how hard they push. Few grains touch yet: Z, the contacts per grain, stays "
            "small, and every grain can still be moved without moving the others. Watch Z.",
            Watch::Z};
  if (!beyond_)
    return {2, "2. Jamming: at nu_c",
            "A backbone has just formed: chains of forces span the box and every grain on them is held in place by "
            "its neighbours. Remove the loose grains (rattlers, faint) and count again: the backbone has about 4 "
            "contacts per grain, just enough to be rigid. Watch Z rattler-free.",
            Watch::ZRattlerFree};
  return {3, "3. Rigid: above nu_c",
          "Now the packing pushes back. The wall pressure P grows in step with nu - nu_c, and the forces spread "
          "through a network of chains. Drag a grain with the mouse: it resists, and the pull spreads along the "
          "chains. Decompress to watch the rigidity go again. Watch P.",
          Watch::Pressure};
}

void Lesson::restart() {
  rows_seen_ = 0;
  rigid_ = beyond_ = false;
  onset_nu_ = 0.0;
  annotation_.clear();
}

}  // namespace granular::gui
