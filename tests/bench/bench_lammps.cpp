// The engine against LAMMPS on the same work: particle-steps per second of one
// dense scene stepped K times, our engine on one thread against `lmp` serial and
// `mpirun -np P lmp`.
//
//   bench_lammps [--csv PATH] [--sizes N,N,...] [--steps K] [--repeats R] [--nu NU]
//                [--np P] [--pair gran/hooke|granular] [--lmp PATH] [--mpirun PATH]
//                [--work DIR]
//
// Design note. For each N the scene is a fully periodic box of N grains (the
// seed's radii and contact law), the same as
//   granular export-lammps periodic DIR --set grains.count=N --set box.width=W
//           --set protocol.nu_start=NU --set protocol.nu_end=NU+0.01
// swept by the engine through its affine approach to NU and a few hundred steps
// into the relaxation there: dense, jammed, moving. That one state is handed to
// both sides (the engine as a fresh World, LAMMPS as the exported data file with
// a plain `run K`), so both do the same contacts, the same neighbour-list skin
// (0.3) and the same number of steps. LAMMPS's time is its own "Loop time" (the
// run without setup); ours is the K steps of World::step (with the energy ledger
// the engine always keeps). Each measurement is repeated R times and the median
// taken: the machine may be shared.
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "granular/experiment.hpp"
#include "granular/lammps_export.hpp"
#include "granular/presets.hpp"

namespace {

namespace fs = std::filesystem;
using namespace granular;

struct Options {
  std::string csv = "bench_lammps.csv";
  std::vector<int> sizes = {10000, 100000};
  long long steps = 1000;
  int repeats = 3;
  double nu = 0.84;
  int np = 2;
  std::string pair = "gran/hooke";
  std::string lmp = "lmp", mpirun = "mpirun";
  std::string work;
};

std::vector<int> parse_sizes(const char* text) {
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::atoi(item.c_str()));
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The dense scene: a periodic box that reaches `nu` at a square shape.
struct Scene {
  Settings settings;
  std::vector<std::string> sets;
  State state;
  Box box;
  WorldSettings world;
  double nu = 0;
  long long contacts = 0;
};

Scene make_scene(int n, double nu) {
  Scene sc;
  // Mean disk area of N(0.5, 0.1) radii: pi (0.25 + 0.01). The placement box (nu =
  // 0.45, the preset's grains.placement_packing) is then about square, and the
  // isotropic approach keeps the shape.
  const double width = std::sqrt(n * std::acos(-1.0) * 0.26 / 0.45);
  char w[32], a[32], b[32];
  std::snprintf(w, sizeof w, "%.4g", width);
  std::snprintf(a, sizeof a, "%.4g", nu);
  std::snprintf(b, sizeof b, "%.4g", nu + 0.01);
  sc.sets = {"grains.count=" + std::to_string(n), std::string("box.width=") + w,
             std::string("protocol.nu_start=") + a, std::string("protocol.nu_end=") + b};
  sc.settings = load_preset("periodic", sc.sets);
  Experiment e(sc.settings);
  // Through the affine approach (k < 0, unrecorded) to nu, then into the relaxation.
  while (e.protocol_state().grid_index < 0) e.advance(64);
  e.advance(500);
  sc.state = e.world().state();
  sc.box = e.world().box();
  sc.world = e.world().settings();
  sc.nu = e.nu();
  sc.contacts = static_cast<long long>(e.world().contacts().size());
  return sc;
}

// The 1-minute load average: how shared the machine was.
std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string one;
  f >> one;
  return one.empty() ? "?" : one;
}

