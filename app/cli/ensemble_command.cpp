// granular ensemble: one scene over many seeds (and sizes), each member measured
// from its own jamming point (ensemble.hpp), and the ensemble's summary.
//
//   granular ensemble SCENE --seeds A-B [--sizes N1,N2,...] [--jobs J] --out DIR
//                           [--tolerance DNU] [--set KEY=VALUE]... [--quiet]
//
// DIR holds ensemble.json (what the ensemble is: the scene as TOML, the sizes'
// rule, the finder's tolerance and the distances above nu_J), one folder
// members/ with, per member, its sweep's results CSV, its compressions above nu_J
// (_above.csv, with each state's mechanics) and its result (.json, written last
// and atomically: a member is done when its .json is there and holds the
// mechanics; one from before them is run again), and the tables seeds.csv and
// summary.csv, the plots (*.png, ensemble_plots.hpp) and report.md
// (ensemble_report.hpp), rewritten from the members' .json files whenever the
// ensemble is complete.
//
// Design note. Members run in parallel, one per job (each on one engine thread:
// a 10^3-grain member does not gain from a second thread, a second member does).
// A run on a DIR skips every member that is done, so an interrupted or failed
// ensemble continues where it stopped; Ctrl-C (or SIGTERM) stops the members
// running within a slice, loses none that finished, and exits 130. A DIR that
// holds another ensemble (any difference in ensemble.json) is refused, and
// nothing in it is touched.
// Testing aid (hidden from --help): --stop-after-members K behaves exactly as if
// Ctrl-C came once K members had finished in this run.
#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "ensemble_progress.hpp"
#include "ensemble_slurm.hpp"
#include "ensemble_report.hpp"
#include "exit_codes.hpp"
#include "front_door.hpp"
#include "granular/atomic_file.hpp"
#include "granular/ensemble.hpp"
#include "granular/error.hpp"
#include "granular/results_csv.hpp"
#include "granular/scene_file.hpp"
#include "granular/spectrum.hpp"
#include "granular/trajectory.hpp"
#include "render/ensemble_plots.hpp"
#include "render/headless.hpp"
#include "render/process.hpp"
#include "render/render_error.hpp"

namespace granular::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EnsembleArgs {
  std::string scene;
  std::vector<std::string> sets;
  std::string seeds;
  std::vector<int> sizes;
  int jobs = 0;
  std::string out;
  double tolerance = 1e-4;
  bool quiet = false;
  int stop_after_members = -1;  // testing aid: as if Ctrl-C came once K members finished here
  std::string shard;            // "K/N": only the members whose index is K mod N, no tables
  long long member = -1;        // >= 0: only that member of the ensemble planned in --out
  std::string merge;            // DIR: the tables of the ensemble planned there, all its members done
  bool slurm_on = false;
  SlurmOptions slurm;
};

// Set by SIGINT / SIGTERM; the members poll it between slices.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag must be lock-free");
void on_signal(int) { g_stop.store(true, std::memory_order_relaxed); }

// "A-B" or "A": the seeds A..B.
std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  auto number = [&](const std::string& t) -> std::uint64_t {
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 19)
      throw Error(ErrorKind::Scene, "--seeds " + text + ": seeds are whole numbers, a range A-B with A <= B (e.g. "
                                    "--seeds 1-16)");
    return std::stoull(t);
  };
  const std::size_t dash = text.find('-');
  const std::uint64_t a = number(text.substr(0, dash));
  const std::uint64_t b = dash == std::string::npos ? a : number(text.substr(dash + 1));
  if (b < a)
    throw Error(ErrorKind::Scene, fmt::format("--seeds {}: the range is reversed ({} > {}); give A-B with A <= B "
                                              "(e.g. --seeds {}-{})",
                                              text, a, b, b, a));
  if (b - a >= 10000)
    throw Error(ErrorKind::Scene, fmt::format("--seeds {}: {} members is more than an ensemble here takes (10000); "
                                              "split the range",
                                              text, b - a + 1));
  std::vector<std::uint64_t> s;
  for (std::uint64_t k = a; k <= b; ++k) s.push_back(k);
  return s;
}

std::string member_name(std::uint64_t seed, int grains) { return fmt::format("seed_{}_N_{}", seed, grains); }

double or_nan(const json& j) { return j.is_null() ? NAN : j.get<double>(); }
json num(double v) { return std::isfinite(v) ? json(v) : json(); }

json fit_json(const PowerFit& f) {
  return {{"ok", f.ok},          {"exponent", num(f.exponent)}, {"prefactor", num(f.prefactor)},
          {"stderr", num(f.exponent_stderr)}, {"points", f.points}, {"reason", f.reason}};
}
PowerFit fit_from(const json& j) {
  PowerFit f;
  f.ok = j.at("ok").get<bool>();
  f.exponent = or_nan(j.at("exponent"));
  f.prefactor = or_nan(j.at("prefactor"));
  f.exponent_stderr = or_nan(j.at("stderr"));
  f.points = j.at("points").get<int>();
  f.reason = j.at("reason").get<std::string>();
  return f;
}

json mechanics_json(const AbovePoint& a) {
  return {{"backbone", a.backbone},
          {"B", num(a.bulk)},
          {"G_simple", num(a.shear_simple)},
          {"G_pure", num(a.shear_pure)},
          {"wall_normal_stiffness", num(a.wall_normal_stiffness)},
          {"wall_shear_stiffness", num(a.wall_shear_stiffness)},
          {"lowest_eigenvalue", num(a.lowest_eigenvalue)},
          {"negative_modes", a.negative_modes},
          {"omega_star", num(a.omega_star)},
          {"dos_first_bin", a.modes.first_bin},
          {"dos_count", a.modes.count},
          {"polish_steps", a.polish_steps},
          {"seconds", a.mechanics_seconds},
          {"note", a.mechanics_note}};
}
void mechanics_from(const json& j, AbovePoint& a) {
  a.backbone = j.at("backbone").get<int>();
  a.bulk = or_nan(j.at("B"));
  a.shear_simple = or_nan(j.at("G_simple"));
  a.shear_pure = or_nan(j.at("G_pure"));
  a.wall_normal_stiffness = or_nan(j.at("wall_normal_stiffness"));
  a.wall_shear_stiffness = or_nan(j.at("wall_shear_stiffness"));
  a.lowest_eigenvalue = or_nan(j.at("lowest_eigenvalue"));
  a.negative_modes = j.at("negative_modes").get<long long>();
  a.omega_star = or_nan(j.at("omega_star"));
  a.modes.first_bin = j.at("dos_first_bin").get<int>();
  a.modes.count = j.at("dos_count").get<std::vector<long long>>();
  a.polish_steps = j.at("polish_steps").get<long long>();
  a.mechanics_seconds = j.at("seconds").get<double>();
  a.mechanics_note = j.at("note").get<std::string>();
}

