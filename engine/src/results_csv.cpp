#include "granular/results_csv.hpp"

#include <cstdio>

namespace granular {
namespace {

// One table drives both the header and the rows, so they cannot drift apart.
struct Column {
  const char* name;
  double (*get)(const Measurement&);
  bool integer;
};

const Column kColumns[] = {
    {"index", [](const Measurement& m) { return double(m.index); }, true},
    {"grid_index", [](const Measurement& m) { return double(m.grid_index); }, true},
    {"step", [](const Measurement& m) { return double(m.step); }, true},
    {"time", [](const Measurement& m) { return m.time; }, false},
    {"nu", [](const Measurement& m) { return m.nu; }, false},
    {"nu_bulk", [](const Measurement& m) { return m.nu_bulk; }, false},
    {"height", [](const Measurement& m) { return m.height; }, false},
    {"Z", [](const Measurement& m) { return m.z; }, false},
    {"Z_rattler_free", [](const Measurement& m) { return m.z_rattler_free; }, false},
    {"rattlers", [](const Measurement& m) { return double(m.rattlers); }, true},
    {"contacts", [](const Measurement& m) { return double(m.contacts); }, true},
    {"wall_contacts", [](const Measurement& m) { return double(m.wall_contacts); }, true},
    {"E_p", [](const Measurement& m) { return m.potential; }, false},
    {"E_k", [](const Measurement& m) { return m.kinetic; }, false},
    {"P_top", [](const Measurement& m) { return m.pressure_top; }, false},
    {"P_bottom", [](const Measurement& m) { return m.pressure_bottom; }, false},
    {"P_virial", [](const Measurement& m) { return m.pressure_virial; }, false},
    {"sigma_yy", [](const Measurement& m) { return m.stress_yy; }, false},
    {"W_ext", [](const Measurement& m) { return m.external_work; }, false},
    {"E_diss", [](const Measurement& m) { return m.dissipated; }, false},
    {"ledger_residual", [](const Measurement& m) { return m.ledger_residual; }, false},
    {"relax_steps", [](const Measurement& m) { return double(m.relax_steps); }, true},
};

}  // namespace

std::string results_header() {
  std::string h;
  for (const Column& c : kColumns) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h;
}

std::string results_row(const Measurement& m) {
  std::string row;
  char buf[40];
  for (const Column& c : kColumns) {
    if (!row.empty()) row += ',';
    const double v = c.get(m);
    if (c.integer) std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
    else std::snprintf(buf, sizeof buf, "%.17g", v);
    row += buf;
  }
  return row;
}

void write_results(std::ostream& out, const std::vector<Measurement>& rows) {
  out << results_header() << '\n';
  for (const Measurement& m : rows) out << results_row(m) << '\n';
}

}  // namespace granular
