// libFuzzer target: an extended XYZ frame (granular moduli --configuration).
#include <string>
#include <string_view>

#include "fuzz_common.hpp"
#include "granular/extxyz_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  granular::fuzz::expect_result_or_error([&] { granular::parse_extxyz_frame(text, "fuzz.xyz"); });
  return 0;
}