// Whether a member's .json has the mechanics of its states above nu_J: one
// written before the ensemble measured them has not, and is run again (its
// states are not kept, so they cannot be measured afterwards).
bool has_mechanics(const json& j) {
  if (!j.contains("above") || !j.at("above").is_array()) return true;  // not ours to judge: member_from says why
  for (const json& a : j.at("above"))
    if (!a.contains("mechanics")) return false;
  return true;
}

// A member's result without its sweep rows (those are in its results CSV).
json member_json(const MemberResult& r) {
  json above = json::array();
  for (const AbovePoint& a : r.above)
    above.push_back({{"dnu", a.dnu}, {"nu", a.nu}, {"z_rattler_free", a.z_rattler_free}, {"pressure", a.pressure},
                     {"isostatic_excess", num(a.isostatic_excess)}, {"relax_steps", a.relax_steps},
                     {"mechanics", mechanics_json(a)}});
  return {{"seed", r.member.seed},
          {"grains", r.grains},
          {"periodic", r.periodic},
          {"nu_J", r.nu_j},
          {"nu_unjammed", r.nu_unjammed},
          {"Z_c", r.z_c},
          {"isostatic_excess_at_J", num(r.excess_at_j)},
          {"P_J", r.pressure_at_j},
          {"nu_c_onset", r.sweep.z_found ? json(r.sweep.z_nu_c) : json()},
          {"nu_c_fit", r.sweep.p_found ? json(r.sweep.p_nu_c) : json()},
          {"nu_c", r.sweep.found ? json(r.sweep.nu_c) : json()},
          {"sweep", r.sweep.summary},
          {"above", above},
          {"beta", fit_json(r.beta)},
          {"beta_iso", fit_json(r.beta_iso)},
          {"psi", fit_json(r.psi)},
          {"steps", r.steps},
          {"seconds", r.seconds},
          {"mechanics_seconds", r.mechanics_seconds},
          {"commit", r.commit},
          {"machine", r.machine}};
}

MemberResult member_from(const json& j) {
  MemberResult r;
  r.member.seed = j.at("seed").get<std::uint64_t>();
  r.grains = r.member.grains = j.at("grains").get<int>();
  r.periodic = j.at("periodic").get<bool>();
  r.nu_j = j.at("nu_J").get<double>();
  r.nu_unjammed = j.at("nu_unjammed").get<double>();
  r.z_c = j.at("Z_c").get<double>();
  r.excess_at_j = or_nan(j.at("isostatic_excess_at_J"));
  r.pressure_at_j = j.at("P_J").get<double>();
  r.sweep.z_found = !j.at("nu_c_onset").is_null();
  r.sweep.z_nu_c = or_nan(j.at("nu_c_onset"));
  r.sweep.p_found = !j.at("nu_c_fit").is_null();
  r.sweep.p_nu_c = or_nan(j.at("nu_c_fit"));
  r.sweep.found = !j.at("nu_c").is_null();
  r.sweep.nu_c = or_nan(j.at("nu_c"));
  r.sweep.summary = j.at("sweep").get<std::string>();
  for (const json& a : j.at("above")) {
    AbovePoint p;
    p.dnu = a.at("dnu").get<double>(), p.nu = a.at("nu").get<double>();
    p.z_rattler_free = a.at("z_rattler_free").get<double>(), p.pressure = a.at("pressure").get<double>();
    p.isostatic_excess = or_nan(a.at("isostatic_excess"));
    p.relax_steps = a.at("relax_steps").get<long long>();
    mechanics_from(a.at("mechanics"), p);
    r.above.push_back(std::move(p));
  }
  r.beta = fit_from(j.at("beta"));
  if (j.contains("beta_iso")) {
    r.beta_iso = fit_from(j.at("beta_iso"));
  } else {  // members from before the fit: it is a function of their compressions, made here as run_member makes it
    const PowerSeries e = excess_series(r);
    r.beta_iso = fit_power_law(e.x, e.y);
  }
  r.psi = fit_from(j.at("psi"));
  r.steps = j.at("steps").get<long long>();
  r.seconds = j.at("seconds").get<double>();
  r.mechanics_seconds = j.at("mechanics_seconds").get<double>();
  r.commit = j.value("commit", std::string("unrecorded"));  // members from before the field
  r.machine = j.value("machine", std::string("unrecorded"));
  return r;
}

std::string g17(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : std::string(); }

std::string seeds_csv(const std::vector<MemberResult>& members) {
  std::string s =
      "seed,N,nu_J,nu_unjammed,Z_c,isostatic_excess_at_J,P_J,nu_c_onset,nu_c_fit,nu_c,beta,beta_stderr,psi,"
      "psi_stderr,steps,seconds,beta_iso,beta_iso_stderr\n";
  for (const MemberResult& r : members)
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.3f},{},{}\n", r.member.seed, r.grains, g17(r.nu_j),
                     g17(r.nu_unjammed), g17(r.z_c), g17(r.excess_at_j), g17(r.pressure_at_j),
                     r.sweep.z_found ? g17(r.sweep.z_nu_c) : "", r.sweep.p_found ? g17(r.sweep.p_nu_c) : "",
                     r.sweep.found ? g17(r.sweep.nu_c) : "", g17(r.beta.exponent), g17(r.beta.exponent_stderr),
                     g17(r.psi.exponent), g17(r.psi.exponent_stderr), r.steps, r.seconds, g17(r.beta_iso.exponent),
                     g17(r.beta_iso.exponent_stderr));
  return s;
}

