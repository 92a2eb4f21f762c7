#include "ensemble_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "granular/build_info.hpp"

namespace granular::app {
namespace {

std::string num(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "-"; }
std::string pm(double v, double e, int digits) {
  return std::isfinite(v) ? num(v, digits) + (std::isfinite(e) ? " ± " + num(e, digits) : "") : "-";
}

std::string g4(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "-"; }

// How far a measured exponent lies from the literature's, in its errors.
std::string against(const PooledFit& f, double expected, const char* value) {
  if (!f.fit.ok) return fmt::format("could not be fitted ({})", f.fit.reason);
  const std::string m = pm(f.fit.exponent, f.exponent_err, 3);
  if (!std::isfinite(f.exponent_err) || !(f.exponent_err > 0)) return m + " (no error: too few seeds)";
  const double k = std::fabs(f.fit.exponent - expected) / f.exponent_err;
  return k <= 2.0 ? fmt::format("{}, within {:.1f} errors of {}", m, k, value)
                  : fmt::format("{}, {:.1f} errors from {}", m, k, value);
}

// The members' mean of f(point) at the k-th dnu (finite values only).
template <class F>
double mean_at(const std::vector<const MemberResult*>& rs, std::size_t k, F f) {
  double s = 0.0;
  int n = 0;
  for (const MemberResult* r : rs)
    if (k < r->above.size() && std::isfinite(f(*r, r->above[k]))) s += f(*r, r->above[k]), ++n;
  return n ? s / n : NAN;
}

std::string mechanics_section(const ReportInputs& in) {
  if (in.sizes.empty()) return "";
  const bool periodic = in.sizes.front().periodic;
  const char* G = periodic ? "G" : "k_∥";
  const char* B = periodic ? "B" : "k_⊥";
  std::string s = "## Mechanics\n\n";
  s += fmt::format(
      "Each state above ν_J is measured as `granular moduli --above-jam` measures it: with the "
      "scene's masses, relaxed on by FIRE to a force balance of 10⁻⁷, {} by linear response from the Hessian "
      "with the non-affine relaxation, and D(ω), the modes of the dynamical matrix on {} log-spaced bins a decade, "
      "counted without computing them: the modes below a bin edge ω_e are the negative pivots of a sparse LDLᵀ of "
      "D − ω_e² I (Sylvester's law of inertia; the same counts as the eigenvalues give); ω* is the lowest ω at which "
      "D(ω) reaches half its plateau, the plateau being D's median between the lowest mode and half the peak's ω. {} "
      "The exponents are fitted to the seeds' means at each Δν (a single state's {} may be negative, "
      "and a fit on logarithms would drop it), their errors the standard deviation over 1000 bootstrap resamples "
      "of the seeds. One state's ω* is often unresolved: D(ω) is on its plateau from the lowest mode up, so ω* lies "
      "at or below that mode (the box's lowest frequency); so ω* is read off D(ω) added up over the seeds at each Δν, "
      "as Silbert et al. read it off D averaged over packings, bootstrapped over the seeds too, and the seeds' own "
      "resolved values are fitted beside it. The mechanics took {:.1f} s of the members' {:.1f} s.\n\n",
      periodic ? "B, G_simple (x += γ y) and G_pure (x (1 + ε), y (1 − ε))"
               : "the top wall's normal and shear stiffness per unit length, k_⊥ and k_∥,",
      kDosBinsPerDecade,
      periodic ? "G is the shear modulus averaged over the directions of shear, (G_simple + G_pure)/2 (the two "
                 "diagonal elements of the deviatoric stiffness, equal in an isotropic medium)."
               : "Between walls k_∥ takes G's place and k_⊥ B's.",
      G,
      [&] {
        double t = 0;
        for (const EnsembleSummary& e : in.sizes) t += e.mechanics_seconds;
        return t;
      }(),
      [&] {
        double t = 0;
        for (const MemberResult& r : in.members) t += r.seconds;
        return t;
      }());
  s += fmt::format("| N | {0} ∝ Δν^γ | {1} (mean ± sd) | {1}'s means, max/min | {1} ∝ Δν^x | ω* ∝ Δν^x (pooled D) "
                   "| ω* ∝ Δν^x (seeds') | {0} < 0 | unstable | no backbone |\n"
                   "|---|---|---|---|---|---|---|---|---|---|\n",
                   G, B);
  for (const EnsembleSummary& e : in.sizes)
    s += fmt::format("| {} | {} | {} ± {} | {} | {} | {} | {} | {} of {} | {} | {} |\n", e.grains,
                     pm(e.shear.fit.exponent, e.shear.exponent_err, 3), g4(e.bulk_mean), g4(e.bulk_sd),
                     num(e.bulk_ratio, 3), pm(e.compression.fit.exponent, e.compression.exponent_err, 3),
                     pm(e.omega_star.fit.exponent, e.omega_star.exponent_err, 3),
                     pm(e.omega_star_seeds.fit.exponent, e.omega_star_seeds.exponent_err, 3), e.shear_negative,
                     e.states, e.unstable, e.floppy);
  s += fmt::format("\nAt each Δν, the means over the seeds{}:\n\n| N | Δν | {} | {} | {}/{} |{} ω* (pooled D) | ω* "
                   "resolved | {} < 0 |\n|---|---|---|---|---|{}---|---|---|\n",
                   periodic ? " (G_simple and G_pure apart too)" : "", G, B, G, B,
                   periodic ? " G_simple | G_pure |" : "", G, periodic ? "---|---|" : "");
  for (const EnsembleSummary& e : in.sizes) {
    std::vector<const MemberResult*> rs;
    for (const MemberResult& r : in.members)
      if (r.grains == e.grains) rs.push_back(&r);
    if (rs.empty()) continue;
    for (std::size_t k = 0; k < rs.front()->above.size(); ++k) {
      const auto g = [](const MemberResult& r, const AbovePoint& a) { return a.shear(r.periodic); };
      const auto b = [](const MemberResult& r, const AbovePoint& a) { return a.compression(r.periodic); };
      const auto ratio = [](const MemberResult& r, const AbovePoint& a) {
        return a.shear(r.periodic) / a.compression(r.periodic);
      };
      int negative = 0, resolved = 0;
      for (const MemberResult* r : rs)
        if (k < r->above.size()) negative += r->above[k].shear(r->periodic) < 0, resolved += r->above[k].omega_star_resolved();
      std::string apart;
      if (periodic)
        apart = fmt::format(" {} | {} |", g4(mean_at(rs, k, [](const MemberResult&, const AbovePoint& a) { return a.shear_simple; })),
                            g4(mean_at(rs, k, [](const MemberResult&, const AbovePoint& a) { return a.shear_pure; })));
      s += fmt::format("| {} | {:.4g} | {} | {} | {} |{} {} | {} of {} | {} of {} |\n", e.grains, rs.front()->above[k].dnu,
                       g4(mean_at(rs, k, g)), g4(mean_at(rs, k, b)), g4(mean_at(rs, k, ratio)), apart,
                       k < e.omega_star_pooled.y.size() ? g4(e.omega_star_pooled.y[k]) : "-", resolved, rs.size(),
                       negative, rs.size());
    }
  }
  s += "\nModuli in k_n per unit area (periodic; the stiffnesses per unit length of wall), ω in 1/t0; the states of "
       "each member in `members/*_above.csv`.\n\n";

  // Against the literature, with the numbers above.
  s += "### Against the literature\n\n";
  for (const EnsembleSummary& e : in.sizes) {
    s += fmt::format("- **N = {}**: {} ∝ Δν^γ with γ = {} (O'Hern et al., PRE 68, 011306, 2003: ½ for harmonic "
                     "springs); {} ∝ Δν^x with x = {} and its means over the Δν within a factor {} (O'Hern et al.: "
                     "B jumps to a finite value at ν_J and stays about constant, x = 0); ω* ∝ Δν^x with x = {} from the "
                     "pooled D(ω) ({} of {} Δν resolved) and {} from the seeds' own (Silbert, Liu & Nagel, PRL 95, "
                     "098301, 2005: ½).\n",
                     e.grains, G, against(e.shear, 0.5, "½"), B, against(e.compression, 0.0, "0"), num(e.bulk_ratio, 2),
                     against(e.omega_star, 0.5, "½"), e.omega_star.fit.points, e.omega_star_pooled.x.size(),
                     pm(e.omega_star_seeds.fit.exponent, e.omega_star_seeds.exponent_err, 3));
  }
  long long negative = 0, states = 0, simple = 0, pure = 0, unstable = 0, floppy = 0, stable_negative = 0;
  for (const EnsembleSummary& e : in.sizes)
    negative += e.shear_negative, states += e.states, simple += e.shear_simple_negative, pure += e.shear_pure_negative,
        unstable += e.unstable, floppy += e.floppy;
  for (const MemberResult& r : in.members)
    for (const AbovePoint& a : r.above) stable_negative += a.shear(r.periodic) < 0 && a.negative_modes == 0;
  if (periodic)
    s += fmt::format("- **Negative shear moduli**: {} of {} states have G < 0 ({} with G_simple < 0, {} with G_pure "
                     "< 0), reported as computed, never clipped (the table above gives them per Δν). {} of those had "
                     "every Hessian eigenvalue positive: stable in their fixed box, unstable once the box may shear "
                     "along some direction, as Dagois-Bohy et al. (PRL 109, 095703, 2012) found for finite packings "
                     "near ν_J, a share that shrinks as the packing grows and is compressed further. {} state(s) had a "
                     "negative Hessian eigenvalue (a saddle, not a minimum) and {} no rigid backbone at all (a "
                     "compression that let the packing unjam: every modulus 0 by definition).\n",
                     negative, states, simple, pure, stable_negative, unstable, floppy);
  else
    s += fmt::format("- **Negative stiffnesses**: {} of {} states have k_∥ < 0; {} had a negative Hessian eigenvalue "
                     "and {} no rigid backbone (every stiffness 0 by definition).\n",
                     negative, states, unstable, floppy);
  s += "- **Where ω* can be read**: a box of N grains has its lowest mode at a frequency that falls more slowly with "
       "Δν than ω* does, so at the smallest Δν the plateau of D(ω) reaches down to the lowest mode and ω* lies "
       "below the spectrum: those points are left out of the fits, not set to the lowest mode. The larger the "
       "packing, the lower the Δν down to which ω* can be read.\n\n";
  return s;
}

}  // namespace

std::string ensemble_report(const ReportInputs& in) {
  long long steps = 0;
  double member_seconds = 0;
  for (const MemberResult& r : in.members) steps += r.steps, member_seconds += r.seconds;
  std::string s = fmt::format("# Ensemble of `{}`: {} members\n\n", in.scene_name, in.members.size());
  s += "Made by\n\n```\n" + in.command + "\n```\n\n";
  // Which builds computed the members (a resumed ensemble may hold several).
  std::vector<std::pair<std::string, int>> commits;
  for (const MemberResult& r : in.members) {
    auto it = std::find_if(commits.begin(), commits.end(), [&](const auto& c) { return c.first == r.commit; });
    if (it == commits.end()) commits.emplace_back(r.commit, 1);
    else ++it->second;
  }
  std::vector<std::pair<std::string, int>> machines;  // and where (a cluster's nodes)
  for (const MemberResult& r : in.members) {
    auto it = std::find_if(machines.begin(), machines.end(), [&](const auto& c) { return c.first == r.machine; });
    if (it == machines.end()) machines.emplace_back(r.machine, 1);
    else ++it->second;
  }
  std::string by, where;
  for (const auto& [c, n] : commits) by += fmt::format("{}`{}` ({} members)", by.empty() ? "" : ", ", c, n);
  for (const auto& [m, n] : machines) where += fmt::format("{}{} ({} members)", where.empty() ? "" : ", ", m, n);
  s += fmt::format("with granular at commit `{}` on {}; the members were computed at {}, on {}. They took {} MD "
                   "steps and {:.1f} s of one core each summed; the run that completed the ensemble took {:.1f} s.\n\n",
                   build_commit(), machine_description(), by, where, steps, member_seconds, in.wall_seconds);
  s += "Each member (a seed at a size) runs the scene's certified sweep, finds its own jamming point ν_J by "
       "bisection from its state at rest at `protocol.nu_start` (bracket " +
       fmt::format("{:g}", in.tolerance) +
       " in ν), and is then compressed to ν_J + Δν for Δν =";
  for (std::size_t i = 0; i < in.dnu.size(); ++i) s += fmt::format("{} {:.4g}", i ? "," : "", in.dnu[i]);
  s += ", every state relaxed by FIRE to certified rest. Z_c and P_J are the member's own Z_rf and P at ν_J; the "
       "exponents are the pooled least-squares fits on log-log axes over all seeds, their errors the standard "
       "deviation over 1000 bootstrap resamples of the seeds: the number of contacts above the isostatic count "
       "∝ Δν^β_iso (N′(Z_rf − Z_iso)/2, the literature's Z − Z_c ∝ Δν^½), Z_rf − Z_c ∝ Δν^β (Z_c the member's own at ν_J, which "
       "already holds some excess contacts) and P − P_J ∝ Δν^ψ.\n\n";

  s += "## Summary\n\n| N | seeds | ν_J | ν_c (sweep) | Z_c | β_iso | β | ψ |\n|---|---|---|---|---|---|---|---|\n";
  for (const EnsembleSummary& e : in.sizes)
    s += fmt::format("| {} | {} | {} | {} ({} seeds) | {} | {} | {} | {} |\n", e.grains, e.members,
                     pm(e.nu_j_mean, e.nu_j_sd, 4), pm(e.nu_c_mean, e.nu_c_sd, 4), e.nu_c_members,
                     pm(e.z_c_mean, e.z_c_sd, 3), pm(e.beta_iso.fit.exponent, e.beta_iso.exponent_err, 3),
                     pm(e.beta.fit.exponent, e.beta.exponent_err, 3), pm(e.psi.fit.exponent, e.psi.exponent_err, 3));
  s += "\nν_J, ν_c and Z_c: mean ± standard deviation over the seeds; β and ψ: pooled fit ± bootstrap error. "
       "The same numbers in full precision: `summary.csv`.\n\n";

  s += mechanics_section(in);
  s += "## Plots\n\n";
  if (!in.plots_missing.empty()) s += "The plots were not drawn: " + in.plots_missing + "\n\n";
  for (const render::EnsemblePlot& p : in.plots) s += fmt::format("![{0}]({1})\n\n*{0}* (`{1}`)\n\n", p.caption, p.file);

  s += "## Seeds\n\n| seed | N | ν_J | Z_c | P_J | ν_c onset | ν_c fit | β | ψ | MD steps | s |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MemberResult& r : in.members)
    s += fmt::format("| {} | {} | {} | {} | {:.3g} | {} | {} | {} | {} | {} | {:.1f} |\n", r.member.seed, r.grains,
                     num(r.nu_j, 5), num(r.z_c, 3), r.pressure_at_j, r.sweep.z_found ? num(r.sweep.z_nu_c, 4) : "-",
                     r.sweep.p_found ? num(r.sweep.p_nu_c, 4) : "-", num(r.beta.exponent, 3), num(r.psi.exponent, 3),
                     r.steps, r.seconds);
  s += "\nIn full precision: `seeds.csv`; each member's sweep (`members/*.csv`, the results CSV), its compressions "
       "above ν_J (`members/*_above.csv`) and its result (`members/*.json`).\n\n";
  s += "## The scene\n\n```toml\n" + in.scene_toml + "```\n";
  return s;
}

}  // namespace granular::app
