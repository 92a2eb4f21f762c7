// The CSV of relaxed states: one row per Measurement (README, Outputs).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "granular/measurement.hpp"

namespace granular {

// The header line, the column names in order (no newline).
std::string results_header();
// One row, numbers with %.17g so the file round-trips to the same doubles.
std::string results_row(const Measurement& m);
void write_results(std::ostream& out, const std::vector<Measurement>& rows);

}  // namespace granular