// The mechanics' columns: G and B are the summary's (ensemble.hpp: with
// periodic = 1 the shear modulus averaged over directions and the bulk modulus;
// 0, between walls, the wall's shear and normal stiffness), their exponents
// fitted to the members' means at each dnu.
std::string summary_csv(const std::vector<EnsembleSummary>& sizes) {
  std::string s =
      "N,seeds,nu_J_mean,nu_J_sd,nu_c_mean,nu_c_sd,nu_c_seeds,Z_c_mean,Z_c_sd,beta,beta_err,beta_points,psi,"
      "psi_err,psi_points,beta_iso,beta_iso_err,beta_iso_points,periodic,G_exponent,G_exponent_err,G_points,"
      "B_mean,B_sd,B_ratio,B_exponent,B_exponent_err,omega_star_exponent,omega_star_exponent_err,"
      "omega_star_points,omega_star_seeds_exponent,omega_star_seeds_exponent_err,omega_star_unresolved,states,"
      "G_negative,G_simple_negative,G_pure_negative,unstable_states,floppy_states\n";
  for (const EnsembleSummary& e : sizes) {
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", e.grains, e.members, g17(e.nu_j_mean),
                     g17(e.nu_j_sd), g17(e.nu_c_mean), g17(e.nu_c_sd), e.nu_c_members, g17(e.z_c_mean), g17(e.z_c_sd),
                     g17(e.beta.fit.exponent), g17(e.beta.exponent_err), e.beta.fit.points, g17(e.psi.fit.exponent),
                     g17(e.psi.exponent_err), e.psi.fit.points, g17(e.beta_iso.fit.exponent),
                     g17(e.beta_iso.exponent_err), e.beta_iso.fit.points);
    s += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                     e.periodic ? 1 : 0, g17(e.shear.fit.exponent),
                     g17(e.shear.exponent_err), e.shear.fit.points, g17(e.bulk_mean), g17(e.bulk_sd),
                     g17(e.bulk_ratio), g17(e.compression.fit.exponent), g17(e.compression.exponent_err),
                     g17(e.omega_star.fit.exponent), g17(e.omega_star.exponent_err), e.omega_star.fit.points,
                     g17(e.omega_star_seeds.fit.exponent), g17(e.omega_star_seeds.exponent_err),
                     e.omega_star_unresolved, e.states, e.shear_negative,
                     e.periodic ? std::to_string(e.shear_simple_negative) : "",
                     e.periodic ? std::to_string(e.shear_pure_negative) : "", e.unstable, e.floppy);
  }
  return s;
}

std::string above_csv(const MemberResult& r) {
  std::string s =
      "dnu,nu,z_rattler_free,pressure,isostatic_excess,relax_steps,backbone,B,G_simple,G_pure,G,"
      "wall_normal_stiffness,wall_shear_stiffness,lowest_eigenvalue,negative_modes,omega_star,polish_steps,"
      "mechanics_seconds,note\n";
  for (const AbovePoint& a : r.above) {
    std::string note = a.mechanics_note;
    std::replace(note.begin(), note.end(), ',', ';');
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.3f},{}\n", g17(a.dnu), g17(a.nu),
                     g17(a.z_rattler_free), g17(a.pressure), g17(a.isostatic_excess), a.relax_steps, a.backbone,
                     g17(a.bulk), g17(a.shear_simple), g17(a.shear_pure), r.periodic ? g17(a.shear(true)) : "",
                     g17(a.wall_normal_stiffness), g17(a.wall_shear_stiffness), g17(a.lowest_eigenvalue),
                     a.negative_modes, g17(a.omega_star), a.polish_steps, a.mechanics_seconds, note);
  }
  return s;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// ---------------------------------------------------------------- the steps

// What the ensemble is and which members in which order: sizes in the order
// given, seeds ascending within each. A member's index in that order is its
// number for --shard, --member and a Slurm array task.
struct Plan {
  Settings scene;
  EnsembleOptions opt;
  std::vector<int> sizes;
  std::string seeds;  // "A-B" as given
  std::vector<EnsembleMember> members;
  json what;          // ensemble.json: what the ensemble is
  std::string hash;   // of `what`, in every member's .json: a member of another ensemble is refused
  std::string command;  // the command that planned it, for report.md and the messages
  fs::path dir, index, mdir;
};

json plan_json(const Plan& p) {
  json m = json::array();
  for (const EnsembleMember& e : p.members) m.push_back({e.seed, e.grains});
  return {{"seeds", p.seeds}, {"sizes", p.sizes}, {"members", m}, {"command", p.command}};
}

// The distances above nu_J for a finder's tolerance (a coarse finder: the series
// starts at its tolerance).
EnsembleOptions options_for(double tolerance) {
  EnsembleOptions opt;
  opt.tolerance = tolerance;
  if (opt.dnu.front() < opt.tolerance) {
    std::vector<double> d;
    for (double v : opt.dnu)
      if (v >= opt.tolerance) d.push_back(v);
    if (d.size() < 2) d = {opt.tolerance, 10 * opt.tolerance};
    opt.dnu = d;
  }
  if (const auto problems = opt.validate(); !problems.empty()) throw Error(ErrorKind::Scene, problems);
  return opt;
}

// FNV-1a 64 of ensemble.json's text: which ensemble a member file belongs to.
std::string identity_hash(const json& what) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : what.dump()) h = (h ^ c) * 1099511628211ULL;
  return fmt::format("{:016x}", h);
}

void set_folder(Plan& p, const std::string& out) {
  p.dir = fs::path(out);
  p.index = p.dir / "ensemble.json";
  p.mdir = p.dir / "members";
}

json ensemble_identity(const Settings& scene, const EnsembleOptions& opt) {
  return {{"scene", scene_to_toml(scene)}, {"tolerance", opt.tolerance}, {"dnu", opt.dnu},
          {"sizes_scale", "box.width * sqrt(N / grains.count)"}, {"format", 1}};
}

std::string planning_command(const EnsembleArgs& a) {
  std::string c = "granular ensemble " + shell_quote(a.scene) + " --seeds " + shell_quote(a.seeds);
  if (!a.sizes.empty()) {
    std::string list;
    for (int n : a.sizes) list += (list.empty() ? "" : ",") + std::to_string(n);
    c += " --sizes " + list;
  }
  if (a.tolerance != EnsembleArgs{}.tolerance) c += fmt::format(" --tolerance {}", a.tolerance);
  for (const std::string& kv : a.sets) c += " --set " + shell_quote(kv);
  return c + " --out " + shell_quote(a.out);
}

