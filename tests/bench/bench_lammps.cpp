// The engine against LAMMPS on the same work, over a suite of scenes: particle-
// steps per second of each scene stepped K times, our engine on one thread against
// `lmp` serial and on P threads against `mpirun -np P lmp`, with the engine's
// phase shares and neighbour-list rebuilds beside each ratio.
//
//   bench_lammps [--csv PATH] [--scenes rest,walled,compressed,gas] [--sizes N,N,...]
//                [--steps K] [--repeats R] [--nu NU] [--np P] [--pair gran/hooke|granular]
//                [--lmp PATH] [--mpirun PATH] [--work DIR] [--no-lammps]
//
// The scenes (each the same state handed to both sides: the engine as a fresh
// World, LAMMPS as the exported data file with a plain `run K`, walls held):
//   rest        the teaching preset's start, widened to N grains: rough walls,
//               x-periodic, grains placed at nu = 0.45 at rest (what `granular
//               bench teaching` times): no contact, the list never rebuilt.
//   walled      the large preset's placement (nu = 0.6) jumped affinely to nu =
//               0.85: a dense walled packing from a random start, overlapping and
//               moving fast; dt = 0.02, gamma_n = 1, x-periodic, rough walls held.
//   compressed  a periodic box swept by the engine's affine approach to NU (0.84)
//               and 500 steps into the relaxation there: dense, jammed, moving.
//   gas         a periodic box at nu = 0.2, grains with random velocities (0.05
//               per component): a dilute gas of binary collisions.
// LAMMPS's time is its own "Loop time" (the run without setup); ours is the K steps
// of World::step (with the energy ledger the engine always keeps). The columns take
// turns, R rounds, and each is the median of its rounds: the machine is shared, and
// the 1-minute load average at each round goes into the CSV.
//
// Before the scenes, a STREAM-like triad and a multiply-add loop measure this
// machine's memory bandwidth and peak, for the roofline columns (bytes and flops
// per grain-step, counted from what the step's passes read and write).
//
// 10^6 grains do not fit a 15-minute run on two shared cores; they run with
//   bench_lammps --sizes 1000000 --steps 100 --csv lammps_1e6.csv
#include <malloc.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/jamming.hpp"
#include "granular/lammps_export.hpp"
#include "granular/presets.hpp"
#include "bench_common.hpp"
#include "neighbour_list.hpp"

