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

// What every program means by SCENE: a scene file when one exists at that path,
// else a preset's name. Throws Error(Input) for a path that does not exist ("no
// such file", when it looks like a path: it has a '/' or ends in .toml) or a name
// that is neither, listing the presets; Error(Scene) for a scene that does not
// validate.
Settings load_scene_or_preset(const std::string& scene, const std::vector<std::string>& overrides = {});

}  // namespace granular