// From SCENE, --seeds, --sizes and --tolerance.
Plan plan_from_args(const EnsembleArgs& a) {
  Plan p;
  p.scene = resolve_scene(a.scene, a.sets, std::nullopt);
  const std::vector<std::uint64_t> seeds = parse_seeds(a.seeds);
  p.seeds = a.seeds;
  p.opt = options_for(a.tolerance);
  p.sizes = a.sizes.empty() ? std::vector<int>{p.scene.grains.count} : a.sizes;
  for (std::size_t i = 0; i < p.sizes.size(); ++i) {
    if (p.sizes[i] < kMinMemberGrains)  // 0 too: it is not "the scene's own" here
      throw Error(ErrorKind::Scene, fmt::format("--sizes: a size of {} grains: an ensemble member needs at least {}; "
                                                "give sizes of {} or more",
                                                p.sizes[i], kMinMemberGrains, kMinMemberGrains));
    for (std::size_t j = 0; j < i; ++j)
      if (p.sizes[i] == p.sizes[j])
        throw Error(ErrorKind::Scene, fmt::format("--sizes: {} is given twice; give each size once", p.sizes[i]));
  }
  for (int n : p.sizes)
    for (std::uint64_t s : seeds) {
      p.members.push_back({s, n});
      (void)member_settings(p.scene, p.members.back());  // every size checked before anything runs
    }
  p.what = ensemble_identity(p.scene, p.opt);
  p.hash = identity_hash(p.what);
  p.command = planning_command(a);
  set_folder(p, a.out);
  return p;
}

// From DIR alone (--member, --merge): the scene and the finder's options from
// ensemble.json, the members from members.json, which every planning run writes.
Plan plan_from_folder(const std::string& out) {
  Plan p;
  set_folder(p, out);
  const fs::path list = p.dir / "members.json";
  if (!fs::exists(p.index) || !fs::exists(list))
    throw Error(ErrorKind::Input,
                fmt::format("--out {}: no ensemble here ({} is missing): plan one first with granular ensemble SCENE "
                            "--seeds A-B --out {} (with --shard, --slurm or on its own)",
                            out, !fs::exists(p.index) ? p.index.string() : list.string(), shell_quote(out)));
  try {
    p.what = json::parse(read_text(p.index));
    const json m = json::parse(read_text(list));
    p.scene = parse_scene(p.what.at("scene").get<std::string>(), p.index.string());
    p.opt = options_for(p.what.at("tolerance").get<double>());
    p.seeds = m.at("seeds").get<std::string>();
    p.sizes = m.at("sizes").get<std::vector<int>>();
    p.command = m.at("command").get<std::string>();
    for (const json& e : m.at("members")) p.members.push_back({e.at(0).get<std::uint64_t>(), e.at(1).get<int>()});
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(ErrorKind::Input, fmt::format("--out {}: its ensemble.json or members.json cannot be read ({}): plan "
                                              "the ensemble again with granular ensemble SCENE --seeds A-B --out {}",
                                              out, e.what(), shell_quote(out)));
  }
  if (p.what != ensemble_identity(p.scene, p.opt))
    throw Error(ErrorKind::Input, fmt::format("--out {}: its ensemble.json is not one this granular writes (edited, or "
                                              "from another version): plan the ensemble again into a new folder",
                                              out));
  p.hash = identity_hash(p.what);
  return p;
}

// The folder is this ensemble's (or made so); a DIR holding another one is
// refused and nothing in it touched. Writes ensemble.json and members.json.
int claim_folder(const Plan& p, const EnsembleArgs& a) {
  std::vector<FileRole> files = scene_inputs(a.scene, p.scene);
  for (const char* name : {"ensemble.json", "members.json", "seeds.csv", "summary.csv", "report.md"})
    files.push_back({std::string("--out's ") + name, (p.dir / name).string(), true});
  if (const std::string why = same_file_problem(files); !why.empty()) {
    print_error(why);
    return kExitUsage;
  }
  std::error_code ec;
  if (fs::exists(p.index)) {
    json old;
    try {
      old = json::parse(read_text(p.index));
    } catch (const std::exception&) {
      throw Error(ErrorKind::Input, p.index.string() + " is not an ensemble's index (it does not parse as JSON): "
                                                       "choose another --out, or remove the folder");
    }
    if (old != p.what) {
      std::string differs;
      for (const char* k : {"scene", "tolerance", "dnu", "sizes_scale", "format"})
        if (!old.contains(k) || old[k] != p.what[k]) differs += (differs.empty() ? "" : ", ") + std::string(k);
      throw Error(ErrorKind::Output,
                  fmt::format("--out {}: the folder holds another ensemble (its ensemble.json differs in: {}); nothing "
                              "was changed. Choose another --out, or the same scene, --set values and --tolerance",
                              a.out, differs));
    }
  } else if (fs::exists(p.dir) && !fs::is_empty(p.dir, ec)) {
    throw Error(ErrorKind::Output, "--out " + a.out + ": the folder exists and is not an ensemble's (no "
                                   "ensemble.json); nothing was changed. Choose an empty or new folder");
  }
  fs::create_directories(p.mdir, ec);
  if (ec) throw Error(ErrorKind::Output, "--out " + a.out + ": cannot make the folder: " + ec.message());
  write_file_atomically(p.index.string(), p.what.dump(2) + "\n", "choose another --out");
  write_file_atomically((p.dir / "members.json").string(), plan_json(p).dump(1) + "\n", "choose another --out");
  return kExitOk;
}

