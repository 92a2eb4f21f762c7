// granular jam: the jamming point of one packing by bisection (jamming.hpp).
//
//   granular jam SCENE [--set KEY=VALUE]... [--seed N] [--tolerance DNU]
//                      [--window LOW,HIGH] [--from NU] [--out CSV] [--quiet]
//
// The packing is the scene's state at rest at the window's low end (default
// protocol.nu_start): the sweep's approach and relaxation, exactly as `granular
// run` records its first row. From it the finder probes in steps of
// protocol.step from --from (default: that packing's nu), then bisects. It prints
// nu_J with Z and the isostatic excess there, and writes the state at nu_J as a
// configuration CSV (grains.initial_configuration reads it back).
#include <CLI/CLI.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "front_door.hpp"
#include "granular/configuration.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/jamming.hpp"
#include "granular/presets.hpp"

namespace granular::app {
namespace {

struct JamArgs {
  std::string scene;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  bool has_seed = false;
  double tolerance = 1e-4;
  std::vector<double> window;
  double from = NAN;
  bool from_given = false;  // --from nan is refused, not taken as "not given"
  std::string out;
  int threads = 1;
  bool threads_given = false;  // not given: 2 where the machine has 2 cores, else 1
  bool quiet = false;
};

int run_jam(const JamArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const Settings settings =
      resolve_scene(a.scene, a.sets, a.has_seed ? std::optional<std::uint64_t>(a.seed) : std::nullopt);
  JamOptions opt;
  opt.tolerance = a.tolerance;
  opt.nu_low = settings.protocol.nu_start;
  opt.nu_high = settings.protocol.nu_end;
  if (!a.window.empty()) {
    if (a.window.size() != 2) {
      print_error("--window takes two packing fractions, LOW,HIGH (e.g. --window 0.78,0.90)");
      return kExitUsage;
    }
    opt.nu_low = a.window[0];
    opt.nu_high = a.window[1];
  }
  if (a.from_given && std::isnan(a.from))
    throw Error(ErrorKind::Scene, "--from nan: must be a packing fraction in the window (e.g. --from 0.82), or "
                                  "leave --from out to start at the packing's own nu");
  opt.start_nu = a.from;
  opt.step = settings.protocol.step;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  opt.threads = a.threads_given ? a.threads : std::min(2, cores);
  if (opt.threads > cores && opt.threads <= 2) {
    std::cerr << "granular: warning: --threads " << opt.threads << " on a machine with " << cores
              << " core(s): running 1 trial at a time\n";
    opt.threads = 1;
  }
  if (const auto problems = opt.validate(); !problems.empty()) throw Error(ErrorKind::Scene, problems);
  const std::string out = a.out.empty() ? settings.name + "_nu_J.csv" : a.out;
  if (a.out.empty() && settings.name.find('/') != std::string::npos)  // the default is made of the name
    throw Error(ErrorKind::Scene, "name = '" + settings.name + "' holds a '/': the state at nu_J would go to '" + out +
                                      "', which a scene may not choose; give the path on the command line, --out CSV");
  std::vector<FileRole> files = scene_inputs(a.scene, settings);
  files.push_back({"--out (the state at nu_J)", out, true});
  if (const std::string why = same_file_problem(files); !why.empty()) {
    print_error(why);
    return kExitUsage;
  }
  if (const std::string why = output_problem(out, true); !why.empty()) {
    print_error("cannot write the state at nu_J to '" + out + "': " + why + ". Choose another path with --out CSV.");
    return static_cast<int>(ErrorKind::Output);
  }

  // The packing: the scene at rest at the window's low end.
  Settings start = settings;
  start.protocol.nu_start = start.protocol.nu_end = opt.nu_low;
  start.protocol.step_unit = StepUnit::PackingFraction;
  Experiment e(start);
  for (const std::string& w : e.warnings()) std::cerr << "granular: warning: " << w << "\n";
  if (!a.quiet)
    std::cerr << "granular: jam: relaxing '" << settings.name << "' at nu = " << fmt::format("{:.4f}", opt.nu_low)
              << " (the packing the probes start from)\n";
  while (!e.done()) e.advance(4096);

  JammingFinder finder(settings, e.stability(), e.world(), opt);
  std::size_t said = 0;
  while (!finder.advance(4096)) {
    if (a.quiet) continue;
    for (; said < finder.trials().size(); ++said) {
      const JamTrial& t = finder.trials()[said];
      std::cerr << fmt::format("granular: jam: nu = {:.6f}{}  P = {:.3g}  Z_rf = {:.3f}  steps = {}\n", t.nu,
                               t.jammed ? "  jammed  " : "  unjammed", t.pressure, t.z_rattler_free, t.steps);
    }
  }
  const Measurement& m = finder.at_jamming();
  write_configuration(out, finder.jammed_state().state());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool periodic = settings.box.boundary == Boundary::Periodic;
  const double p = periodic ? m.pressure_virial : 0.5 * (m.pressure_top + m.pressure_bottom);
  std::cout << fmt::format("nu_J = {:.6f} (jammed at {:.6f}, not at {:.6f}; tolerance {:g}): Z_rf = {:.3f}, "
                           "isostatic_excess = {:.0f}, P = {:.3g}; {} relaxations, {} steps; the state at nu_J is in {}\n",
                           finder.nu_j(), finder.nu_jammed(), finder.nu_unjammed(), opt.tolerance, m.z_rattler_free,
                           m.isostatic_excess, p, finder.trials().size(), finder.steps(), out);
  if (!a.quiet) {  // stdout stays the same run to run, and on any number of threads
    std::fprintf(stderr, "granular: jam: %.2f s", seconds);
    if (opt.threads > 1)
      std::fprintf(stderr, " on 2 threads (%lld steps of trials run ahead were not needed)",
                   finder.discarded_steps());
    std::fprintf(stderr, "\n");
  }
  return kExitOk;
}

}  // namespace

void register_jam_command(CLI::App& app, Selected& selected) {
  auto a = std::make_shared<JamArgs>();
  auto* sub = app.add_subcommand("jam", "Find one packing's jamming point nu_J by bisection (after O'Hern et al. 2003)");
  add_scene_positional(*sub, a->scene);
  add_set_option(*sub, a->sets);
  auto* seed = add_seed_option(*sub, a->seed);
  sub->add_option("--tolerance", a->tolerance, "Stop when the bracket is this narrow in nu (default 1e-4)")
      ->type_name("DNU");
  sub->add_option("--window", a->window,
                  "Search between these packing fractions (default protocol.nu_start,protocol.nu_end); the packing "
                  "is taken at rest at LOW")
      ->type_name("LOW,HIGH")
      ->delimiter(',')
      ->expected(2);
  auto* from = sub->add_option("--from", a->from, "First probe at this nu (default: the packing's own, the window's low end)")
      ->type_name("NU");
  sub->add_option("--out", a->out, "Configuration CSV of the state at nu_J (default NAME_nu_J.csv)")->type_name("CSV");
  auto* threads = sub->add_option("--threads", a->threads,
                  "1, or 2: a second thread runs the search's next trial ahead (the same result, sooner); default 2 "
                  "on a machine with 2 cores or more")
      ->type_name("T");
  sub->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  sub->footer(std::string(kExitCodeHelp));
  sub->callback([&selected, a, seed, threads, from] {
    a->has_seed = seed->count() > 0;
    a->from_given = from->count() > 0;
    a->threads_given = threads->count() > 0;
    selected = [a] { return guarded([a] { return run_jam(*a); }); };
  });
}

}  // namespace granular::app
