#include "render/colormap.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "granular/embedded.hpp"

namespace granular {
extern const EmbeddedFile kRenderColormaps[];
extern const std::size_t kRenderColormaps_count;
}  // namespace granular

namespace granular::render {

Colormap::Colormap(std::string name, std::vector<std::array<float, 3>> entries) : name_(std::move(name)) {
  if (entries.size() != kEntries)
    throw std::invalid_argument("colour map " + name_ + " has " + std::to_string(entries.size()) +
                                " entries, not " + std::to_string(kEntries));
  auto to8 = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  for (const auto& e : entries) rgb8_.push_back({to8(e[0]), to8(e[1]), to8(e[2])});
}

int Colormap::index(double t) {
  if (!(t > 0.0)) return 0;  // also NaN
  if (t >= 1.0) return kEntries - 1;
  return static_cast<int>(t * (kEntries - 1) + 0.5);
}

std::vector<std::array<float, 3>> parse_colormap_csv(std::string_view text, std::string_view name) {
  std::vector<std::array<float, 3>> out;
  int line_no = 0;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++line_no;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    if (line.empty() || line.front() == '#' || (out.empty() && line.front() == 'r')) continue;
    std::array<float, 3> rgb{};
    const char* p = line.data();
    const char* end = line.data() + line.size();
    for (int c = 0; c < 3; ++c) {
      auto res = std::from_chars(p, end, rgb[c]);
      if (res.ec != std::errc() || (c < 2 && (res.ptr == end || *res.ptr != ',')) || (c == 2 && res.ptr != end))
        throw std::invalid_argument("colour map " + std::string(name) + ", line " + std::to_string(line_no) +
                                    ": expected r,g,b numbers in [0, 1]");
      p = res.ptr + 1;
    }
    out.push_back(rgb);
  }
  return out;
}

namespace {

const std::map<std::string, Colormap, std::less<>>& all_maps() {
  static const std::map<std::string, Colormap, std::less<>> maps = [] {
    std::map<std::string, Colormap, std::less<>> m;
    for (std::size_t i = 0; i < kRenderColormaps_count; ++i) {
      const EmbeddedFile& f = kRenderColormaps[i];
      m.emplace(std::string(f.name), Colormap(std::string(f.name), parse_colormap_csv(f.text, f.name)));
    }
    return m;
  }();
  return maps;
}

}  // namespace

std::vector<std::string> colormap_names() {
  std::vector<std::string> names;
  for (const auto& [name, map] : all_maps()) names.push_back(name);
  return names;
}

const Colormap& colormap(std::string_view name) {
  const auto& maps = all_maps();
  if (auto it = maps.find(name); it != maps.end()) return it->second;
  std::string known;
  for (const auto& [n, map] : maps) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown colour map '" + std::string(name) + "'; choose one of " + known);
}

}  // namespace granular::render