// Which members are done (their .json read back) and which are not, by index.
struct Scan {
  std::vector<MemberResult> done;
  std::vector<std::size_t> todo;
  int stale = 0;  // done before the mechanics were measured: run again
};
Scan scan_members(const Plan& p) {
  Scan s;
  for (std::size_t i = 0; i < p.members.size(); ++i) {
    const EnsembleMember& m = p.members[i];
    const fs::path path = p.mdir / (member_name(m.seed, m.grains) + ".json");
    if (!fs::exists(path)) {
      s.todo.push_back(i);
      continue;
    }
    MemberResult r;
    try {
      const json j = json::parse(read_text(path));
      if (!has_mechanics(j) || !j.contains("ensemble")) {  // from before the mechanics, or before the hash
        ++s.stale;
        s.todo.push_back(i);
        continue;
      }
      if (j.at("ensemble").get<std::string>() != p.hash)
        throw Error(ErrorKind::Input,
                    fmt::format("{} is a member of another ensemble (its scene or options differ from {}'s): it is "
                                "not this member's; remove it and run again, and that member runs again",
                                path.string(), p.index.string()));
      r = member_from(j);
    } catch (const std::exception& e) {
      throw Error(ErrorKind::Input, path.string() + " cannot be read (" + e.what() + "): remove it and run again, "
                                                    "and that member runs again");
    }
    // A result copied into another member's slot was read as that member's, and
    // the tables counted one seed twice.
    if (r.member.seed != m.seed || r.grains != m.grains)
      throw Error(ErrorKind::Input,
                  fmt::format("{} holds the result of seed {}, N = {}, not of its own slot's seed {}, N = {}: it "
                              "is not this member's; remove it and run again, and that member runs again",
                              path.string(), r.member.seed, r.grains, m.seed, m.grains));
    s.done.push_back(std::move(r));
  }
  return s;
}

// A member's .json is there and holds the mechanics (one from before them is
// run again).
bool finished(const std::string& path) {
  if (!fs::exists(path)) return false;
  try {
    const json j = json::parse(read_text(path));
    return has_mechanics(j) && j.contains("ensemble");
  } catch (const std::exception&) {
    return false;
  }
}

// A member being run holds members/NAME.lock (a POSIX record lock, released
// when its process ends however it ends): a second process on the same folder
// (another shard, an array task, a second plain run) leaves it alone.
class MemberLock {
 public:
  explicit MemberLock(const fs::path& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) return;
    struct flock l {};
    l.l_type = F_WRLCK;
    l.l_whence = SEEK_SET;
    if (fcntl(fd_, F_SETLK, &l) != 0) ::close(fd_), fd_ = -1;
  }
  ~MemberLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  MemberLock(const MemberLock&) = delete;
  MemberLock& operator=(const MemberLock&) = delete;
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// The plots' GL context takes longer to make than to draw with (llvmpipe
// compiles its shaders): the first worker left without a member makes it while
// the others finish theirs, and releases it for the tables' thread to draw with
// (OsMesaContext: current in one thread at a time). No OpenGL: the error waits
// for the plots.
struct PlotContext {
  std::unique_ptr<render::Headless> headless;
  std::string error;
  std::once_flag once;
  void prepare() {
    std::call_once(once, [&] {
      try {
        headless = std::make_unique<render::Headless>(render::kEnsemblePlotWidth, render::kEnsemblePlotHeight);
        headless->release();
      } catch (const std::exception& e) {
        headless.reset();
        error = e.what();
      }
    });
  }
};

struct RunOutcome {
  std::string failure;  // a member's error, "seed S, N n: ..."
  int failure_code = 0;
  std::size_t elsewhere = 0;  // members another process was running (their locks held)
};

// Runs the members `todo` (indices into p.members) on `jobs` threads, adding
// each finished one to `done`; Ctrl-C (SIGINT, SIGTERM) stops them within a slice.
RunOutcome run_members(const Plan& p, const std::vector<std::size_t>& todo, int jobs, const EnsembleArgs& a,
                       std::vector<MemberResult>& done, PlotContext* plots) {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const std::size_t done_before = done.size();
  std::vector<EnsembleMember> todo_members;
  for (std::size_t i : todo) todo_members.push_back(p.members[i]);
  EnsembleProgress progress(!a.quiet, p.members.size(), done, todo_members, jobs);
  std::mutex mutex;  // guards next, done, outcome and the workers' count
  std::condition_variable worker_ended;
  int workers_left = jobs;
  std::size_t next = 0;
  RunOutcome outcome;
  auto worker = [&] {
    for (;;) {
      EnsembleMember m;
      bool idle = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (!outcome.failure.empty() || g_stop.load()) return;
        if (next >= todo_members.size()) idle = true;
        else m = todo_members[next++];
      }
      if (idle) {
        if (plots) plots->prepare();
        return;
      }
      const std::string base = (p.mdir / member_name(m.seed, m.grains)).string();
      const MemberLock claim(base + ".lock");
      if (!claim.held() || finished(base + ".json")) {  // another process has it, or just finished it
        std::lock_guard<std::mutex> lock(mutex);
        ++outcome.elsewhere;
        progress.stopped(m);
        continue;
      }
      progress.started(m);
      try {
        MemberResult r = run_member(p.scene, m, p.opt, &g_stop);
        std::ostringstream rows;
        write_results(rows, r.rows);
        write_file_atomically(base + ".csv", rows.str(), "choose another --out");
        write_file_atomically(base + "_above.csv", above_csv(r), "choose another --out");
        json mj = member_json(r);
        mj["ensemble"] = p.hash;
        write_file_atomically(base + ".json", mj.dump(1) + "\n", "choose another --out");  // done
        progress.finished(r);
        std::lock_guard<std::mutex> lock(mutex);
        done.push_back(r);
        if (a.stop_after_members >= 0 && static_cast<int>(done.size() - done_before) >= a.stop_after_members)
          g_stop.store(true);
      } catch (const MemberInterrupted&) {
        progress.stopped(m);
        return;
      } catch (const Error& e) {
        progress.stopped(m);
        std::lock_guard<std::mutex> lock(mutex);
        if (outcome.failure.empty()) {
          outcome.failure = fmt::format("seed {}, N {}: {}", m.seed, m.grains, e.what());
          outcome.failure_code = e.exit_code();
        }
        g_stop.store(true);  // the other members stop; what finished stays
      }
    }
  };
  auto counted_worker = [&] {
    worker();
    std::lock_guard<std::mutex> lock(mutex);
    --workers_left;
    worker_ended.notify_all();
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < jobs; ++k) threads.emplace_back(counted_worker);
  {  // the bar ticks while the members run; the last worker's end wakes this at once
    std::unique_lock<std::mutex> lock(mutex);
    while (workers_left > 0) {
      worker_ended.wait_for(lock, std::chrono::milliseconds(250));
      lock.unlock();
      progress.tick();
      lock.lock();
    }
  }
  for (std::thread& t : threads) t.join();
  progress.finish();
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  return outcome;
}

