// libFuzzer target: a configuration CSV (grains.initial_configuration).
#include <sstream>
#include <string>

#include "fuzz_common.hpp"
#include "granular/configuration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  granular::fuzz::expect_result_or_error([&] { granular::parse_configuration(in, "fuzz.csv"); });
  return 0;
}
