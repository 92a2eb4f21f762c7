// What a report says it was made with: the commit the program was built from,
// the machine it runs on and the vector path its step takes there.
#pragma once

#include <string>

namespace granular {

// The source tree's commit at build time (12 hex digits, "-dirty" when tracked
// files had changes, "unknown" when built outside a git checkout).
const char* build_commit();

// "AMD EPYC 7B13" from /proc/cpuinfo ("unknown CPU" where there is none).
std::string cpu_model();
// "AMD EPYC 7B13, 2 cores, Linux 6.1.0-18-amd64 x86_64".
std::string machine_description();

// The vector path the step runs on here, "baseline", "avx2" or "avx512"
// (README, "Vector paths"; vector_path.hpp, private to the core, chooses it).
const char* vector_path_in_use();
// "" or why GRANULAR_VECTOR_PATH was not followed, naming the value and the fix.
std::string vector_path_warning();

}  // namespace granular