// seeds.csv, summary.csv, the plots, report.md and the summary on stdout, from
// every member of the plan (all done).
int build_tables(const Plan& p, const std::vector<MemberResult>& done, PlotContext& plots, bool quiet,
                 std::chrono::steady_clock::time_point t0) {
  // The tables, in member order (seed within size), whatever order they finished
  // in. Every member names its count (sizes default to the scene's), so r.grains
  // is m.grains.
  std::vector<MemberResult> ordered;
  for (const EnsembleMember& m : p.members)
    for (const MemberResult& r : done)
      if (r.member.seed == m.seed && r.grains == m.grains) ordered.push_back(r);
  std::vector<EnsembleSummary> summaries;
  for (int n : p.sizes) {
    std::vector<MemberResult> same;
    for (const MemberResult& r : ordered)
      if (r.grains == n) same.push_back(r);
    summaries.push_back(summarise(same));
  }
  write_file_atomically((p.dir / "seeds.csv").string(), seeds_csv(ordered), "choose another --out");
  write_file_atomically((p.dir / "summary.csv").string(), summary_csv(summaries), "choose another --out");

  // The plots (headless) and report.md. No OpenGL here loses the pictures, not the ensemble.
  std::error_code ec;
  ReportInputs report;
  report.command = p.command;
  report.scene_name = p.scene.name;
  report.scene_toml = scene_to_toml(p.scene);
  report.members = ordered;
  report.sizes = summaries;
  report.tolerance = p.opt.tolerance;
  report.dnu = p.opt.dnu;
  report.plots = render::ensemble_plots(ordered, summaries);
  for (const std::string& f : render::ensemble_plot_files()) fs::remove(p.dir / f, ec);  // none stale from an older run
  try {
    plots.prepare();  // made already by an idle worker, unless none was
    if (!plots.headless) throw render::GraphicsError(plots.error);
    plots.headless->make_current();
    render::write_ensemble_plots(p.dir.string(), report.plots, *plots.headless);
  } catch (const std::exception& e) {  // no OpenGL here, or a picture that cannot be written
    report.plots_missing = e.what();
    report.plots.clear();
    for (const std::string& f : render::ensemble_plot_files()) fs::remove(p.dir / f, ec);
    std::cerr << "granular: ensemble: the plots were not drawn (" << e.what()
              << "); the tables and report.md are written\n";
  }
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_file_atomically((p.dir / "report.md").string(), ensemble_report(report), "choose another --out");
  for (const EnsembleSummary& e : summaries) {
    std::cout << fmt::format("N = {}: {} seeds: nu_J = {:.4f} +- {:.4f}, Z_c = {:.3f} +- {:.3f}; contacts above "
                             "isostatic ~ dnu^{:.3f} +- {:.3f}, Z_rf - Z_c ~ dnu^{:.3f} +- {:.3f}, P - P_J ~ dnu^{:.3f} "
                             "+- {:.3f}\n",
                             e.grains, e.members, e.nu_j_mean, e.nu_j_sd, e.z_c_mean, e.z_c_sd,
                             e.beta_iso.fit.exponent, e.beta_iso.exponent_err, e.beta.fit.exponent,
                             e.beta.exponent_err, e.psi.fit.exponent, e.psi.exponent_err);
    // A law that could not be fitted says so (omega* of a small packing is
    // often not resolved at two dnu).
    const auto law = [](const PooledFit& f) {
      if (!f.fit.ok) return std::string(": no fit (") + f.fit.reason + ")";
      return fmt::format(" ~ dnu^{:.3f}", f.fit.exponent) +
             (std::isfinite(f.exponent_err) ? fmt::format(" +- {:.3f}", f.exponent_err) : "");
    };
    std::cout << fmt::format("N = {}: {}{} ({} < 0 in {} of {} states), {} = {:.4g} +- {:.2g} (its means over dnu "
                             "within a factor {:.3f}), omega*{}\n",
                             e.grains, e.periodic ? "G" : "wall shear stiffness", law(e.shear),
                             e.periodic ? "G" : "it", e.shear_negative, e.states,
                             e.periodic ? "B" : "wall normal stiffness", e.bulk_mean, e.bulk_sd, e.bulk_ratio,
                             law(e.omega_star));
  }
  std::cout << "the tables are in " << (p.dir / "seeds.csv").string() << " and " << (p.dir / "summary.csv").string()
            << ", the report in " << (p.dir / "report.md").string() << "\n";
  if (!quiet)
    std::fprintf(stderr, "granular: ensemble: %.1f s\n",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return kExitOk;
}

// "K/N": shard K of N, 0 <= K < N.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  auto whole = [](const std::string& t) {
    return !t.empty() && t.size() <= 6 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash)) || !whole(text.substr(slash + 1)))
    throw Error(ErrorKind::Scene, "--shard " + shell_quote(text) + ": a shard is K/N, whole numbers with 0 <= K < N "
                                  "(e.g. --shard 0/4 ... --shard 3/4)");
  const std::size_t k = std::stoul(text.substr(0, slash)), n = std::stoul(text.substr(slash + 1));
  if (n == 0 || k >= n)
    throw Error(ErrorKind::Scene, fmt::format("--shard {}: K must be below N (shards 0/{} to {}/{})", text,
                                              std::max<std::size_t>(n, 1), std::max<std::size_t>(n, 1) - 1,
                                              std::max<std::size_t>(n, 1)));
  return {k, n};
}

std::string member_list(const Plan& p, const std::vector<std::size_t>& which, std::size_t most = 8) {
  std::string s;
  for (std::size_t k = 0; k < which.size() && k < most; ++k) {
    const EnsembleMember& m = p.members[which[k]];
    s += fmt::format("{}{} (seed {}, N {})", k ? ", " : "", which[k], m.seed, m.grains);
  }
  if (which.size() > most) s += fmt::format(" and {} more", which.size() - most);
  return s;
}

