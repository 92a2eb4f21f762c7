// bench_render: milliseconds per 1920x1080 frame on this machine's OSMesa
// (llvmpipe) for 10^3, 10^4 and 10^5 grains of dense random packings (not
// relaxed; tests/render/synthetic_packing.hpp). Median of repeated frames: the
// draw alone (glFinish) and the draw with the read-back a PNG needs; and the draw
// with every grain and contact an instance (RenderOptions::dense_layer off), the
// baseline the dense layer is measured against where it applies.
//   bench_render [--csv PATH] [--frames N] [--size WxH] [--grains N[,N...]]
// Not a test: ctest does not run it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "granular/build_info.hpp"
#include "render/headless.hpp"
#include "synthetic_packing.hpp"

namespace {

using granular::cpu_model;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv;
  int frames = 0, width = 1920, height = 1080;
  std::vector<int> grains = {1000, 10000, 100000};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--csv") {
      csv = value();
    } else if (a == "--frames") {
      frames = std::atoi(value().c_str());
    } else if (a == "--size") {
      if (std::sscanf(value().c_str(), "%dx%d", &width, &height) != 2) return 2;
    } else if (a == "--grains") {
      grains.clear();
      std::string list = value();
      for (std::size_t p = 0; p < list.size();) {
        const std::size_t q = std::min(list.find(',', p), list.size());
        grains.push_back(std::atoi(list.substr(p, q - p).c_str()));
        p = q + 1;
      }
    } else {
      std::fprintf(stderr, "usage: bench_render [--csv PATH] [--frames N] [--size WxH] [--grains N,N,...]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }

  try {
    granular::render::Headless h(width, height);
    const char* lp = std::getenv("LP_NUM_THREADS");
    std::printf("machine: %ld CPUs online (nproc), %s\n", sysconf(_SC_NPROCESSORS_ONLN), cpu_model().c_str());
    std::printf("OpenGL: %s, %s%s%s\n", h.gl().version.c_str(), h.gl().renderer.c_str(),
                lp ? ", LP_NUM_THREADS=" : "", lp ? lp : "");
    std::printf("frame: %dx%d, viridis, auto force scale, text line and colour bar\n\n", width, height);
    std::printf("%9s %9s %9s %7s %12s %14s %10s %8s %14s\n", "grains", "contacts", "instances", "frames", "median_ms",
                "with_read_ms", "min_ms", "dense", "instanced_ms");
    std::FILE* out = nullptr;
    if (!csv.empty()) {
      out = std::fopen(csv.c_str(), "w");
      if (!out) {
        std::fprintf(stderr, "cannot write %s\n", csv.c_str());
        return 4;
      }
      std::fprintf(out, "# %ld CPUs, %s, %s, %s, %dx%d\n", sysconf(_SC_NPROCESSORS_ONLN), cpu_model().c_str(),
                   h.gl().version.c_str(), h.gl().renderer.c_str(), width, height);
      std::fprintf(out, "grains,contacts,disk_instances,segment_instances,frames,median_ms,median_ms_with_readback,min_ms,"
                        "dense_disks,median_ms_all_instanced\n");
    }
    using granular::render::FrameStats;
    using granular::render::RenderOptions;
    RenderOptions options;
    options.title = "bench";
    for (int n : grains) {
      const granular::Snapshot s = granular::render::testing::synthetic_packing(n, false, 42);
      const int reps = frames > 0 ? frames : n >= 100000 ? 7 : n >= 10000 ? 15 : 31;
      h.draw(s, options);  // warm up: shaders, buffers, the font atlas
      h.draw(s, options);
      std::vector<double> draw_ms, read_ms;
      for (int r = 0; r < reps; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        h.draw(s, options);
        auto t1 = std::chrono::steady_clock::now();
        draw_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      }
      for (int r = 0; r < std::max(3, reps / 3); ++r) {
        auto t0 = std::chrono::steady_clock::now();
        (void)h.render(s, options);
        auto t1 = std::chrono::steady_clock::now();
        read_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      }
      const FrameStats st = h.renderer().last_frame();
      RenderOptions instanced = options;
      instanced.dense_layer = false;
      h.draw(s, instanced);
      std::vector<double> instanced_ms;
      for (int r = 0; r < reps; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        h.draw(s, instanced);
        auto t1 = std::chrono::steady_clock::now();
        instanced_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      }
      const double med = median(draw_ms), med_read = median(read_ms), med_instanced = median(instanced_ms);
      const double mn = *std::min_element(draw_ms.begin(), draw_ms.end());
      std::printf("%9d %9zu %9zu %7d %12.1f %14.1f %10.1f %8s %14.1f\n", s.n_free, s.contacts.size(),
                  st.disks + st.contacts, reps, med, med_read, mn, st.dense_disks > 0 ? "yes" : "no", med_instanced);
      std::fflush(stdout);
      if (out)
        std::fprintf(out, "%d,%zu,%zu,%zu,%d,%.3f,%.3f,%.3f,%zu,%.3f\n", s.n_free, s.contacts.size(), st.disks,
                     st.contacts, reps, med, med_read, mn, st.dense_disks, med_instanced);
    }
    if (out) std::fclose(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 7;
  }
  return 0;
}
