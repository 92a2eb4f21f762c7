// granular bench: how fast this machine steps a scene (README, Numbers we measured).
//
//   granular bench SCENE [--set KEY=VALUE]... [--seed N] [--steps N] [--threads T]
//                        [--repeat R] [--csv FILE] [--quiet]
//
// From the scene's initial state (its configuration CSV with its walls, or the
// grains placed as a run places them) it runs N plain MD steps: the walls held,
// no compression, no relaxation; the same N steps from the same state R times. It
// prints grain-steps per second (the median) and the share of each phase of the
// step (World::profile), then the neighbour-list rebuilds and the cost of one
// (added at the end: the line before them is as it was), and writes one CSV row
// per repeat; an untimed warm-up of
// up to 100 steps comes first. Timing is wall-clock
// on a machine that should be otherwise idle: the command says how many cores it
// saw and how many threads it used.
#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "front_door.hpp"
#include "granular/atomic_file.hpp"
#include "granular/build_info.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/presets.hpp"

namespace granular::app {
namespace {

struct BenchArgs {
  std::string scene;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  bool has_seed = false;
  long long steps = 1000;
  int threads = 0;  // 0: the scene's engine.threads
  int repeat = 3;
  std::string csv;
  bool quiet = false;
};

// More particle-steps than this in one bench would run for hours.
constexpr double kMaxParticleSteps = 1e12;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int run_bench(const BenchArgs& a) {
  std::vector<std::string> sets = a.sets;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (a.threads > 0) {
    int t = a.threads;
    if (t > cores) {
      std::cerr << fmt::format("granular: warning: --threads {} is more than this machine's {} cores: using {}\n", t,
                               cores, cores);
      t = cores;
    }
    sets.push_back("engine.threads=" + std::to_string(t));
  }
  const Settings settings = resolve_scene(a.scene, sets, a.has_seed ? std::optional<std::uint64_t>(a.seed) : std::nullopt);
  std::vector<FileRole> files = scene_inputs(a.scene, settings);
  files.push_back({"--csv (the bench CSV)", a.csv, true});
  if (const std::string why = same_file_problem(files); !why.empty()) {
    print_error(why);
    return kExitUsage;
  }
  if (!a.csv.empty())
    if (const std::string why = output_problem(a.csv, true); !why.empty()) {
      print_error("cannot write the bench CSV '" + a.csv + "': " + why + ". Choose another path with --csv FILE.");
      return static_cast<int>(ErrorKind::Output);
    }

  const Experiment e(settings);  // the initial state, as `granular run` starts from it
  for (const std::string& w : e.warnings()) std::cerr << "granular: warning: " << w << "\n";
  const World& start = e.world();
  const int grains = start.state().n_free, particles = start.state().size();
  if (grains == 0) {
    print_error("the scene has no free grain to integrate (only wall particles): give grains.count, or a "
                "configuration CSV with rows of kind free");
    return static_cast<int>(ErrorKind::Scene);
  }
  if (static_cast<double>(particles) * static_cast<double>(a.steps) * a.repeat > kMaxParticleSteps) {
    print_error(fmt::format("--steps {} x --repeat {} at {} particles is {:.3g} particle-steps, hours of stepping; "
                            "use at most --steps {}",
                            a.steps, a.repeat, particles,
                            static_cast<double>(particles) * static_cast<double>(a.steps) * a.repeat,
                            static_cast<long long>(kMaxParticleSteps / particles / a.repeat)));
    return kExitUsage;
  }
  const int threads = start.settings().threads;
  if (!a.quiet)
    std::cerr << fmt::format("granular: bench '{}': {} grains and {} wall particles, {} steps x {} repeats, {} thread{} "
                             "({} cores), dt = {:.6g}, vector path {} (GRANULAR_VECTOR_PATH)\n",
                             settings.name, grains, particles - grains, a.steps, a.repeat, threads,
                             threads == 1 ? "" : "s", cores, start.settings().dt, vector_path_in_use());

  struct Row {
    double seconds;
    StepProfile profile;
  };
  // One untimed warm-up (the thread pool's start, first-touch page faults).
  {
    World w(start.state(), start.box(), start.settings());
    for (long long k = 0; k < std::min(a.steps, 100LL); ++k) w.step();
  }
  std::vector<Row> rows;
  for (int r = 0; r < a.repeat; ++r) {
    World w(start.state(), start.box(), start.settings());
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < a.steps; ++k) w.step();
    rows.push_back({std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), w.profile()});
  }

