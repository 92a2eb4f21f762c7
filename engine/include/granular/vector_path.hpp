// Which vector units the step's per-grain loops use (README, "Vector paths").
//
// Design note. The build targets baseline x86-64 (SSE2, two doubles a vector), so
// that one binary runs on any x86-64 machine. The first half step (world.cpp), a
// fifth of a FIRE step, is also compiled for AVX2 and AVX-512 and chosen at run
// time from what the processor reports. It is loads, stores, + - * and selects
// per grain and one max, which round the same at any width, so every path gives
// the same bits (tests/engine/test_vector_path.cpp runs each path and compares).
//   The force pass stays scalar on every path: a full neighbour list in blocks of
//   eight grains with gathers, bit-identical to the half list, measured slower on
//   this project's AMD EPYC (9.3 ns per grain-step with AVX-512 and 11.1 with
//   AVX2, against 6.7 for the scalar half list, on `granular bench teaching`):
//   it computes every pair twice, and gathers and 512-bit square roots are slow
//   there.
//
// GRANULAR_VECTOR_PATH=baseline|avx2|avx512 forces one (tests and benchmarks use
// set_vector_path). A path the processor lacks, or an unknown name, falls back to
// the best it has, and vector_path_warning() says so.
#pragma once

#include <string>
#include <vector>

// The x86-64 paths exist where GCC or Clang can compile a function for them.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define GRANULAR_X86_VECTOR_PATHS 1
#else
#define GRANULAR_X86_VECTOR_PATHS 0
#endif

namespace granular {

enum class VectorPath { Baseline = 0, Avx2 = 1, Avx512 = 2 };

const char* vector_path_name(VectorPath p);
bool vector_path_supported(VectorPath p);   // by this processor (Baseline: always)
VectorPath best_vector_path();              // the widest supported
std::vector<VectorPath> supported_vector_paths();

// The path in use: GRANULAR_VECTOR_PATH if set and supported, else the best.
VectorPath active_vector_path();
// Forces one for the whole process; false (and nothing changes) when the
// processor lacks it.
bool set_vector_path(VectorPath p);
// "" or why GRANULAR_VECTOR_PATH was not followed, naming the value and the fix.
std::string vector_path_warning();

}  // namespace granular
