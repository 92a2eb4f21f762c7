// granular moduli: the rigidity of states at rest as measured moduli (moduli.hpp)
// and their vibrational modes (spectrum.hpp).
//
//   granular moduli SCENE [--set KEY=VALUE]... [--seed N] [--at-nu NU,...]
//                         [--above-jam DNU,...] [--modes K] [--out CSV]
//                         [--spectrum DIR] [--quiet]
//   granular moduli --configuration FRAME.xyz [--modes K] [--out CSV] [--spectrum DIR]
//
// Which states. Without --at-nu or --above-jam: every state at rest the scene's
// sweep records (as `granular run`), so G and B are seen to rise from 0 where the
// packing turns rigid. --at-nu: only the sweep's states at those nu (on its grid).
// --above-jam: the packing's jamming point nu_J found as `granular jam` finds it,
// then the states nu_J + DNU, each compressed from the one before and relaxed by
// FIRE (as an ensemble member's). --configuration: one state at rest from an
// extended XYZ frame (--trajectory, the GUI's Export frame), with its cell.
// One CSV row per state, written whole at the end; with --spectrum DIR, each
// state's modes, D(omega) as CSV and a D(omega) picture.
#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "front_door.hpp"
#include "granular/atomic_file.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/extxyz_reader.hpp"
#include "granular/jamming.hpp"
#include "granular/mechanics.hpp"
#include "granular/nu_c.hpp"
#include "granular/observables.hpp"
#include "granular/rest.hpp"
#include "render/ensemble_plots.hpp"
#include "render/render_error.hpp"