namespace {

namespace fs = std::filesystem;
using namespace granular;

struct Options {
  std::string csv = "bench_lammps.csv";
  std::vector<std::string> scenes = {"rest", "walled", "compressed", "gas"};
  std::vector<int> sizes = {10000, 100000};
  long long steps = 500;
  int repeats = 5;
  double nu = 0.84;
  int np = 2;
  std::string pair = "gran/hooke";
  std::string lmp = "lmp", mpirun = "mpirun";
  std::string work;
  bool lammps = true;
};

std::vector<std::string> split(const char* text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

struct Scene {
  std::string name;
  Settings settings;
  std::vector<std::string> sets;
  State state;
  Box box;
  WorldSettings world;
  double nu = 0;
  long long contacts = 0;
};

double free_area(const State& s) {
  return std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
}

void take(Scene& sc, const World& w, double nu) {
  sc.state = w.state();
  sc.box = w.box();
  sc.world = w.settings();
  sc.nu = nu;
  sc.contacts = static_cast<long long>(w.contacts().size());
}

Scene make_scene(const std::string& name, int n, double nu) {
  Scene sc;
  sc.name = name;
  // Mean disk area of N(0.5, 0.1) radii: pi (0.25 + 0.01).
  const double disk = std::acos(-1.0) * 0.26;
  if (name == "rest") {
    // The teaching preset's aspect: 2000 grains in a box 50 wide.
    sc.sets = {"grains.count=" + std::to_string(n), "box.width=" + num(50.0 * std::sqrt(n / 2000.0))};
    sc.settings = load_preset("teaching", sc.sets);
    Experiment e(sc.settings);
    take(sc, e.world(), e.nu());
  } else if (name == "walled") {
    // The large preset's aspect: 10^5 grains in a box 300 wide.
    sc.sets = {"grains.count=" + std::to_string(n), "box.width=" + num(300.0 * std::sqrt(n / 1e5)), "time.dt=0.02"};
    sc.settings = load_preset("large", sc.sets);
    Experiment e(sc.settings);
    World w = e.world();
    compress_affinely_to(w, 0.85, free_area(w.state()));
    take(sc, w, free_area(w.state()) / w.box().area());
  } else if (name == "compressed") {
    // The placement box (nu = 0.45, the preset's grains.placement_packing) is about
    // square, and the isotropic approach keeps the shape.
    sc.sets = {"grains.count=" + std::to_string(n), "box.width=" + num(std::sqrt(n * disk / 0.45)),
               "protocol.nu_start=" + num(nu), "protocol.nu_end=" + num(nu + 0.01)};
    sc.settings = load_preset("periodic", sc.sets);
    Experiment e(sc.settings);
    // Through the affine approach (k < 0, unrecorded) to nu, then into the relaxation.
    while (e.protocol_state().grid_index < 0) e.advance(64);
    e.advance(500);
    take(sc, e.world(), e.nu());
  } else if (name == "gas") {
    sc.sets = {"grains.count=" + std::to_string(n), "box.width=" + num(std::sqrt(n * disk / 0.2)),
               "grains.placement_packing=0.2"};
    sc.settings = load_preset("periodic", sc.sets);
    Experiment e(sc.settings);
    State s = e.world().state();
    std::mt19937_64 gen(7);
    std::normal_distribution<double> v(0.0, 0.05);
    for (int i = 0; i < s.n_free; ++i) s.vx[i] = v(gen), s.vy[i] = v(gen);
    World w(s, e.world().box(), e.world().settings());
    take(sc, w, e.nu());
  } else {
    std::fprintf(stderr, "bench_lammps: unknown scene '%s' (rest, walled, compressed, gas)\n", name.c_str());
    std::exit(1);
  }
  return sc;
}

// The 1-minute load average: how shared the machine was.
double load_average() {
  std::ifstream f("/proc/loadavg");
  double one = -1;
  f >> one;
  return one;
}

struct EngineRun {
  double seconds = 0;
  StepProfile profile;
  double pairs_per_grain = 0;
};

EngineRun engine_run(const Scene& sc, long long steps, int threads) {
  WorldSettings ws = sc.world;
  ws.threads = threads;
  World w(sc.state, sc.box, ws);
  const auto t0 = std::chrono::steady_clock::now();
  for (long long k = 0; k < steps; ++k) w.step();
  EngineRun r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.profile = w.profile();
  r.pairs_per_grain = static_cast<double>(w.neighbours().pair_count()) / std::max(1, sc.state.n_free);
  return r;
}

// Heap bytes a World of the scene holds after a few steps, per particle: its own
// state, list and scratch (the scene's copy of the state is not counted).
double world_bytes_per_particle(const Scene& sc) {
  const std::size_t before = mallinfo2().uordblks;
  World w(sc.state, sc.box, sc.world);
  for (int k = 0; k < 5; ++k) w.step();
  return static_cast<double>(mallinfo2().uordblks - before) / sc.state.size();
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

// ---- the machine's roofline

// Bytes per second of a = b + s c over arrays far larger than the caches, on
// `threads` threads, counted as the traffic: two reads, and a store that also reads
// the line first (write-allocate), 32 bytes an element. Best of 20 passes of a few
// milliseconds: on shared cores the best is the one that had a core to itself.
double stream_bandwidth(int threads) {
  const std::size_t n = std::size_t{1} << 23;  // 64 MiB an array
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  double best = 0;
  for (int rep = 0; rep < 20; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        const std::size_t lo = n * t / threads, hi = n * (t + 1) / threads;
        for (std::size_t i = lo; i < hi; ++i) a[i] = b[i] + 3.0 * c[i];
      });
    for (auto& th : pool) th.join();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, 32.0 * static_cast<double>(n) / s);
  }
  if (a[n / 2] != 7.0) std::fprintf(stderr, "bench_lammps: the triad went wrong\n");
  return best;
}

