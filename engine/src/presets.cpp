#include "granular/presets.hpp"

#include "granular/embedded.hpp"
#include "granular/error.hpp"
#include "granular/scene_file.hpp"

namespace granular {

extern const EmbeddedFile kPresetScenes[];
extern const std::size_t kPresetScenes_count;

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < kPresetScenes_count; ++i) names.emplace_back(kPresetScenes[i].name);
  return names;
}

std::string_view preset_toml(std::string_view name) {
  for (std::size_t i = 0; i < kPresetScenes_count; ++i)
    if (kPresetScenes[i].name == name) return kPresetScenes[i].text;
  std::string known;
  for (const auto& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error(ErrorKind::Scene, "unknown preset '" + std::string(name) + "': the presets are " + known + ".");
}

Settings load_preset(std::string_view name, const std::vector<std::string>& overrides) {
  return parse_scene(preset_toml(name), "preset " + std::string(name), overrides);
}

}  // namespace granular
