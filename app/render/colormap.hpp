// Perceptual colour maps (assets/colormaps/*.csv, 256 entries of r,g,b in [0, 1],
// from matplotlib), compiled into the binary.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace granular::render {

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb8&) const = default;
};

class Colormap {
 public:
  static constexpr int kEntries = 256;
  Colormap(std::string name, std::vector<std::array<float, 3>> entries);

  const std::string& name() const { return name_; }
  // The entry for t in [0, 1] (clamped): index round(t * 255), as the shaders do.
  static int index(double t);
  Rgb8 at(double t) const { return rgb8_[index(t)]; }
  const std::vector<Rgb8>& entries() const { return rgb8_; }

 private:
  std::string name_;
  std::vector<Rgb8> rgb8_;
};

// "cividis", "magma", "viridis" (sorted).
std::vector<std::string> colormap_names();
// Throws std::invalid_argument naming the maps there are.
const Colormap& colormap(std::string_view name);

// Parses "r,g,b" lines (an optional header line, '#' comments) into entries;
// throws std::invalid_argument. Used for the embedded files and by the tests.
std::vector<std::array<float, 3>> parse_colormap_csv(std::string_view text, std::string_view name);

}  // namespace granular::render
