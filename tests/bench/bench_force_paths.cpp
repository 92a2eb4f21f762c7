// The force pass on each vector path (vector_path.hpp), finely interleaved in one
// process: on this project's shared 2-core machines the speed of a core drifts by
// a factor of two within seconds, so paths timed in separate runs minutes apart
// are not compared on the same machine.
//
//   bench_force_paths [--csv PATH] [--blocks B] [--steps-per-block S]
//
// For each scene (the teaching and periodic presets from their placements, dense
// packings of 10^4 and 10^5 grains with small random velocities) it builds one
// World per supported path from the same state and advances them in turn, S
// steps at a time, B times: the worlds stay bit-identical (checked at the end;
// exit 1 if not), so every block does the same work on every path. Per block it
// records each path's force-phase and whole-step seconds; the CSV has one row per
// scene, path and block, and the table gives the medians and the median of the
// per-block ratios to the baseline.
//   A second table, on the best path, runs the two kernels of that path and the
// World's own choice between them (force_kernel_choice.hpp) on a dense packing
// at rest (as FIRE leaves it: the same contacts every step) and moving, the same
// way: one World each, block by block in turn.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "granular/presets.hpp"
#include "granular/scene_builder.hpp"
#include "granular/world.hpp"
#include "bench_common.hpp"
#include "dense_packing.hpp"
#include "forces.hpp"
#include "neighbour_list.hpp"
#include "vector_path.hpp"

namespace {

struct Scene {
  std::string name;
  granular::State state;
  granular::Box box;
  granular::WorldSettings world;
};

Scene preset(const char* name) {
  granular::InitialScene s = granular::build_scene(granular::load_preset(name));
  s.world.threads = 1;
  return {name, s.state, s.box, s.world};
}

Scene dense(int n) {
  granular::DensePacking d = granular::dense_packing(n);
  std::mt19937_64 gen(42);
  std::normal_distribution<double> kick(0.0, 0.014);
  for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = kick(gen), d.state.vy[i] = kick(gen);
  d.world.threads = 1;
  return {"dense " + std::to_string(d.state.n_free), d.state, d.box, d.world};
}

bool same_bits(const granular::State& a, const granular::State& b) {
  return (a.x == b.x).all() && (a.y == b.y).all() && (a.vx == b.vx).all() && (a.vy == b.vy).all() &&
         (a.fx == b.fx).all() && (a.fy == b.fy).all();
}

}  // namespace

