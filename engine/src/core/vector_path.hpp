// Which vector units the step's per-grain loops use (README, "Vector paths").
//
// Design note. The build targets baseline x86-64 (SSE2, two doubles a vector), so
// that one binary runs on any x86-64 machine. The first half step (world.cpp), a
// fifth of a FIRE step, is also compiled for AVX2 and AVX-512 and chosen at run
// time from what the processor reports. It is loads, stores, + - * and selects
// per grain and one max, which round the same at any width, so every path gives
// the same bits (tests/engine/test_vector_path.cpp runs each path and compares).
//   The force pass on the AVX2 and AVX-512 paths (forces_four_lanes.cpp) tests a
// block of grains' partners four at a time, computes the touching pairs' forces
// four at a time, and adds them in list order; its lanes do the scalar kernel's operations, so its forces
// and sums are the baseline's bits. The AVX-512 path runs the same four lanes:
// the one AVX-512 machine this project measured on (an AMD EPYC) was slow at
// 512-bit square roots and gathers (a full neighbour list in blocks of eight
// grains with gathers was 1.4x slower there than the scalar half list), and the
// AVX2-only machine this kernel was written on cannot time an eight-lane one.
// Partners' values are loaded one by one into the lanes: vgatherdpd was slower.
// `bench_force_paths` times the paths interleaved in one process.
//
// GRANULAR_VECTOR_PATH=baseline|avx2|avx512 forces one (tests and benchmarks use
// set_vector_path). A path the processor lacks, or an unknown name, falls back to
// the best it has, and vector_path_warning() says so.
#pragma once

#include <string>
#include <vector>

#include "granular/build_info.hpp"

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
// The programs' two questions, vector_path_in_use() and vector_path_warning(),
// are in build_info.hpp.

}  // namespace granular