double engine_seconds(const Scene& sc, long long steps, int threads = 1) {
  WorldSettings ws = sc.world;
  ws.threads = threads;
  World w(sc.state, sc.box, ws);
  const auto t0 = std::chrono::steady_clock::now();
  for (long long k = 0; k < steps; ++k) w.step();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// LAMMPS's loop time of the `run K` in DIR, or a negative number when it failed.
double lammps_seconds(const Options& o, const fs::path& dir, int ranks) {
  std::string cmd = "cd '";
  cmd.append(dir.string()).append("' && OMP_NUM_THREADS=1 ");
  if (ranks > 1)
    cmd.append("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 '")
        .append(o.mpirun)
        .append("' -np ")
        .append(std::to_string(ranks))
        .append(" ");
  cmd.append("'").append(o.lmp).append("' -in in.granular -log log.lammps -screen none > screen.txt 2>&1");
  const int rc = std::system(cmd.c_str());
  if (!WIFEXITED(rc) || WEXITSTATUS(rc) != 0) {
    std::fprintf(stderr, "bench_lammps: `%s` failed:\n%s\n", cmd.c_str(), slurp(dir / "screen.txt").c_str());
    return -1;
  }
  const std::vector<LammpsLoopTime> loops = read_lammps_loop_times(slurp(dir / "log.lammps"));
  if (loops.empty()) return -1;
  return loops.back().seconds;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    auto arg = [&](const char* name) { return !std::strcmp(argv[i], name) && i + 1 < argc; };
    if (arg("--csv")) o.csv = argv[++i];
    else if (arg("--sizes")) o.sizes = parse_sizes(argv[++i]);
    else if (arg("--steps")) o.steps = std::atoll(argv[++i]);
    else if (arg("--repeats")) o.repeats = std::atoi(argv[++i]);
    else if (arg("--nu")) o.nu = std::atof(argv[++i]);
    else if (arg("--np")) o.np = std::atoi(argv[++i]);
    else if (arg("--pair")) o.pair = argv[++i];
    else if (arg("--lmp")) o.lmp = argv[++i];
    else if (arg("--mpirun")) o.mpirun = argv[++i];
    else if (arg("--work")) o.work = argv[++i];
    else {
      std::fprintf(stderr,
                   "usage: bench_lammps [--csv PATH] [--sizes N,N,...] [--steps K] [--repeats R] [--nu NU] [--np P]\n"
                   "                    [--pair gran/hooke|granular] [--lmp PATH] [--mpirun PATH] [--work DIR]\n");
      return 1;
    }
  }
  if (o.pair != "gran/hooke" && o.pair != "granular") {
    std::fprintf(stderr, "bench_lammps: --pair must be gran/hooke or granular\n");
    return 1;
  }
  const fs::path work = o.work.empty() ? fs::temp_directory_path() / "granular_bench_lammps" : fs::path(o.work);
  std::FILE* out = std::fopen(o.csv.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "bench_lammps: cannot write %s\n", o.csv.c_str());
    return 4;
  }
  const std::string machine = bench::machine();
  std::printf("machine: %s (load average %s at the start)\n", machine.c_str(), load_average().c_str());
  std::printf("scene: periodic box at nu = %.3g, %lld steps, median of %d, pair_style %s, engine on 1 thread and on "
              "%d (against lmp -np %d)\n\n",
              o.nu, o.steps, o.repeats, o.pair.c_str(), o.np, o.np);
  std::printf("%9s %9s | %12s %12s %12s | %9s %9s\n", "particles", "contacts", "engine", "lmp", "lmp -np", "eng/lmp",
              "eng/lmpNP");
  std::printf("%9s %9s | %12s %12s %12s | %9s %9s\n", "", "", "p-steps/s", "p-steps/s", "p-steps/s", "", "");
  std::fprintf(out,
               "particles,contacts,nu,steps,repeats,pair_style,engine_seconds,engine_particle_steps_per_second,"
               "lammps_seconds,lammps_particle_steps_per_second,lammps_np,lammps_np_seconds,"
               "lammps_np_particle_steps_per_second,ratio_engine_to_lammps,ratio_engine_to_lammps_np,engine_np_seconds,"
               "engine_np_particle_steps_per_second,ratio_engine_np_to_lammps_np,machine\n");
  int status = 0;
  for (int n : o.sizes) {
    const Scene sc = make_scene(n, o.nu);
    std::string sets;
    for (const auto& s : sc.sets) sets += " --set " + s;
    std::fprintf(stderr, "bench_lammps: N = %d: granular export-lammps periodic DIR%s (state after the approach)\n",
                 n, sets.c_str());
    const int atoms = sc.state.size();
    const double work_units = static_cast<double>(atoms) * static_cast<double>(o.steps);

    LammpsExportOptions lo;
    lo.pair = o.pair == "granular" ? LammpsPairStyle::Granular : LammpsPairStyle::GranHooke;
    lo.run_steps = o.steps;
    lo.thermo_every = 0;  // first and last step only
    const fs::path dir = work / ("n" + std::to_string(n));
    write_lammps_export(dir.string(), export_lammps(sc.settings, sc.state, sc.box, sc.world, lo));
    // Interleaved, so that a load that comes and goes on a shared machine hits
    // every column alike.
    std::vector<double> eng, l1, lnp, eng_np;
    for (int r = 0; r < o.repeats; ++r) {
      eng.push_back(engine_seconds(sc, o.steps));
      l1.push_back(lammps_seconds(o, dir, 1));
      if (o.np > 1) lnp.push_back(lammps_seconds(o, dir, o.np));
      if (o.np > 1) eng_np.push_back(engine_seconds(sc, o.steps, o.np));  // as many threads as LAMMPS's ranks
      std::fprintf(stderr, "bench_lammps: N = %d, repeat %d: engine %.3f s, lmp %.3f s, lmp -np %d %.3f s (load %s)\n",
                   n, r + 1, eng.back(), l1.back(), o.np, o.np > 1 ? lnp.back() : 0.0, load_average().c_str());
    }

    const double te = bench::median(eng), t1 = bench::median(l1), tn = o.np > 1 ? bench::median(lnp) : -1;
    if (t1 <= 0 || (o.np > 1 && tn <= 0)) status = 3;
    const double re = work_units / te, r1 = t1 > 0 ? work_units / t1 : 0, rn = tn > 0 ? work_units / tn : 0;
    const double q1 = r1 > 0 ? re / r1 : 0, qn = rn > 0 ? re / rn : 0;
    const double te_np = o.np > 1 ? bench::median(eng_np) : -1;
    const double re_np = te_np > 0 ? work_units / te_np : 0, q_np = rn > 0 ? re_np / rn : 0;
    std::printf("%9d %9lld | %12.3g %12.3g %12.3g | %9.2f %9.2f\n", atoms, sc.contacts, re, r1, rn, q1, qn);
    std::fflush(stdout);
    std::fprintf(out, "%d,%lld,%.6g,%lld,%d,%s,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%.6g,%.4g,%.4g,%.6g,%.6g,%.4g,\"%s\"\n",
                 atoms, sc.contacts, sc.nu, o.steps, o.repeats, o.pair.c_str(), te, re, t1, r1, o.np, tn, rn, q1, qn,
                 te_np, re_np, q_np, machine.c_str());
    std::fflush(out);
  }
  std::fclose(out);
  std::printf("\nCSV: %s\n", o.csv.c_str());
  return status;
}