#include <xmmintrin.h>
int main(int argc, char** argv) {
  if (getenv("FTZ")) _mm_setcsr(_mm_getcsr() | 0x8040);
  std::string csv = "bench_force_paths.csv";
  int blocks = 41, per_block = 200;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--blocks") && i + 1 < argc) blocks = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--steps-per-block") && i + 1 < argc) per_block = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_force_paths [--csv PATH] [--blocks B] [--steps-per-block S]\n");
      return 1;
    }
  }
  if (blocks < 1 || per_block < 1) {
    std::fprintf(stderr, "bench_force_paths: --blocks and --steps-per-block must be at least 1\n");
    return 1;
  }
  std::FILE* out = std::fopen(csv.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "bench_force_paths: cannot write %s\n", csv.c_str());
    return 4;
  }
  const std::vector<granular::VectorPath> paths = granular::supported_vector_paths();
  const granular::VectorPath saved = granular::active_vector_path();
  std::printf("machine: %s\n", granular::bench::machine().c_str());
  std::printf("| scene | grains | listed pairs per grain | touching | path | force pass, ns per grain-step | ratio | "
              "whole step, ns per grain-step | ratio |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  std::fprintf(out, "scene,grains,path,block,steps,force_seconds,step_seconds\n");
  bool identical = true;
  std::vector<Scene> scenes;
  scenes.push_back(preset("teaching"));
  scenes.push_back(preset("periodic"));
  scenes.push_back(dense(10000));
  scenes.push_back(dense(100000));
  for (const Scene& sc : scenes) {
    const int n = sc.state.n_free;
    // Fewer steps per block for big scenes: about the same work per block.
    const int steps = std::max(5, static_cast<int>(static_cast<long long>(per_block) * 2000 / std::max(n, 2000)));
    std::vector<granular::World> worlds;
    for (std::size_t p = 0; p < paths.size(); ++p) worlds.emplace_back(sc.state, sc.box, sc.world);
    std::vector<std::vector<double>> force(paths.size()), step(paths.size());
    for (int b = 0; b < blocks; ++b) {
      for (std::size_t p = 0; p < paths.size(); ++p) {
        granular::set_vector_path(paths[p]);
        granular::World& w = worlds[p];
        w.reset_profile();
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < steps; ++k) w.step();
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        force[p].push_back(w.profile().forces);
        step[p].push_back(s);
        std::fprintf(out, "%s,%d,%s,%d,%d,%.6g,%.6g\n", sc.name.c_str(), n, granular::vector_path_name(paths[p]), b,
                     steps, w.profile().forces, s);
      }
    }
    for (std::size_t p = 1; p < paths.size(); ++p) identical = identical && same_bits(worlds[0].state(), worlds[p].state());
    const double per = 1e9 / (static_cast<double>(n) * steps);
    const double listed = static_cast<double>(worlds[0].neighbours().pair_count()) / n;
    const double touching = static_cast<double>(worlds[0].contacts().size()) / n;
    for (std::size_t p = 0; p < paths.size(); ++p) {
      std::vector<double> rf, rs;
      for (int b = 0; b < blocks; ++b) rf.push_back(force[p][b] / force[0][b]), rs.push_back(step[p][b] / step[0][b]);
      std::printf("| %s | %d | %.2f | %.2f | %s | %.2f | %.2f | %.2f | %.2f |\n", sc.name.c_str(), n, listed, touching,
                  granular::vector_path_name(paths[p]), per * granular::bench::median(force[p]),
                  granular::bench::median(rf), per * granular::bench::median(step[p]), granular::bench::median(rs));
    }
    std::fflush(stdout);
  }
  // The kernels on the best path, and the World's choice between them.
  granular::set_vector_path(paths.back());
  std::printf("\n| packing | grains | kernel (%s path) | force pass, ns per grain-step | ratio to scalar |\n",
              granular::vector_path_name(paths.back()));
  std::printf("|---|---|---|---|---|\n");
  struct Kernel {
    const char* name;
    bool forced;
    granular::ForceKernelKind kind;
  };
  const Kernel kernels[] = {{"scalar", true, granular::ForceKernelKind::Scalar},
                            {"four-lane", true, granular::ForceKernelKind::FourLane},
                            {"the World's choice", false, granular::ForceKernelKind::FourLane}};
  granular::DensePacking rest = granular::dense_packing(10000);
  rest.world.threads = 1;
  std::vector<Scene> packings;
  packings.push_back({"at rest", rest.state, rest.box, rest.world});
  packings.push_back(dense(10000));
  packings.back().name = "moving";
  for (const Scene& sc : packings) {
    const int n = sc.state.n_free;
    const int steps = std::max(5, per_block * 2000 / n);
    std::vector<granular::World> worlds;
    std::vector<std::vector<double>> force(3);
    for (const Kernel& k : kernels) {
      worlds.emplace_back(sc.state, sc.box, sc.world);
      if (k.forced) worlds.back().force_kernel_choice().force(k.kind);
    }
    for (int b = 0; b < blocks; ++b) {
      for (std::size_t k = 0; k < worlds.size(); ++k) {
        worlds[k].reset_profile();
        for (int q = 0; q < steps; ++q) worlds[k].step();
        force[k].push_back(worlds[k].profile().forces);
        std::fprintf(out, "%s,%d,%s,%d,%d,%.6g,\n", sc.name.c_str(), n, kernels[k].name, b, steps,
                     worlds[k].profile().forces);
      }
    }
    for (std::size_t k = 1; k < worlds.size(); ++k) identical = identical && same_bits(worlds[0].state(), worlds[k].state());
    const double per = 1e9 / (static_cast<double>(n) * steps);
    for (std::size_t k = 0; k < worlds.size(); ++k) {
      std::vector<double> ratio;
      for (int b = 0; b < blocks; ++b) ratio.push_back(force[k][b] / force[0][b]);
      std::printf("| %s | %d | %s | %.2f | %.2f |\n", sc.name.c_str(), n, kernels[k].name,
                  per * granular::bench::median(force[k]), granular::bench::median(ratio));
    }
    std::fflush(stdout);
  }
  granular::set_vector_path(saved);
  std::fclose(out);
  if (!identical) {
    std::fprintf(stderr, "bench_force_paths: the paths' states differ: a vector path changed the physics\n");
    return 1;
  }
  std::printf("\nevery path's and kernel's grains bit-identical to the baseline's at the end\n");
  return 0;
}
