// One relaxed state's numbers (docs/physics.md, "What is measured"), and the one table
// of its fields that the results CSV, the checkpoint and the GUI all read.
#pragma once

#include <cmath>
#include <string>
#include <vector>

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
  long long rattlers = 0;  // free grains with < 3 contacts, removed repeatedly
  long long contacts = 0, wall_contacts = 0;
  double potential = 0.0, kinetic = 0.0;
  double pressure_top = 0.0, pressure_bottom = 0.0;  // wall force per unit length (springs)
  double pressure_virial = 0.0;  // (sigma_xx + sigma_yy) / 2
  double stress_yy = 0.0;        // virial sigma_yy: equals the wall pressure at rest
  double external_work = 0.0, dissipated = 0.0, ledger_residual = 0.0;
  long long relax_steps = 0;
  // The rest certificate (rest.hpp).
  double force_balance_max = 0.0, force_balance_rms = 0.0;
  double wall_pressure_mismatch = NAN;  // NaN in a periodic box
  double isostatic_excess = NAN;        // NaN without a backbone
  long long at_rest = 0;                // 1 when the state meets the tolerances
  long long direction = 1;              // +1 compressing, -1 decompressing (Experiment::reverse)
};

// A field: its CSV column name and where it lives. Exactly one of `real` and
// `integer` is set. An optional real is NaN when it does not apply (written as an
// empty CSV cell); a count is a real that holds a whole number or NaN.
struct MeasurementField {
  enum class Kind { Integer, Real, Optional, Count };
  const char* name;
  Kind kind;
  double Measurement::*real;
  long long Measurement::*integer;

  double get(const Measurement& m) const { return real ? m.*real : static_cast<double>(m.*integer); }
};

// Every field, in the CSV's column order (README, Outputs).
const std::vector<MeasurementField>& measurement_fields();

// A field's value as the CSV and the GUI's table show it: "" where it does not
// apply, a count as a whole number, a real with `digits` significant digits (17,
// the CSV's, reads back to the same double).
std::string field_text(const MeasurementField& f, const Measurement& m, int digits = 17);

}  // namespace granular
