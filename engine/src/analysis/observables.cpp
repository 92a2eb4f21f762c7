#include "granular/observables.hpp"

#include <algorithm>
#include <cmath>

namespace granular {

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
    const double f = k_n * c.overlap;  // the spring's share: the stress a packing at rest holds
    sxx += f * c.nx * c.branch_x;
    syy += f * c.ny * c.branch_y;
  }
  sums.z = s.n_free > 0 ? static_cast<double>(ends) / s.n_free : 0.0;
  const double virial_area = box.periodic_y ? box.width * box.height : box.width * (box.y_top - box.y_bottom);
  sums.stress_yy = syy / virial_area;
  sums.pressure_virial = 0.5 * (sxx + syy) / virial_area;
  return sums;
}

Measurement measure(const World& w, double bulk_margin, const RestTolerance& tolerance) {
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

  const RestCertificate rest =
      certify_rest(s, box, contacts, r, w.settings().law.k_n, w.mean_kinetic_energy(), tolerance);
  m.force_balance_max = rest.force_balance_max;
  m.force_balance_rms = rest.force_balance_rms;
  m.wall_pressure_mismatch = rest.wall_pressure_mismatch;
  m.isostatic_excess = rest.isostatic_excess;
  m.at_rest = rest.at_rest ? 1 : 0;

  if (!box.periodic_y) {
    m.pressure_top = rest.load_top / box.width;
    m.pressure_bottom = rest.load_bottom / box.width;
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