  if (!a.csv.empty()) {
    std::ostringstream out;
    out << "scene,repeat,threads,grains,particles,steps,seconds,grain_steps_per_s,integrate_s,neighbours_s,forces_s,"
           "walls_s,observables_s,vector_path,neighbour_builds\n";
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const StepProfile& p = rows[r].profile;
      out << fmt::format("{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{}\n", settings.name, r + 1,
                         threads, grains, particles, a.steps, rows[r].seconds,
                         grains * static_cast<double>(a.steps) / rows[r].seconds, p.integrate, p.neighbours, p.forces,
                         p.walls, p.observables, vector_path_in_use(), p.neighbour_builds);
    }
    write_file_atomically(a.csv, out.str(), "free some disk space or choose another path with --csv", "the bench CSV");
  }
  std::vector<double> seconds;
  for (const Row& r : rows) seconds.push_back(r.seconds);
  const double med = median(seconds);
  // The phases of the median repeat.
  const Row& mid = *std::min_element(rows.begin(), rows.end(), [med](const Row& x, const Row& y) {
    return std::abs(x.seconds - med) < std::abs(y.seconds - med);
  });
  const StepProfile& p = mid.profile;
  const double total = p.total() > 0 ? p.total() : 1.0;
  // Added at the end of the line, so that what reads the line before it still does.
  const std::string rebuilds =
      p.neighbour_builds > 0 ? fmt::format("; neighbour list rebuilt {} times, {:.3g} ms each", p.neighbour_builds,
                                           1e3 * p.neighbours / static_cast<double>(p.neighbour_builds))
                             : "";
  std::cout << fmt::format("{:.4g} grain-steps/s ({:.1f} ns per grain-step; median of {} x {} steps, {} thread{}): "
                           "forces {:.0f} %, neighbours {:.0f} %, integrate {:.0f} %, walls {:.0f} %, observables "
                           "{:.0f} %{}\n",
                           grains * static_cast<double>(a.steps) / med, 1e9 * med / (grains * static_cast<double>(a.steps)),
                           a.repeat, a.steps, threads, threads == 1 ? "" : "s", 100 * p.forces / total,
                           100 * p.neighbours / total, 100 * p.integrate / total, 100 * p.walls / total,
                           100 * p.observables / total, rebuilds);
  return kExitOk;
}

}  // namespace

void register_bench_command(CLI::App& app, Selected& selected) {
  auto a = std::make_shared<BenchArgs>();
  auto* sub = app.add_subcommand("bench", "Time N plain MD steps of a scene's initial state: grain-steps per second and "
                                          "the time of each phase");
  add_scene_positional(*sub, a->scene);
  add_set_option(*sub, a->sets);
  auto* seed = add_seed_option(*sub, a->seed);
  sub->add_option("--steps", a->steps, "MD steps per repeat (default 1000)")
      ->type_name("N")
      ->check(whole_number_in(1, 1'000'000'000, "MD steps", "--steps 1000"), "STEPS");
  add_threads_option(*sub, a->threads);
  sub->add_option("--repeat", a->repeat, "Repeats of the same steps from the same state; the median is printed "
                                         "(default 3)")
      ->type_name("R")
      ->check(whole_number_in(1, 1000, "repeats", "--repeat 3"), "R");
  sub->add_option("--csv", a->csv, "One row per repeat: threads, grains, steps, seconds, grain_steps_per_s, phases, "
                                     "neighbour-list rebuilds")
      ->type_name("FILE");
  sub->add_flag("-q,--quiet", a->quiet, "No description of the bench on stderr");
  sub->footer(std::string(kExitCodeHelp));
  sub->callback([&selected, a, seed] {
    a->has_seed = seed->count() > 0;
    selected = [a] { return guarded([a] { return run_bench(*a); }); };
  });
}

}  // namespace granular::app
