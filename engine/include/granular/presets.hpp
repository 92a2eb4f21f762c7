// The named scenes of assets/scenes/, compiled into the binary: one definition
// shared by the app's menu, the tests and the benchmarks.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "granular/settings.hpp"

namespace granular {

std::vector<std::string> preset_names();
// The TOML text of a preset; throws Error(Scene) naming the presets for an unknown name.
std::string_view preset_toml(std::string_view name);
Settings load_preset(std::string_view name, const std::vector<std::string>& overrides = {});

}  // namespace granular
