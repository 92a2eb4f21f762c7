// Shared helpers of the benchmark executables: machine description, medians, CSV.
#pragma once

#include <algorithm>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "granular/build_info.hpp"
#include "granular/experiment.hpp"
#include "granular/jamming.hpp"
#include "vector_path.hpp"

namespace granular::bench {

using granular::cpu_model;

// The model, the threads and the widest vector unit (two machines sold under one
// model name can differ there: the same "AMD EPYC" with and without AVX-512).
inline std::string machine() {
  const VectorPath widest = best_vector_path();
  const char* vectors = widest == VectorPath::Avx512 ? "AVX-512" : widest == VectorPath::Avx2 ? "AVX2" : "SSE2";
  return cpu_model() + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, widest vectors " +
         vectors;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// `granular jam SCENE` as jam_command.cpp runs it: the packing at rest at
// nu_start, then the finder over the scene's window in its steps, to dnu = 1e-4.
struct JamRun {
  long long steps = 0;  // the sweep's to nu_start and the finder's
  double nu_j = 0.0;
};
inline JamRun jam_as_the_command_does(const Settings& s, JamOptions opt = {}) {
  opt.tolerance = 1e-4;
  opt.nu_low = s.protocol.nu_start;
  opt.nu_high = s.protocol.nu_end;
  opt.step = s.protocol.step;
  Settings start = s;
  start.protocol.nu_end = start.protocol.nu_start;
  Experiment e(start);
  while (!e.done()) e.advance(1 << 16);
  JammingFinder f(s, e.stability(), e.world(), opt);
  while (!f.advance(1 << 16)) {
  }
  return {e.world().steps() + f.steps(), f.nu_j()};
}

}  // namespace granular::bench