// Flops per second of one core doing independent multiplies and adds (no fused
// multiply-add: the build has none, so this is the step's peak); best of 300
// stretches of about a millisecond, for the same reason as the triad's.
#if defined(__x86_64__)
[[gnu::target("avx2")]]
#endif
double peak_flops() {
  // Six chains of multiplies and six of adds, independent: enough to cover both
  // units' latency, few enough to stay in registers.
  typedef double v4 __attribute__((vector_size(32)));
  const v4 mul = {0.999999, 0.999999, 0.999999, 0.999999}, add = {1e-7, 1e-7, 1e-7, 1e-7};
  // Named variables, not an array: an array's elements would live in memory.
  v4 m0 = mul, m1 = mul, m2 = mul, m3 = mul, m4 = mul, m5 = mul;
  v4 a0 = add, a1 = add, a2 = add, a3 = add, a4 = add, a5 = add;
  const long long iters = 200'000;
  double best = 0;
  for (int rep = 0; rep < 300; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long long i = 0; i < iters; ++i) {
      m0 *= mul, m1 *= mul, m2 *= mul, m3 *= mul, m4 *= mul, m5 *= mul;
      a0 += add, a1 += add, a2 += add, a3 += add, a4 += add, a5 += add;
      asm("" : "+x"(m0), "+x"(m1), "+x"(m2), "+x"(m3), "+x"(m4), "+x"(m5));  // keeps the loop as written
      asm("" : "+x"(a0), "+x"(a1), "+x"(a2), "+x"(a3), "+x"(a4), "+x"(a5));
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, 6.0 * 2 * 4 * static_cast<double>(iters) / s);
  }
  const v4 sum = m0 + m1 + m2 + m3 + m4 + m5 + a0 + a1 + a2 + a3 + a4 + a5;
  if (!std::isfinite(sum[0])) std::fprintf(stderr, "bench_lammps: the peak loop went wrong\n");
  return best;
}

