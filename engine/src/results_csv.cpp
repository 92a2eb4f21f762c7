#include "granular/results_csv.hpp"

#include <cmath>
#include <cstdio>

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
  char buf[40];
  bool first = true;
  for (const MeasurementField& f : measurement_fields()) {
    if (!first) row += ',';
    first = false;
    using K = MeasurementField::Kind;
    const double v = f.get(m);
    if (f.kind == K::Integer) {
      std::snprintf(buf, sizeof buf, "%lld", m.*f.integer);
    } else if ((f.kind == K::Optional || f.kind == K::Count) && std::isnan(v)) {
      continue;  // does not apply: an empty cell
    } else if (f.kind == K::Count) {
      std::snprintf(buf, sizeof buf, "%.0f", v);
    } else {
      std::snprintf(buf, sizeof buf, "%.17g", v);
    }
    row += buf;
  }
  return row;
}

void write_results(std::ostream& out, const std::vector<Measurement>& rows) {
  out << results_header() << '\n';
  for (const Measurement& m : rows) out << results_row(m) << '\n';
}

}  // namespace granular
