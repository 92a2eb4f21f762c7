#include "granular/measurement.hpp"

#include <fmt/format.h>

namespace granular {
namespace {

using K = MeasurementField::Kind;
using M = Measurement;

MeasurementField integer(const char* name, long long M::*p) { return {name, K::Integer, nullptr, p}; }
MeasurementField real(const char* name, double M::*p, K kind = K::Real) { return {name, kind, p, nullptr}; }

}  // namespace

const std::vector<MeasurementField>& measurement_fields() {
  static const std::vector<MeasurementField> fields = {
      integer("index", &M::index),
      integer("grid_index", &M::grid_index),
      integer("step", &M::step),
      real("time", &M::time),
      real("nu", &M::nu),
      real("nu_bulk", &M::nu_bulk),
      real("height", &M::height),
      real("Z", &M::z),
      real("Z_rattler_free", &M::z_rattler_free),
      integer("rattlers", &M::rattlers),
      integer("contacts", &M::contacts),
      integer("wall_contacts", &M::wall_contacts),
      real("E_p", &M::potential),
      real("E_k", &M::kinetic),
      real("P_top", &M::pressure_top),
      real("P_bottom", &M::pressure_bottom),
      real("P_virial", &M::pressure_virial),
      real("sigma_yy", &M::stress_yy),
      real("W_ext", &M::external_work),
      real("E_diss", &M::dissipated),
      real("ledger_residual", &M::ledger_residual),
      integer("relax_steps", &M::relax_steps),
      real("force_balance_max", &M::force_balance_max),
      real("force_balance_rms", &M::force_balance_rms),
      real("wall_pressure_mismatch", &M::wall_pressure_mismatch, K::Optional),
      real("isostatic_excess", &M::isostatic_excess, K::Count),
      integer("at_rest", &M::at_rest),
      integer("direction", &M::direction),
  };
  return fields;
}

std::string field_text(const MeasurementField& f, const Measurement& m, int digits) {
  if (f.kind == K::Integer) return fmt::format("{}", m.*f.integer);
  const double v = f.get(m);
  if ((f.kind == K::Optional || f.kind == K::Count) && std::isnan(v)) return "";  // does not apply
  if (f.kind == K::Count) return fmt::format("{:.0f}", v);
  return fmt::format("{:.{}g}", v, digits);
}

}  // namespace granular