// Memory traffic of one grain-step (reads, and writes twice for write-allocate, as
// the triad counts them): the first half reads x y vx vy fx fy 1/m x0 y0 and
// writes x y vx vy drift (152 B); the force pass reads start and the grain's x y
// vx vy r m (partners' mostly from cache: they sit near in memory), 4 B a listed
// partner, and writes fx fy (84 B + 4 p); the second half reads vx vy fx fy 1/m and
// writes vx vy (72 B); the kinetic sum reads m vx vy (24 B). A rebuild reads x y r
// and writes the cells, the partners and x0 y0 (about 100 B + 8 p), per step
// times the rebuild rate.
double bytes_per_grain_step(double pairs, double rebuild_rate) {
  return 152 + 84 + 4 * pairs + 72 + 24 + rebuild_rate * (100 + 8 * pairs);
}
// Flops: 7 a listed pair (separation, squared distance against the reach), about
// 30 a touching one (normal, relative velocity, spring and dashpot, both grains'
// sums, the energy ledger; the square root and two divisions counted as one each),
// 26 for the two half-steps and the kinetic sum.
double flops_per_grain_step(double pairs, double contacts) { return 26 + 7 * pairs + 30 * contacts; }

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    auto arg = [&](const char* name) { return !std::strcmp(argv[i], name) && i + 1 < argc; };
    if (arg("--csv")) o.csv = argv[++i];
    else if (arg("--scenes")) o.scenes = split(argv[++i]);
    else if (arg("--sizes")) {
      o.sizes.clear();
      for (const auto& s : split(argv[++i])) o.sizes.push_back(std::atoi(s.c_str()));
    } else if (arg("--steps")) o.steps = std::atoll(argv[++i]);
    else if (arg("--repeats")) o.repeats = std::atoi(argv[++i]);
    else if (arg("--nu")) o.nu = std::atof(argv[++i]);
    else if (arg("--np")) o.np = std::atoi(argv[++i]);
    else if (arg("--pair")) o.pair = argv[++i];
    else if (arg("--lmp")) o.lmp = argv[++i];
    else if (arg("--mpirun")) o.mpirun = argv[++i];
    else if (arg("--work")) o.work = argv[++i];
    else if (!std::strcmp(argv[i], "--no-lammps")) o.lammps = false;
    else {
      std::fprintf(stderr,
                   "usage: bench_lammps [--csv PATH] [--scenes rest,walled,compressed,gas] [--sizes N,N,...] "
                   "[--steps K]\n                    [--repeats R] [--nu NU] [--np P] [--pair gran/hooke|granular] "
                   "[--lmp PATH]\n                    [--mpirun PATH] [--work DIR] [--no-lammps]\n");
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
  const double bw1 = stream_bandwidth(1), bw2 = stream_bandwidth(2), peak = peak_flops();
  std::printf("machine: %s (load average %.2f at the start)\n", machine.c_str(), load_average());
  std::printf("triad bandwidth %.1f GB/s on 1 thread, %.1f GB/s on 2; peak %.1f Gflop/s a core (multiply + add)\n",
              bw1 / 1e9, bw2 / 1e9, peak / 1e9);
  std::printf("%d steps a run, median of %d interleaved rounds, pair_style %s; engine on 1 thread and on %d (against "
              "lmp -np %d)\n\n",
              static_cast<int>(o.steps), o.repeats, o.pair.c_str(), o.np, o.np);
  std::printf("%-10s %8s %6s | %10s %10s %6s | %10s %10s %6s | %5s %5s %5s | %8s %7s | %5s\n", "scene", "particles",
              "nu", "engine", "lmp", "ratio", "engine -T", "lmp -np", "ratio", "force", "neigh", "integ", "rebuilds",
              "ms each", "load");
  std::fprintf(out,
               "scene,particles,grains,contacts,nu,steps,repeats,pair_style,engine_seconds,"
               "engine_particle_steps_per_second,lammps_seconds,lammps_particle_steps_per_second,ratio_engine_to_lammps,"
               "lammps_np,engine_np_seconds,engine_np_particle_steps_per_second,lammps_np_seconds,"
               "lammps_np_particle_steps_per_second,ratio_engine_np_to_lammps_np,"
               "forces,neighbours,integrate,walls,observables,"
               "forces_np,neighbours_np,integrate_np,walls_np,observables_np,"
               "neighbour_builds,ms_per_build,ms_per_build_np,listed_pairs_per_grain,bytes_per_particle,"
               "bytes_per_grain_step,flops_per_grain_step,stream_bytes_per_second,stream_np_bytes_per_second,"
               "peak_flops_per_second,roofline_ns_per_grain_step,load_1min_median,load_1min_max,machine\n");
  int status = 0;
  for (int n : o.sizes) {
    for (const std::string& name : o.scenes) {
      const Scene sc = make_scene(name, n, o.nu);
      std::string sets;
      for (const auto& s : sc.sets) sets += " --set " + s;
      std::fprintf(stderr, "bench_lammps: %s, N = %d: granular export-lammps %s DIR%s (state as built here)\n",
                   name.c_str(), n, sc.settings.name.c_str(), sets.c_str());
      const int atoms = sc.state.size();
      const double work_units = static_cast<double>(atoms) * static_cast<double>(o.steps);

      const fs::path dir = work / (name + "_n" + std::to_string(n));
      if (o.lammps) {
        LammpsExportOptions lo;
        lo.pair = o.pair == "granular" ? LammpsPairStyle::Granular : LammpsPairStyle::GranHooke;
        lo.run_steps = o.steps;
        lo.thermo_every = 0;  // first and last step only
        write_lammps_export(dir.string(), export_lammps(sc.settings, sc.state, sc.box, sc.world, lo));
      }
      // Interleaved, so that a load that comes and goes on a shared machine hits
      // every column alike.
      std::vector<EngineRun> eng, eng_np;
      std::vector<double> l1, lnp, loads;
      for (int r = 0; r < o.repeats; ++r) {
        eng.push_back(engine_run(sc, o.steps, 1));
        if (o.lammps) l1.push_back(lammps_seconds(o, dir, 1));
        if (o.np > 1 && o.lammps) lnp.push_back(lammps_seconds(o, dir, o.np));
        if (o.np > 1) eng_np.push_back(engine_run(sc, o.steps, o.np));  // as many threads as LAMMPS's ranks
        loads.push_back(load_average());
        std::fprintf(stderr, "bench_lammps: %s N = %d, round %d: engine %.3f s, lmp %.3f s, engine -T %d %.3f s, "
                     "lmp -np %d %.3f s (load %.2f)\n", name.c_str(), n, r + 1, eng.back().seconds,
                     l1.empty() ? 0.0 : l1.back(), o.np, eng_np.empty() ? 0.0 : eng_np.back().seconds, o.np,
                     lnp.empty() ? 0.0 : lnp.back(), loads.back());
      }
      // The phases of the run nearest the median.
      auto median_run = [](const std::vector<EngineRun>& runs) {
        std::vector<double> s;
        for (const auto& r : runs) s.push_back(r.seconds);
        const double med = bench::median(s);
        const EngineRun* best = &runs[0];
        for (const auto& r : runs)
          if (std::abs(r.seconds - med) < std::abs(best->seconds - med)) best = &r;
        EngineRun m = *best;
        m.seconds = med;
        return m;
      };
      const EngineRun e1 = median_run(eng);
      const EngineRun en = o.np > 1 ? median_run(eng_np) : EngineRun{};
      const double t1 = o.lammps ? bench::median(l1) : -1, tn = o.lammps && o.np > 1 ? bench::median(lnp) : -1;
      if (o.lammps && (t1 <= 0 || (o.np > 1 && tn <= 0))) status = 3;
      const double re = work_units / e1.seconds, r1 = t1 > 0 ? work_units / t1 : 0;
      const double ren = en.seconds > 0 ? work_units / en.seconds : 0, rn = tn > 0 ? work_units / tn : 0;
      const double q1 = r1 > 0 ? re / r1 : 0, qn = rn > 0 ? ren / rn : 0;
      auto share = [](const StepProfile& p, double StepProfile::*phase) {
        return p.total() > 0 ? p.*phase / p.total() : 0.0;
      };
      auto per_build = [](const StepProfile& p) {
        return p.neighbour_builds > 0 ? 1e3 * p.neighbours / static_cast<double>(p.neighbour_builds) : 0.0;
      };
      const double bytes = world_bytes_per_particle(sc);
      const double rate = static_cast<double>(e1.profile.neighbour_builds) / static_cast<double>(o.steps);
      const double contacts_per_grain = static_cast<double>(sc.contacts) / std::max(1, sc.state.n_free);
      const double traffic = bytes_per_grain_step(e1.pairs_per_grain, rate);
      const double flops = flops_per_grain_step(e1.pairs_per_grain, contacts_per_grain);
      const double roofline_ns = 1e9 * std::max(traffic / bw1, flops / peak);
      const double load_med = bench::median(loads), load_max = *std::max_element(loads.begin(), loads.end());
      std::printf("%-10s %8d %6.3f | %10.3g %10.3g %6.2f | %10.3g %10.3g %6.2f | %4.0f%% %4.0f%% %4.0f%% | %8lld %7.3g | "
                  "%5.2f\n",
                  name.c_str(), atoms, sc.nu, re, r1, q1, ren, rn, qn, 100 * share(e1.profile, &StepProfile::forces),
                  100 * share(e1.profile, &StepProfile::neighbours), 100 * share(e1.profile, &StepProfile::integrate),
                  e1.profile.neighbour_builds, per_build(e1.profile), load_med);
      std::fflush(stdout);
      std::fprintf(out,
                   "%s,%d,%d,%lld,%.6g,%lld,%d,%s,%.6g,%.6g,%.6g,%.6g,%.4g,%d,%.6g,%.6g,%.6g,%.6g,%.4g,"
                   "%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%lld,%.4g,%.4g,%.3f,%.1f,%.1f,%.1f,%.4g,%.4g,"
                   "%.4g,%.3g,%.2f,%.2f,\"%s\"\n",
                   name.c_str(), atoms, sc.state.n_free, sc.contacts, sc.nu, o.steps, o.repeats, o.pair.c_str(),
                   e1.seconds, re, t1, r1, q1, o.np, en.seconds, ren, tn, rn, qn,
                   share(e1.profile, &StepProfile::forces), share(e1.profile, &StepProfile::neighbours),
                   share(e1.profile, &StepProfile::integrate), share(e1.profile, &StepProfile::walls),
                   share(e1.profile, &StepProfile::observables), share(en.profile, &StepProfile::forces),
                   share(en.profile, &StepProfile::neighbours), share(en.profile, &StepProfile::integrate),
                   share(en.profile, &StepProfile::walls), share(en.profile, &StepProfile::observables),
                   e1.profile.neighbour_builds, per_build(e1.profile), per_build(en.profile), e1.pairs_per_grain, bytes,
                   traffic, flops, bw1, bw2, peak, roofline_ns, load_med, load_max, machine.c_str());
      std::fflush(out);
    }
  }
  std::fclose(out);
  std::printf("\nCSV: %s\n", o.csv.c_str());
  return status;
}
