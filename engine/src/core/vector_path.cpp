#include "vector_path.hpp"

#include <atomic>
#include <cstdlib>
#include <mutex>

namespace granular {
namespace {

bool cpu_has(VectorPath p) {
#if GRANULAR_X86_VECTOR_PATHS
  switch (p) {
    case VectorPath::Baseline: return true;
    case VectorPath::Avx2: return __builtin_cpu_supports("avx2");
    case VectorPath::Avx512: return __builtin_cpu_supports("avx512f");
  }
  return false;
#else
  return p == VectorPath::Baseline;
#endif
}

struct Choice {
  std::atomic<int> path{-1};
  std::string warning;
  std::once_flag once;
};

Choice& choice() {
  static Choice c;
  std::call_once(c.once, [] {
    VectorPath p = best_vector_path();
    if (const char* env = std::getenv("GRANULAR_VECTOR_PATH"); env && *env) {
      const std::string v = env;
      bool known = false;
      for (VectorPath q : {VectorPath::Baseline, VectorPath::Avx2, VectorPath::Avx512}) {
        if (v != vector_path_name(q)) continue;
        known = true;
        if (cpu_has(q)) {
          p = q;
        } else {
          c.warning = "GRANULAR_VECTOR_PATH=" + v + ": this processor has no " + v + "; using " +
                      vector_path_name(p) + " (unset it, or choose baseline)";
        }
      }
      if (!known)
        c.warning = "GRANULAR_VECTOR_PATH=" + v + " is not a vector path; using " + vector_path_name(p) +
                    " (choose baseline, avx2 or avx512)";
    }
    c.path.store(static_cast<int>(p));
  });
  return c;
}

}  // namespace

const char* vector_path_name(VectorPath p) {
  switch (p) {
    case VectorPath::Baseline: return "baseline";
    case VectorPath::Avx2: return "avx2";
    case VectorPath::Avx512: return "avx512";
  }
  return "baseline";
}

bool vector_path_supported(VectorPath p) { return cpu_has(p); }

VectorPath best_vector_path() {
  if (cpu_has(VectorPath::Avx512)) return VectorPath::Avx512;
  if (cpu_has(VectorPath::Avx2)) return VectorPath::Avx2;
  return VectorPath::Baseline;
}

std::vector<VectorPath> supported_vector_paths() {
  std::vector<VectorPath> out;
  for (VectorPath p : {VectorPath::Baseline, VectorPath::Avx2, VectorPath::Avx512})
    if (cpu_has(p)) out.push_back(p);
  return out;
}

VectorPath active_vector_path() { return static_cast<VectorPath>(choice().path.load(std::memory_order_relaxed)); }

bool set_vector_path(VectorPath p) {
  Choice& c = choice();
  if (!cpu_has(p)) return false;
  c.path.store(static_cast<int>(p), std::memory_order_relaxed);
  return true;
}

std::string vector_path_warning() { return choice().warning; }

const char* vector_path_in_use() { return vector_path_name(active_vector_path()); }

}  // namespace granular
