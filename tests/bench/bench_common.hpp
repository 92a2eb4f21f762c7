// Shared helpers of the benchmark executables: machine description, medians, CSV.
#pragma once

#include <algorithm>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "granular/build_info.hpp"
#include "granular/vector_path.hpp"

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

}  // namespace granular::bench
