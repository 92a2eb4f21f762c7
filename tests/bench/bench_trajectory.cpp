// What a trajectory costs (README, Trajectories): bytes per grain per frame of each
// format, the time to copy a frame out of the world (the engine thread's share), to
// find its contacts, to format it and to write it (the writer thread's),
// and how much a run slows down when it writes a frame every K steps.
//
//   bench_trajectory [--csv PATH] [--grains N] [--steps S] [--every K] [--repeats R] [--dir DIR]
//
// The scene is the dense packing (granular::dense_packing, nu = 0.85) of about N
// grains (default 10^5) with small random velocities, stepped as plain MD. The
// slowdown compares, in the same process and interleaved, S steps without a
// trajectory against S steps that queue a frame every K steps to a
// TrajectoryWriter (the writer thread formats and writes while the run steps on;
// the time includes waiting for the last frame to be on disk). Medians of R.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "granular/atomic_file.hpp"
#include "granular/trajectory.hpp"
#include "bench_common.hpp"
#include "dense_packing.hpp"
#include "trajectory_formats.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

int main(int argc, char** argv) {
  std::string csv = "bench_trajectory.csv", dir = "/tmp/granular_bench_trajectory";
  long long grains = 100000, steps = 3000, every = 100;
  int repeats = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--grains") && i + 1 < argc) grains = std::atoll(argv[++i]);
    else if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) steps = std::atoll(argv[++i]);
    else if (!std::strcmp(argv[i], "--every") && i + 1 < argc) every = std::atoll(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--dir") && i + 1 < argc) dir = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_trajectory [--csv PATH] [--grains N] [--steps S] [--every K] [--repeats R] "
                           "[--dir DIR]\n");
      return 1;
    }
  }
  if (grains < 1 || steps < 1 || every < 1 || repeats < 1) {
    std::fprintf(stderr, "bench_trajectory: --grains, --steps, --every and --repeats must be >= 1\n");
    return 1;
  }
  std::FILE* out = std::fopen(csv.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "bench_trajectory: cannot write %s\n", csv.c_str());
    return 4;
  }
  namespace fs = std::filesystem;
  fmt::print("machine: {}\n", granular::bench::machine());
  granular::DensePacking d = granular::dense_packing(static_cast<int>(grains));
  std::mt19937_64 gen(42);
  std::normal_distribution<double> kick(0.0, 0.014);
  for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = kick(gen), d.state.vy[i] = kick(gen);
  const int n = d.state.size();

  // ---- one frame: copy, format, write ----
  granular::World probe(d.state, d.box, d.world);
  for (int k = 0; k < 10; ++k) probe.step();
  std::vector<double> make_s, complete_s;
  granular::TrajectoryFrame frame;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    frame = granular::capture_frame(probe, false);
    make_s.push_back(since(t0));
    t0 = Clock::now();
    granular::complete_frame(frame);
    complete_s.push_back(since(t0));
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::fprintf(out, "format,grains,contacts,frame_bytes,bytes_per_grain,capture_ms,contacts_ms,format_ms,write_ms,every,steps,"
                    "repeats,seconds_plain,seconds_writing,slowdown\n");
  struct Format {
    const char* name;
    void (*append)(std::string&, const granular::TrajectoryFrame&);
  };
  const Format formats[] = {{"extxyz", granular::append_extxyz},
                            {"vtk", granular::append_vtp},
                            {"dump_local", granular::append_dump_local}};
  struct PerFrame {
    double bytes = 0, format_ms = 0, write_ms = 0;
  };
  std::vector<PerFrame> per(3);
  for (int f = 0; f < 3; ++f) {
    std::vector<double> fmt_s, write_s;
    std::string text;
    for (int r = 0; r < repeats; ++r) {
      text.clear();
      auto t0 = Clock::now();
      formats[f].append(text, frame);
      fmt_s.push_back(since(t0));
      t0 = Clock::now();
      granular::write_file_atomically(dir + "/one." + formats[f].name, text, "bench");
      write_s.push_back(since(t0));
    }
    per[f] = {static_cast<double>(text.size()), 1e3 * granular::bench::median(fmt_s),
              1e3 * granular::bench::median(write_s)};
  }

  // ---- a run with and without frames every K steps, interleaved ----
  std::vector<std::vector<double>> plain(2), writing(2);
  for (int r = 0; r < repeats; ++r) {
    for (int f = 0; f < 2; ++f) {
      {
        granular::World w(d.state, d.box, d.world);
        const auto t0 = Clock::now();
        for (long long k = 0; k < steps; ++k) w.step();
        plain[f].push_back(since(t0));
      }
      {
        const std::string traj = fmt::format("{}/run_{}_{}", dir, formats[f].name, r);
        fs::remove_all(traj);
        granular::World w(d.state, d.box, d.world);
        const auto t0 = Clock::now();
        granular::TrajectoryWriter writer(traj, f == 0 ? granular::TrajectoryFormat::ExtXyz
                                                        : granular::TrajectoryFormat::Vtk);
        for (long long k = 0; k < steps; ++k) {
          w.step();
          if (w.steps() % every == 0) writer.write_frame(granular::capture_frame(w, false), false);
        }
        writer.finish();
        writing[f].push_back(since(t0));
        fs::remove_all(traj);
      }
    }
  }
  for (int f = 0; f < 3; ++f) {
    const bool run = f < 2;
    const double sp = run ? granular::bench::median(plain[f]) : 0, sw = run ? granular::bench::median(writing[f]) : 0;
    fmt::print("{:10}  N = {}  {:.0f} bytes/grain/frame ({} contacts)  copy {:.1f} ms  contacts {:.1f} ms  format "
               "{:.1f} ms  write {:.1f} ms",
               formats[f].name, n, per[f].bytes / n, frame.contacts.size(), 1e3 * granular::bench::median(make_s),
               1e3 * granular::bench::median(complete_s), per[f].format_ms, per[f].write_ms);
    if (run) fmt::print("  |  {} steps: {:.3f} s plain, {:.3f} s with a frame every {} (x{:.3f})", steps, sp, sw, every,
                        sw / sp);
    fmt::print("\n");
    std::fprintf(out, "%s,%d,%zu,%.0f,%.1f,%.3f,%.3f,%.3f,%.3f,%lld,%lld,%d,%s,%s,%s\n", formats[f].name, n,
                 frame.contacts.size(), per[f].bytes, per[f].bytes / n, 1e3 * granular::bench::median(make_s),
                 1e3 * granular::bench::median(complete_s), per[f].format_ms, per[f].write_ms, every, steps, repeats, run ? fmt::format("{:.4f}", sp).c_str() : "",
                 run ? fmt::format("{:.4f}", sw).c_str() : "", run ? fmt::format("{:.4f}", sw / sp).c_str() : "");
  }
  std::fclose(out);
  fs::remove_all(dir);
  return 0;
}
