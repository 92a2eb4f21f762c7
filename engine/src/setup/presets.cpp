#include "granular/presets.hpp"

#include <algorithm>
#include <filesystem>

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

Settings load_scene_or_preset(const std::string& scene, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::exists(scene, ec)) return load_scene(scene, overrides);
  const std::vector<std::string> names = preset_names();
  if (std::find(names.begin(), names.end(), scene) != names.end()) return load_preset(scene, overrides);
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  const bool path_like = scene.find('/') != std::string::npos ||
                         (scene.size() > 5 && scene.compare(scene.size() - 5, 5, ".toml") == 0);
  if (path_like)
    throw Error(ErrorKind::Input, "no such file: '" + scene + "' (check the path; or give a preset: " + known + ")");
  throw Error(ErrorKind::Input, "scene '" + scene + "' is neither a file nor a preset: give the path of a scene "
                                    ".toml file, or one of the presets: " + known + ".");
}

}  // namespace granular
