#include "granular/snapshot.hpp"

#include <algorithm>
#include <cmath>

#include "granular/observables.hpp"
#include "granular/world.hpp"

namespace granular {

Snapshot make_snapshot(const World& world, const SnapshotOptions& options) {
  const State& s = world.state();
  const Box& box = world.box();
  const int n = s.size();
  Snapshot snap;
  snap.periodic_y = box.periodic_y;
  snap.width = static_cast<float>(box.width);
  snap.height = static_cast<float>(box.periodic_y ? box.height : box.y_top - box.y_bottom);
  snap.y_bottom = static_cast<float>(box.periodic_y ? 0.0 : box.y_bottom);
  snap.y_top = static_cast<float>(box.periodic_y ? box.height : box.y_top);
  snap.wall_radius = static_cast<float>(box.wall_radius);
  snap.n_free = s.n_free;
  snap.x.resize(n);
  snap.y.resize(n);
  snap.radius.resize(n);
  for (int i = 0; i < n; ++i) {
    snap.x[i] = static_cast<float>(s.x[i]);
    snap.y[i] = static_cast<float>(s.y[i]);
    snap.radius[i] = static_cast<float>(s.radius[i]);
  }
  snap.kind = s.kind;
  snap.contact_count.assign(n, 0);
  std::vector<double> fx(n, 0.0), fy(n, 0.0);

  const std::vector<Contact> contacts = world.contacts();
  if (options.contacts) snap.contacts.reserve(contacts.size());
  for (const Contact& c : contacts) {
    ++snap.contact_count[c.i];
    ++snap.contact_count[c.j];
    fx[c.i] += c.force * c.nx;
    fy[c.i] += c.force * c.ny;
    fx[c.j] -= c.force * c.nx;
    fy[c.j] -= c.force * c.ny;
    snap.max_force = std::max(snap.max_force, static_cast<float>(std::abs(c.force)));
    if (options.contacts) {
      SnapshotContact sc;
      sc.i = c.i;
      sc.j = c.j;
      sc.force = static_cast<float>(c.force);
      sc.xi = static_cast<float>(s.x[c.i]);
      sc.yi = static_cast<float>(s.y[c.i]);
      sc.xj = static_cast<float>(s.x[c.i] - c.branch_x);
      sc.yj = static_cast<float>(s.y[c.i] - c.branch_y);
      snap.contacts.push_back(sc);
    }
  }
  snap.force_sum.resize(n);
  for (int i = 0; i < n; ++i) snap.force_sum[i] = static_cast<float>(std::hypot(fx[i], fy[i]));

  snap.nu = std::acos(-1.0) * s.radius.head(s.n_free).square().sum() / box.area();
  const ContactSums sums = sum_contacts(s, box, contacts, world.settings().law.k_n);
  snap.z = sums.z;
  if (options.rattlers) {
    const Rattlers r = find_rattlers(s, contacts);
    snap.rattler.assign(r.is_rattler.begin(), r.is_rattler.end());
    snap.z_rattler_free = r.z;
  }
  // Walls: the mean of the two wall pressures; a periodic box: the virial.
  snap.pressure = box.periodic_y ? sums.pressure_virial
                                 : 0.5 * (world.wall_load().top + world.wall_load().bottom) / box.width;
  snap.time = world.time();
  snap.step = world.steps();
  return snap;
}

}  // namespace granular