// --merge DIR: the tables once every member is done.
int merge_ensemble(const EnsembleArgs& a, std::chrono::steady_clock::time_point t0) {
  const Plan p = plan_from_folder(a.merge);
  const Scan s = scan_members(p);
  if (!s.todo.empty())
    throw Error(ErrorKind::Input,
                fmt::format("--merge {}: {} of {} members are not done: {}. Run them with granular ensemble --out {} "
                            "--member I (one per member), or all with {}; then --merge again",
                            a.merge, s.todo.size(), p.members.size(), member_list(p, s.todo), shell_quote(a.merge),
                            p.command));
  PlotContext plots;
  return build_tables(p, s.done, plots, a.quiet, t0);
}

// --out DIR --member I: one member of the ensemble planned in DIR.
int run_one_member(const EnsembleArgs& a) {
  const Plan p = plan_from_folder(a.out);
  if (a.member < 0 || static_cast<std::size_t>(a.member) >= p.members.size())
    throw Error(ErrorKind::Scene, fmt::format("--member {}: the ensemble in {} has members 0 to {}", a.member, a.out,
                                              p.members.size() - 1));
  const std::size_t i = static_cast<std::size_t>(a.member);
  Scan s = scan_members(p);
  const EnsembleMember& m = p.members[i];
  if (std::find(s.todo.begin(), s.todo.end(), i) == s.todo.end()) {
    std::cout << fmt::format("member {} (seed {}, N {}) is done already\n", i, m.seed, m.grains);
    return kExitOk;
  }
  set_dense_solver_threads(1);
  std::vector<MemberResult> done;
  const RunOutcome o = run_members(p, {i}, 1, a, done, nullptr);
  if (!o.failure.empty()) {
    print_error(o.failure);
    return o.failure_code;
  }
  if (o.elsewhere) {
    std::cout << fmt::format("member {} (seed {}, N {}) is being run by another process\n", i, m.seed, m.grains);
    return kExitOk;
  }
  if (done.empty()) return kExitInterrupted;
  std::cout << fmt::format("member {} (seed {}, N {}) is done in {}\n", i, m.seed, m.grains, a.out);
  return kExitOk;
}

// --slurm: the job array over the undone members and the merge after it.
int plan_slurm(const Plan& p, const Scan& s, const EnsembleArgs& a) {
  if (const std::string why = slurm_options_problem(a.slurm); !why.empty()) {
    print_error(why);
    return kExitUsage;
  }
  const std::string dir = fs::absolute(p.dir).lexically_normal().string();
  if (const std::string why = slurm_folder_problem(dir); !why.empty()) {
    print_error(why);
    return kExitUsage;
  }
  if (s.todo.empty()) {
    std::cout << "every member is done: granular ensemble --merge " << shell_quote(a.out) << " builds the tables\n";
    return kExitOk;
  }
  std::error_code ec;
  const std::string binary = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec || binary.empty()) throw Error(ErrorKind::Output, "cannot tell where this granular is (/proc/self/exe)");
  const SlurmScripts scripts = write_slurm_scripts(binary, dir, s.todo, a.slurm);
  std::cout << fmt::format("{} of {} members to run as a job array: {}\nthe tables after it: {}\n", s.todo.size(),
                           p.members.size(), scripts.members, scripts.merge);
  if (!a.slurm.submit) {
    std::cout << "submit with: jobs=$(sbatch --parsable " << shell_quote(scripts.members)
              << ") && sbatch --dependency=afterok:$jobs " << shell_quote(scripts.merge) << "\n";
    return kExitOk;
  }
  if (render::find_on_path("sbatch").empty()) {
    print_error("--submit: sbatch is not on PATH (Slurm's client; Debian's slurm-client). The scripts are written: "
                "submit them on a machine that has it, or leave --submit out");
    return kExitNoGraphics;
  }
  const SlurmJobs jobs = submit_slurm(scripts);
  std::cout << fmt::format("submitted: members job {} (array {}), merge job {} after it\n", jobs.members,
                           array_list(s.todo), jobs.merge);
  return kExitOk;
}

int run_ensemble(const EnsembleArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!a.merge.empty()) return merge_ensemble(a, t0);
  if (a.member >= 0) return run_one_member(a);
  const Plan p = plan_from_args(a);
  if (const int code = claim_folder(p, a); code != kExitOk) return code;
  Scan s = scan_members(p);
  if (a.slurm_on) return plan_slurm(p, s, a);

  std::vector<std::size_t> todo = s.todo;
  std::size_t shard = 0, shards = 1;
  if (!a.shard.empty()) {
    std::tie(shard, shards) = parse_shard(a.shard);
    std::vector<std::size_t> mine;
    for (std::size_t i : todo)
      if (i % shards == shard) mine.push_back(i);
    todo = mine;
  }
  // One member per core, the spectrum's dense solve included (spectrum.hpp).
  set_dense_solver_threads(1);
  const int jobs = std::max(1, std::min<int>(a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
                                             static_cast<int>(std::max<std::size_t>(1, todo.size()))));
  if (!a.quiet)
    std::cerr << fmt::format("granular: ensemble: {} members ({} seeds x {} sizes), {} done, {} to run on {} jobs{}\n",
                             p.members.size(), p.members.size() / p.sizes.size(), p.sizes.size(), s.done.size(),
                             todo.size(), jobs, a.shard.empty() ? "" : fmt::format(" (shard {}/{})", shard, shards));
  if (!a.quiet && s.stale > 0)
    std::cerr << fmt::format("granular: ensemble: {} of them {} done before the ensemble measured mechanics (no "
                             "moduli or ensemble hash in {} .json): {} again\n",
                             s.stale, s.stale == 1 ? "was" : "were", s.stale == 1 ? "its" : "their",
                             s.stale == 1 ? "it runs" : "they run");

  PlotContext plots;
  const RunOutcome o = run_members(p, todo, jobs, a, s.done, a.shard.empty() ? &plots : nullptr);
  if (!o.failure.empty()) {
    print_error(o.failure + fmt::format("\n{} of {} members are done in {}; the same command continues from them.",
                                        s.done.size(), p.members.size(), a.out));
    return o.failure_code;
  }
  const std::size_t missing = p.members.size() - s.done.size();
  if (!a.shard.empty() && !g_stop.load()) {
    std::cout << fmt::format("shard {}/{}: its members are done; {} of {} members are done in {}{}\n", shard, shards,
                             s.done.size(), p.members.size(), a.out,
                             missing == 0 ? "; granular ensemble --merge " + shell_quote(a.out) + " builds the tables"
                                          : "; once every shard has run, granular ensemble --merge " +
                                                shell_quote(a.out) + " builds the tables");
    return kExitOk;
  }
  if (o.elsewhere > 0 && !g_stop.load()) {
    std::cout << fmt::format("{} of {} members are done in {}; {} {} run by another process on the folder: once they "
                             "are done, granular ensemble --merge {} builds the tables\n",
                             s.done.size(), p.members.size(), a.out, o.elsewhere, o.elsewhere == 1 ? "is" : "are",
                             shell_quote(a.out));
    return kExitOk;
  }
  if (missing > 0) {
    std::cerr << fmt::format("\ngranular: ensemble interrupted: {} of {} members are done in {}; run the same command "
                             "again to continue.\n",
                             s.done.size(), p.members.size(), a.out);
    return kExitInterrupted;
  }
  return build_tables(p, s.done, plots, a.quiet, t0);
}

}  // namespace

