// libFuzzer target: a scene file with --set overrides (parse_scene, which also
// validates). The input is the TOML text, then optionally a NUL byte and one
// override a line ("key=value"), at most 16.
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_common.hpp"
#include "granular/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string_view text = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string_view::npos) {
    std::string_view rest = input.substr(nul + 1);
    while (!rest.empty() && overrides.size() < 16) {  // a command line's worth of --set
      const std::size_t eol = rest.find('\n');
      overrides.emplace_back(rest.substr(0, eol));
      rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
    }
  }
  granular::fuzz::expect_result_or_error([&] { granular::parse_scene(text, "fuzz.toml", overrides); });
  return 0;
}
