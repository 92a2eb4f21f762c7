// What is measured at a relaxed state (docs/physics.md, "What is measured").
#pragma once

#include <cmath>
#include <vector>

#include "granular/contact.hpp"
#include "granular/measurement.hpp"
#include "granular/rattlers.hpp"
#include "granular/rest.hpp"
#include "granular/world.hpp"

namespace granular {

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

// Everything at the state the world is in; the pressures and the virial are the
// springs' (k_n delta), the force a packing at rest holds.
Measurement measure(const World& w, double bulk_margin, const RestTolerance& tolerance = {});

}  // namespace granular