void register_ensemble_command(CLI::App& app, Selected& selected) {
  auto a = std::make_shared<EnsembleArgs>();
  auto* sub = app.add_subcommand(
      "ensemble", "Many seeds (and sizes) of a scene, each measured from its own nu_J; resumable (docs/ensembles.md)");
  auto* scene = sub->add_option("SCENE", a->scene,
                                "A scene file (.toml) or a preset name (not with --member or --merge, which read it "
                                "from DIR)");
  add_set_option(*sub, a->sets);
  auto* seeds = sub->add_option("--seeds", a->seeds, "Seeds A-B (grains.radii.seed), e.g. 1-16")->type_name("A-B");
  sub->add_option("--sizes", a->sizes,
                  "Grain counts (default the scene's); the box width scales as sqrt(N), so the aspect stays")
      ->type_name("N1,N2,...")
      ->delimiter(',');
  sub->add_option("--jobs", a->jobs, "Members run at once (default: the cores)")
      ->type_name("J")
      ->check(whole_number_in(1, 256, "jobs", "--jobs 2"));
  auto* out = sub->add_option("--out", a->out, "Folder of the ensemble (made if missing; an existing one is continued)")
                  ->type_name("DIR");
  sub->add_option("--tolerance", a->tolerance, "The jamming finder's bracket in nu (default 1e-4)")->type_name("DNU");
  sub->add_option("--shard", a->shard,
                  "Only the members whose index in the ensemble's order is K mod N; no tables (--merge builds them)")
      ->type_name("K/N");
  auto* member = sub->add_option("--member", a->member,
                                 "Only member I of the ensemble planned in --out DIR (a Slurm array task's; the scene "
                                 "comes from DIR)")
                     ->type_name("I")
                     ->check(whole_number_in(0, 10'000'000, "member", "--member 0"));
  auto* merge = sub->add_option("--merge", a->merge,
                                "Build the tables, plots and report.md of the ensemble planned in DIR once every "
                                "member is done")
                    ->type_name("DIR");
  sub->add_flag("--slurm", a->slurm_on,
                "Write DIR/slurm/members.sbatch (a job array, a task per undone member) and merge.sbatch instead of "
                "running; with --submit, submit both");
  sub->add_option("--partition", a->slurm.partition, "--slurm: the partition (default the cluster's)")->type_name("P");
  sub->add_option("--time", a->slurm.time, "--slurm: each task's time limit, HH:MM:SS")->type_name("HH:MM:SS");
  sub->add_option("--max-running", a->slurm.max_running, "--slurm: array tasks at once (the array's %M)")
      ->type_name("M")
      ->check(whole_number_in(1, 100000, "array tasks at once", "--max-running 8"));
  sub->add_flag("--submit", a->slurm.submit, "--slurm: submit the scripts with sbatch and print the job ids");
  sub->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  // Testing aid, hidden (empty group): behave as if Ctrl-C came once K members finished.
  sub->add_option("--stop-after-members", a->stop_after_members, "")->group("")->type_name("K");
  std::string help(kExitCodeHelp);  // 130 keeps members here, not a checkpoint
  if (const std::size_t k = help.find("a checkpoint was written"); k != std::string::npos)
    help.replace(k, std::string("a checkpoint was written").size(), "every finished member is kept");
  sub->footer(help);
  sub->callback([&selected, a, scene, seeds, out, member, merge] {
    // Which options go together: SCENE plans (with --seeds and --out); --member
    // and --merge read the plan from a folder.
    std::string why;
    const bool from_folder = member->count() > 0 || merge->count() > 0;
    if (member->count() && merge->count()) why = "--member and --merge are two different steps: give one";
    else if (from_folder && (scene->count() || seeds->count() || !a->sizes.empty() || !a->sets.empty() || !a->shard.empty() || a->slurm_on))
      why = "--member and --merge read the scene and the members from the folder: leave out SCENE, --seeds, "
            "--sizes, --set, --shard and --slurm";
    else if (member->count() && !out->count()) why = "--member I needs --out DIR, the folder the ensemble was planned in";
    else if (merge->count() && out->count()) why = "--merge DIR names the folder: leave out --out";
    else if (!from_folder && !scene->count()) why = "give a SCENE (or --merge DIR, or --out DIR --member I)";
    else if (!from_folder && !seeds->count()) why = "--seeds A-B is required with a SCENE (e.g. --seeds 1-16)";
    else if (!from_folder && !out->count()) why = "--out DIR is required with a SCENE";
    else if (!a->shard.empty() && a->slurm_on) why = "--shard and --slurm are two ways to split an ensemble: give one";
    else if (!a->slurm_on && (!a->slurm.partition.empty() || !a->slurm.time.empty() || a->slurm.max_running || a->slurm.submit))
      why = "--partition, --time, --max-running and --submit go with --slurm";
    if (!why.empty()) {
      selected = [why] {
        print_error(why);
        return kExitUsage;
      };
      return;
    }
    selected = [a] { return guarded([a] { return run_ensemble(*a); }); };
  });
}

}  // namespace granular::app
