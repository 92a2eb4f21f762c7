// What is measured at a relaxed state (physics.md, "What is measured").
#pragma once

#include <vector>

#include "granular/forces.hpp"
#include "granular/world.hpp"

namespace granular {

struct Measurement {
  long long index = 0;       // row number
  long long grid_index = -1; // k in nu = nu_start + k * step; -1 off the grid
  long long step = 0;
  double time = 0.0;
  double nu = 0.0;       // free grains' area / (W * packing_height)
  double nu_bulk = 0.0;  // in the band bulk_margin away from both walls (exact disk-band areas)
  double height = 0.0;   // packing_height
  double z = 0.0;        // contacts per free grain, free-wall contacts counted once
  double z_rattler_free = 0.0;
  int rattlers = 0;      // free grains with < 3 contacts, removed repeatedly
  long long contacts = 0, wall_contacts = 0;
  double potential = 0.0, kinetic = 0.0;
  double pressure_top = 0.0, pressure_bottom = 0.0;  // wall force per unit length
  double pressure_virial = 0.0;  // (sigma_xx + sigma_yy) / 2
  double stress_yy = 0.0;        // virial sigma_yy: equals the wall pressure at rest
  double external_work = 0.0, dissipated = 0.0, ledger_residual = 0.0;
  long long relax_steps = 0;
};

struct Rattlers {
  std::vector<char> is_rattler;  // per free grain
  int count = 0;
  long long backbone_contacts = 0;  // contacts among non-rattlers and walls
  double z = 0.0;                   // rattler-free Z
};
// Grains with fewer than 3 contacts (d + 1 in 2D) cannot be held in place by
// frictionless contacts; removing them can strand neighbours, so repeat.
Rattlers find_rattlers(const State& s, const std::vector<Contact>& contacts);

// Sums over the contact list that measurements and snapshots share.
struct ContactSums {
  long long contacts = 0, wall_contacts = 0;
  double z = 0.0;          // contacts per free grain, free-wall contacts counted once
  double potential = 0.0;  // 1/2 k_n sum delta^2
  double pressure_virial = 0.0, stress_yy = 0.0;
};
// The virial area is between the wall rows' centre lines: branch vectors of
// free-wall contacts end at the wall centres, and with that area sigma_yy equals
// the wall pressure exactly at rest.
ContactSums sum_contacts(const State& s, const Box& box, const std::vector<Contact>& contacts, double k_n);

// Area of a disk of radius r centred at height yc between heights a < b.
double disk_band_area(double yc, double r, double a, double b);

Measurement measure(const World& w, double bulk_margin);

}  // namespace granular
