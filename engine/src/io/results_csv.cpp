#include "granular/results_csv.hpp"

namespace granular {

std::string results_header() {
  std::string h;
  for (const MeasurementField& f : measurement_fields()) {
    if (!h.empty()) h += ',';
    h += f.name;
  }
  return h;
}

std::string results_row(const Measurement& m) {
  std::string row;
  bool first = true;
  for (const MeasurementField& f : measurement_fields()) {
    if (!first) row += ',';
    first = false;
    row += field_text(f, m);
  }
  return row;
}

void write_results(std::ostream& out, const std::vector<Measurement>& rows) {
  out << results_header() << '\n';
  for (const Measurement& m : rows) out << results_row(m) << '\n';
}

}  // namespace granular
