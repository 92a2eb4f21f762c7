#include "granular/observables.hpp"

#include <algorithm>
#include <cmath>

namespace granular {

Rattlers find_rattlers(const State& s, const std::vector<Contact>& contacts) {
  const int n = s.n_free;
  Rattlers r;
  r.is_rattler.assign(static_cast<std::size_t>(n), 0);
  // Free-free adjacency (CSR) and contact counts; wall contacts count but walls
  // are never removed.
  std::vector<int> degree(static_cast<std::size_t>(n), 0), first(static_cast<std::size_t>(n) + 1, 0);
  for (const Contact& c : contacts) {
    ++degree[c.i];
    if (c.j < n) ++degree[c.j], ++first[c.i + 1], ++first[c.j + 1];
  }
  for (int i = 0; i < n; ++i) first[i + 1] += first[i];
  std::vector<int> adj(static_cast<std::size_t>(first[n])), fill(first.begin(), first.end() - 1);
  for (const Contact& c : contacts)
    if (c.j < n) adj[fill[c.i]++] = c.j, adj[fill[c.j]++] = c.i;
  std::vector<int> queue;
  for (int i = 0; i < n; ++i)
    if (degree[i] < 3) r.is_rattler[i] = 1, queue.push_back(i);
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    for (int k = first[i]; k < first[i + 1]; ++k) {
      const int j = adj[k];
      if (!r.is_rattler[j] && --degree[j] < 3) r.is_rattler[j] = 1, queue.push_back(j);
    }
  }
  for (int i = 0; i < n; ++i) r.count += r.is_rattler[i];
  long long ends = 0;
  for (const Contact& c : contacts) {
    const bool wall = c.j >= n;
    if (r.is_rattler[c.i] || (!wall && r.is_rattler[c.j])) continue;
    ++r.backbone_contacts;
    ends += wall ? 1 : 2;
  }
  const int kept = n - r.count;
  r.z = kept > 0 ? static_cast<double>(ends) / kept : 0.0;
  return r;
}

double disk_band_area(double yc, double r, double a, double b) {
  // Area of the disk below height yc + h: r^2 acos(-h/r) + h sqrt(r^2 - h^2).
  auto below = [r](double h) {
    h = std::clamp(h, -r, r);
    return r * r * std::acos(-h / r) + h * std::sqrt(std::max(0.0, r * r - h * h));
  };
  return std::max(0.0, below(b - yc) - below(a - yc));
}

ContactSums sum_contacts(const State& s, const Box& box, const std::vector<Contact>& contacts, double k_n) {
  ContactSums sums;
  double sxx = 0.0, syy = 0.0;
  long long ends = 0;
  for (const Contact& c : contacts) {
    const bool wall = c.j >= s.n_free;
    sums.contacts += 1;
    sums.wall_contacts += wall;
    ends += wall ? 1 : 2;
    sums.potential += 0.5 * k_n * c.overlap * c.overlap;
    sxx += c.force * c.nx * c.branch_x;
    syy += c.force * c.ny * c.branch_y;
  }
  sums.z = s.n_free > 0 ? static_cast<double>(ends) / s.n_free : 0.0;
  const double virial_area = box.periodic_y ? box.width * box.height : box.width * (box.y_top - box.y_bottom);
  sums.stress_yy = syy / virial_area;
  sums.pressure_virial = 0.5 * (sxx + syy) / virial_area;
  return sums;
}

Measurement measure(const World& w, double bulk_margin) {
  const State& s = w.state();
  const Box& box = w.box();
  const int n = s.n_free;
  Measurement m;
  m.step = w.steps();
  m.time = w.time();
  m.height = box.packing_height();
  const double pi = std::acos(-1.0);
  const double free_area = pi * s.radius.head(n).square().sum();
  m.nu = free_area / box.area();

  if (box.periodic_y) {
    m.nu_bulk = m.nu;
  } else {
    const double a = box.y_bottom + box.wall_radius + bulk_margin;
    const double b = box.y_top - box.wall_radius - bulk_margin;
    if (b > a) {
      double area = 0.0;
      for (int i = 0; i < n; ++i) area += disk_band_area(s.y[i], s.radius[i], a, b);
      m.nu_bulk = area / (box.width * (b - a));
    } else {
      m.nu_bulk = NAN;  // the walls are closer than two margins: no bulk band
    }
  }

  const std::vector<Contact> contacts = w.contacts();
  const ContactSums sums = sum_contacts(s, box, contacts, w.settings().law.k_n);
  m.contacts = sums.contacts;
  m.wall_contacts = sums.wall_contacts;
  m.z = sums.z;
  m.potential = sums.potential;
  m.stress_yy = sums.stress_yy;
  m.pressure_virial = sums.pressure_virial;
  const Rattlers r = find_rattlers(s, contacts);
  m.rattlers = r.count;
  m.z_rattler_free = r.z;

  if (!box.periodic_y) {
    m.pressure_top = w.wall_load().top / box.width;
    m.pressure_bottom = w.wall_load().bottom / box.width;
  } else {
    m.pressure_top = m.pressure_bottom = m.pressure_virial;
  }
  m.kinetic = w.kinetic_energy();
  const EnergyLedger& l = w.ledger();
  m.external_work = l.external_work;
  m.dissipated = l.dissipated;
  m.ledger_residual = l.residual();
  return m;
}

}  // namespace granular
