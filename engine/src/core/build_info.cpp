#include "granular/build_info.hpp"

#include <sys/utsname.h>

#include <fstream>
#include <thread>

namespace granular {

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

std::string machine_description() {
  std::string s = cpu_model() + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
  if (utsname u{}; uname(&u) == 0) s += std::string(", ") + u.sysname + " " + u.release + " " + u.machine;
  return s;
}

}  // namespace granular
