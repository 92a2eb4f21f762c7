#include "granular/trajectory_frame.hpp"

#include <cmath>

#include "granular/rattlers.hpp"
#include "granular/world.hpp"
#include "forces.hpp"
#include "neighbour_list.hpp"

namespace granular {

TrajectoryFrame capture_frame(const World& world, bool relaxed) {
  TrajectoryFrame f;
  f.step = world.steps();
  f.time = world.time();
  f.relaxed = relaxed;
  f.box = world.box();
  f.law = world.settings().law;
  f.skin = world.settings().skin;
  f.state = world.state();
  const State& s = f.state;
  f.nu = std::acos(-1.0) * s.radius.head(s.n_free).square().sum() / f.box.area();
  return f;
}

void complete_frame(TrajectoryFrame& f) {
  if (f.complete) return;
  const State& s = f.state;
  const int n = s.size();
  f.fx.assign(n, 0.0);
  f.fy.assign(n, 0.0);
  f.contact_count.assign(n, 0);
  f.rattler.assign(n, 0);
  NeighbourList list;
  list.build(s, f.box, f.skin);
  const std::vector<Contact> contacts = find_contacts(s, f.box, list, f.law);
  f.contacts.clear();
  f.contacts.reserve(contacts.size());
  for (const Contact& c : contacts) {
    f.contacts.push_back({c.i, c.j, c.branch_x, c.branch_y, c.force, c.overlap});
    ++f.contact_count[c.i];
    ++f.contact_count[c.j];
    f.fx[c.i] += c.force * c.nx;
    f.fy[c.i] += c.force * c.ny;
    f.fx[c.j] -= c.force * c.nx;
    f.fy[c.j] -= c.force * c.ny;
  }
  const Rattlers r = find_rattlers(s, contacts);
  for (int i = 0; i < s.n_free && i < static_cast<int>(r.is_rattler.size()); ++i) f.rattler[i] = r.is_rattler[i] ? 1 : 0;
  f.complete = true;
}

TrajectoryFrame make_trajectory_frame(const World& world, bool relaxed) {
  TrajectoryFrame f = capture_frame(world, relaxed);
  complete_frame(f);
  return f;
}

}  // namespace granular
