// What a report says it was made with: the commit the program was built from
// and the machine it runs on.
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

}  // namespace granular
