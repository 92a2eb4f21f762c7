// Rattlers: grains the frictionless contacts cannot hold in place (docs/physics.md,
// "What is measured"), and the backbone that is left.
#pragma once

#include <vector>

#include "granular/contact.hpp"
#include "granular/state.hpp"

namespace granular {

struct Rattlers {
  std::vector<char> is_rattler;  // per free grain
  int count = 0;
  long long backbone_contacts = 0;  // contacts among non-rattlers and walls
  double z = 0.0;                   // rattler-free Z
};
// Grains with fewer than 3 contacts (d + 1 in 2D) cannot be held in place by
// frictionless contacts; removing them can strand neighbours, so repeat.
Rattlers find_rattlers(const State& s, const std::vector<Contact>& contacts);

}  // namespace granular
