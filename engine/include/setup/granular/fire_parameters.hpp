// FIRE's parameters, the one part of the settings that fire.hpp needs, in a header
// of its own so that fire.hpp need not include the whole settings model.
#pragma once

#include <string>
#include <vector>

namespace granular {

// FIRE's parameters: the values of FIRE 2.0 (Guenole, Noehring, Vaid, Houlle, Xie,
// Prakash & Bitzek, Comput. Mater. Sci. 175, 109584, 2020), which refines Bitzek,
// Koskinen, Gaehler, Moseler & Gumbsch, PRL 97, 170201, 2006. fire.hpp says what
// each does.
struct FireParameters {
  int n_min = 20;             // steps with P = F.v > 0 before dt may grow; also the initial delay
  double f_inc = 1.1;         // dt growth
  double f_dec = 0.5;         // dt cut when P <= 0
  double alpha_start = 0.25;  // mixing after a reset
  double f_alpha = 0.99;      // mixing decay
  double dt_max_factor = 10;  // dt_max = dt_max_factor * the scene's dt
  double dt_min_factor = 0.02;  // dt_min = dt_min_factor * the scene's dt

  // Every problem, each naming protocol.fire.<key>, the value and the fix.
  std::vector<std::string> validate() const;
};

}  // namespace granular