namespace granular::app {
namespace {

struct ModuliArgs {
  std::string scene;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  bool has_seed = false;
  std::vector<double> at_nu, above_jam;
  std::string configuration;
  int modes = 1;
  std::string out, spectrum_dir;
  bool quiet = false;
};

// One state measured: where it came from, its rest certificate, its mechanics.
struct Row {
  double nu = NAN, dnu = NAN;
  Measurement m;
  Mechanics mech;
};

std::string cell(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); }

std::string csv_text(const std::vector<Row>& rows) {
  std::string out =
      "nu,dnu,grains,backbone,Z_rattler_free,P,force_balance_max,polish_steps,isostatic_excess,B,G_simple,G_pure,"
      "B_affine,G_simple_affine,G_pure_affine,wall_normal_stiffness,wall_shear_stiffness,wall_normal_affine,"
      "wall_shear_affine,lowest_eigenvalue,negative_modes,omega_star,note\n";
  for (const Row& r : rows) {
    const ElasticModuli& e = r.mech.moduli;
    std::string note = r.mech.note;
    std::replace(note.begin(), note.end(), ',', ';');
    out += fmt::format("{:.10g},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.nu,
                       cell(r.dnu), e.grains, e.backbone, cell(r.mech.z_rattler_free), cell(e.pressure),
                       cell(r.mech.force_balance), r.mech.polish_steps, cell(r.mech.isostatic_excess), cell(e.bulk),
                       cell(e.shear_simple), cell(e.shear_pure), cell(e.bulk_affine), cell(e.shear_simple_affine),
                       cell(e.shear_pure_affine), cell(e.wall_normal_stiffness), cell(e.wall_shear_stiffness),
                       cell(e.wall_normal_affine), cell(e.wall_shear_affine), cell(r.mech.lowest_eigenvalue),
                       r.mech.negative_modes, cell(r.mech.omega_star), note);
  }
  return out;
}

std::string summary_line(const Row& r) {
  const ElasticModuli& e = r.mech.moduli;
  std::string s = fmt::format("nu = {:.6f}", r.nu);
  if (std::isfinite(r.dnu)) s += fmt::format(" (nu_J + {:.3g})", r.dnu);
  s += fmt::format(": backbone {} of {}, Z_rf = {:.3f}", e.backbone, e.grains, r.mech.z_rattler_free);
  if (e.periodic)
    s += fmt::format(", B = {:.4g}, G_simple = {:.4g}, G_pure = {:.4g}", e.bulk, e.shear_simple, e.shear_pure);
  else
    s += fmt::format(", wall stiffness normal {:.4g}, shear {:.4g} per unit length", e.wall_normal_stiffness,
                     e.wall_shear_stiffness);
  if (std::isfinite(r.mech.lowest_eigenvalue)) s += fmt::format(", lowest omega^2 = {:.4g}", r.mech.lowest_eigenvalue);
  if (std::isfinite(r.mech.omega_star)) s += fmt::format(", omega* = {:.3g}", r.mech.omega_star);
  if (!r.mech.note.empty()) s += " (" + r.mech.note + ")";
  return s;
}

// DIR/state_K_modes.csv, DIR/state_K_dos.csv and DIR/state_K_dos.png.
void write_spectrum(const std::string& dir, std::size_t k, const Row& r, bool& pictures) {
  const std::string base = fmt::format("{}/state_{:03d}", dir, k);
  const Spectrum& sp = r.mech.modes;
  std::string modes = "mode,eigenvalue,omega,participation\n";
  for (std::size_t i = 0; i < sp.eigenvalues.size(); ++i)
    modes += fmt::format("{},{:.17g},{:.17g},{:.17g}\n", i, sp.eigenvalues[i], sp.omega(i), sp.participation[i]);
  write_file_atomically(base + "_modes.csv", modes, "choose another --spectrum DIR");
  const DensityOfStates& d = r.mech.dos;
  if (d.density.empty()) return;
  std::string dos = "omega_lower,omega_upper,omega,count,density\n";
  for (std::size_t b = 0; b < d.density.size(); ++b)
    dos += fmt::format("{:.10g},{:.10g},{:.10g},{},{:.10g}\n", d.lower[b], d.upper[b], d.centre[b], d.count[b],
                       d.density[b]);
  write_file_atomically(base + "_dos.csv", dos, "choose another --spectrum DIR");
  if (!pictures) return;
  render::PlotSpec spec;
  spec.title = fmt::format("D(omega) at nu = {:.4f}", r.nu);
  spec.x = {"omega (1 / t0)", true};
  spec.y = {"D(omega)", true};
  render::PlotSeries s;
  s.kind = render::PlotSeries::Kind::Markers;
  s.label = fmt::format("{} modes", sp.eigenvalues.size());
  for (std::size_t b = 0; b < d.density.size(); ++b)
    if (d.count[b] > 0) s.x.push_back(d.centre[b]), s.y.push_back(d.density[b]);
  spec.series.push_back(s);
  if (std::isfinite(r.mech.omega_star)) {
    render::PlotSeries star;
    star.kind = render::PlotSeries::Kind::Dashed;
    star.label = fmt::format("omega* = {:.3g}", r.mech.omega_star);
    star.colour = {240, 170, 60};
    const double lo = *std::min_element(s.y.begin(), s.y.end()), hi = *std::max_element(s.y.begin(), s.y.end());
    star.x = {r.mech.omega_star, r.mech.omega_star};
    star.y = {lo, hi};
    spec.series.push_back(star);
  }
  spec.notes = {"fraction of the modes per unit omega, on log-spaced bins (8 a decade)"};
  try {
    render::write_ensemble_plots(dir, {{fmt::format("state_{:03d}_dos.png", k), "", spec}});
  } catch (const render::GraphicsError& e) {
    std::cerr << "granular: warning: no D(omega) pictures (" << e.what() << "); the CSV files are written\n";
    pictures = false;
  }
}

Row measure_row(const World& w, double bulk_margin, const RestTolerance& tol, const MechanicsOptions& o) {
  Row r;
  r.m = measure(w, bulk_margin, tol);
  r.nu = r.m.nu;
  r.mech = measure_mechanics(w, o);
  return r;
}

// The sweep's grid index of each --at-nu target (as `granular render --at-nu`
// asks, the targets must be states it records).
std::vector<long long> grid_targets(const Settings& s, const std::vector<double>& targets) {
  const ProtocolSettings& p = s.protocol;
  std::vector<long long> k_of;
  for (double t : targets) {
    if (!(t > 0.0 && t < 1.0))
      throw Error(ErrorKind::Scene, fmt::format("--at-nu {:.10g}: must be a packing fraction in (0, 1), e.g. --at-nu 0.86", t));
    if (p.step_unit != StepUnit::PackingFraction)
      throw Error(ErrorKind::Scene, "--at-nu needs a sweep on a nu grid (protocol.step_unit = \"nu\"); this one "
                                    "records every relaxed state: leave --at-nu out to measure them all");
    const double k = (t - p.nu_start) / p.step;
    const long long last = std::llround((p.nu_end - p.nu_start) / p.step);
    if (std::fabs(k - std::round(k)) > 1e-6 || std::llround(k) < 0 || std::llround(k) > last)
      throw Error(ErrorKind::Scene,
                  fmt::format("--at-nu {:.10g} is not a state this sweep records (nu = {:.4g}, {:.4g}, ... {:.4g}, "
                              "steps of {:g}); choose one of them or change protocol.nu_start, step or nu_end with --set",
                              t, p.nu_start, p.nu_start + p.step, p.nu_end, p.step));
    k_of.push_back(std::llround(k));
  }
  return k_of;
}

std::vector<Row> rows_of_sweep(const Settings& settings, const ModuliArgs& a, const MechanicsOptions& o) {
  const std::vector<long long> wanted_k = grid_targets(settings, a.at_nu);
  std::vector<Row> rows;
  Experiment e(settings);
  for (const std::string& w : e.warnings()) std::cerr << "granular: warning: " << w << "\n";
  const auto wanted = [&](const Measurement& m) {
    if (wanted_k.empty()) return true;
    return m.direction > 0 && std::find(wanted_k.begin(), wanted_k.end(), m.grid_index) != wanted_k.end();
  };
  while (!e.done())
    e.advance(1 << 14, [&](const Measurement& m, const World& w) {
      if (!wanted(m)) return;
      Row r;
      r.m = m;
      r.nu = m.nu;
      r.mech = measure_mechanics(w, o);
      if (!a.quiet) std::cerr << "granular: moduli: " << summary_line(r) << "\n";
      rows.push_back(std::move(r));
    });
  return rows;
}

std::vector<Row> rows_above_jamming(const Settings& settings, const ModuliArgs& a, const MechanicsOptions& o) {
  std::vector<double> dnu = a.above_jam;
  std::sort(dnu.begin(), dnu.end());
  for (double d : dnu)
    if (!(d > 0.0 && d < 0.2))
      throw Error(ErrorKind::Scene,
                  fmt::format("--above-jam {:.6g}: must be a distance in nu above the jamming point in (0, 0.2), e.g. "
                              "--above-jam 1e-3,1e-2",
                              d));
  // The packing at the window's low end, then the finder, as `granular jam`.
  JamOptions jo;
  jo.nu_low = settings.protocol.nu_start;
  jo.nu_high = settings.protocol.nu_end;
  jo.step = settings.protocol.step_unit == StepUnit::PackingFraction ? settings.protocol.step : 0.01;
  Settings start = settings;
  start.protocol.nu_start = start.protocol.nu_end = jo.nu_low;
  start.protocol.step_unit = StepUnit::PackingFraction;
  Experiment e(start);
  for (const std::string& w : e.warnings()) std::cerr << "granular: warning: " << w << "\n";
  while (!e.done()) e.advance(1 << 14);
  JammingFinder finder(settings, e.stability(), e.world(), jo);
  while (!finder.advance(1 << 14)) {
  }
  if (!a.quiet) std::cerr << fmt::format("granular: moduli: nu_J = {:.6f}\n", finder.nu_j());
  CompressionAboveJamming above(finder.jammed_state(), finder.nu_j(), settings.protocol);
  std::vector<Row> rows;
  for (double d : dnu) {
    above.advance_to(d, {}, "moduli");
    // The modes with the scene's masses; the minimum is the same.
    const World model = with_model_inertia(above.world(), finder.jammed_state());
    Row r = measure_row(model, settings.box.bulk_margin, rest_tolerance(above.protocol()), o);
    r.dnu = d;
    if (!a.quiet) std::cerr << "granular: moduli: " << summary_line(r) << "\n";
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<Row> rows_of_frame(const ModuliArgs& a, const MechanicsOptions& o) {
  ExtXyzFrame f = read_extxyz_frame(a.configuration);
  if (!f.has_mass) {
    // Without masses the modes would be undefined: the area rule, as scenes default.
    for (int i = 0; i < f.state.n_free; ++i) {
      f.state.mass[i] = std::pow(f.state.radius[i] / 0.5, 2);
      f.state.inv_mass[i] = 1.0 / f.state.mass[i];
    }
  }
  WorldSettings ws;
  ws.law = f.law;
  const World w(f.state, f.box, ws);
  const RestTolerance tol;  // the defaults: kinetic 1e-6, force 1e-3
  // At rest first: the polish would otherwise take up to its step limit and
  // hide the cause.
  Row r;
  r.m = measure(w, 0.0, tol);
  r.nu = r.m.nu;
  if (!r.m.at_rest)
    throw Error(ErrorKind::Input,
                fmt::format("{}: the state is not at rest ({}): moduli describe a state at mechanical equilibrium. "
                            "Give a frame recorded at rest (relaxed=T: a state the sweep records, or the GUI's Export "
                            "frame while paused at rest)",
                            a.configuration, describe_residual(Relaxer::certify(w, ProtocolSettings{}), tol)));
  r.mech = measure_mechanics(w, o);
  return {r};
}

int run_moduli(const ModuliArgs& a) {
  const auto usage = [](const std::string& why) {
    print_error(why);
    return kExitUsage;
  };
  if (a.configuration.empty() == a.scene.empty())
    return usage("give a SCENE or --configuration FRAME.xyz (one of them)");
  if (!a.configuration.empty() && (!a.at_nu.empty() || !a.above_jam.empty() || !a.sets.empty() || a.has_seed))
    return usage("--configuration measures the one state in its file: --at-nu, --above-jam, --set and --seed "
                 "choose states of a SCENE");
  if (!a.at_nu.empty() && !a.above_jam.empty())
    return usage("--at-nu (states of the sweep) and --above-jam (states above nu_J) are two ways to choose: give one");
  MechanicsOptions o;
  o.modes = a.modes;
  o.spectrum = !a.spectrum_dir.empty();
  o.mode_vectors = false;

  std::string out = a.out;
  Settings settings;
  if (a.configuration.empty()) {
    settings = resolve_scene(a.scene, a.sets, a.has_seed ? std::optional<std::uint64_t>(a.seed) : std::nullopt);
    o.force_floor = settings.protocol.force_floor;
    if (out.empty()) out = settings.name + "_moduli.csv";
  } else if (out.empty()) {
    out = std::filesystem::path(a.configuration).stem().string() + "_moduli.csv";
  }
  std::vector<FileRole> files = scene_inputs(a.scene, settings);
  files.push_back({"--configuration (the frame)", a.configuration, false});
  files.push_back({"--out (the moduli CSV)", out, true});
  if (const std::string why = same_file_problem(files); !why.empty()) return usage(why);
  if (const std::string why = output_problem(out, true); !why.empty())
    throw Error(ErrorKind::Output, "cannot write the moduli to '" + out + "': " + why + ". Choose another path with --out CSV.");
  if (!a.spectrum_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.spectrum_dir, ec);
    if (ec || !std::filesystem::is_directory(a.spectrum_dir))
      throw Error(ErrorKind::Output, "cannot make the --spectrum folder '" + a.spectrum_dir + "': " +
                                         (ec ? ec.message() : "a file of that name is in the way") +
                                         ". Choose another folder.");
  }

  const std::vector<Row> rows = !a.configuration.empty() ? rows_of_frame(a, o)
                                : !a.above_jam.empty()   ? rows_above_jamming(settings, a, o)
                                                         : rows_of_sweep(settings, a, o);
  write_file_atomically(out, csv_text(rows), "choose another path with --out CSV");
  bool pictures = true;
  if (!a.spectrum_dir.empty())
    for (std::size_t k = 0; k < rows.size(); ++k) write_spectrum(a.spectrum_dir, k, rows[k], pictures);
  if (!a.configuration.empty() || !a.above_jam.empty() || !a.at_nu.empty())
    for (const Row& r : rows) std::cout << summary_line(r) << "\n";
  std::cout << fmt::format("{} state{} measured; the moduli are in {}{}\n", rows.size(), rows.size() == 1 ? "" : "s",
                           out, a.spectrum_dir.empty() ? "" : ", the spectra in " + a.spectrum_dir);
  return kExitOk;
}

}  // namespace

void register_moduli_command(CLI::App& app, Selected& selected) {
  auto a = std::make_shared<ModuliArgs>();
  auto* sub = app.add_subcommand(
      "moduli", "Elastic moduli (B, G) and vibrational modes of states at rest, by linear response from the Hessian");
  sub->add_option("SCENE", a->scene, "A scene file (.toml) or a preset name: seed, seed-gamma2, teaching, periodic, ...");
  add_set_option(*sub, a->sets);
  auto* seed = add_seed_option(*sub, a->seed);
  sub->add_option("--at-nu", a->at_nu, "Only the sweep's states at these packing fractions (on its grid)")
      ->type_name("NU,...")
      ->delimiter(',');
  sub->add_option("--above-jam", a->above_jam,
                  "The states nu_J + DNU above the packing's jamming point (found as granular jam finds it)")
      ->type_name("DNU,...")
      ->delimiter(',');
  sub->add_option("--configuration", a->configuration,
                  "One state at rest from an extended XYZ frame (granular run --trajectory, the GUI's Export frame)")
      ->type_name("FRAME.xyz");
  sub->add_option("--modes", a->modes,
                  "Lowest non-trivial modes to find per state, 0 to 1000 (default 1: the lowest eigenvalue; "
                  "--spectrum for all of them)")
      ->type_name("K")
      ->check(CLI::Range(0, 1000));
  sub->add_option("--out", a->out, "CSV of the moduli, a row per state (default NAME_moduli.csv)")->type_name("CSV");
  sub->add_option("--spectrum", a->spectrum_dir,
                  "Also the whole spectrum of each state (backbones up to 4000 grains): its modes and D(omega) as CSV "
                  "and PNG in DIR, and omega*")
      ->type_name("DIR");
  sub->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  sub->footer(std::string(kExitCodeHelp));
  sub->callback([&selected, a, seed] {
    a->has_seed = seed->count() > 0;
    selected = [a] { return guarded([a] { return run_moduli(*a); }); };
  });
}

}  // namespace granular::app
