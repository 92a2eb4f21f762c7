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
  std::string by;
  for (const auto& [c, n] : commits) by += fmt::format("{}`{}` ({} members)", by.empty() ? "" : ", ", c, n);
  s += fmt::format("with granular at commit `{}` on {}; the members were computed at {}. They took {} MD steps and "
                   "{:.1f} s of one core each summed; the run that completed the ensemble took {:.1f} s.\n\n",
                   build_commit(), machine_description(), by, steps, member_seconds, in.wall_seconds);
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
