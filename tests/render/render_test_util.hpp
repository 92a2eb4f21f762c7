// Helpers of the render tests: one headless context per test program, hand-made
// snapshots, pixel lookups and reference-image comparison.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "granular/snapshot.hpp"
#include "render/headless.hpp"
#include "render/png_io.hpp"

namespace granular::render::testing {

inline std::filesystem::path output_dir() {
  std::filesystem::path p = GRANULAR_RENDER_TEST_OUTPUT;
  std::filesystem::create_directories(p);
  return p;
}

// The colour map's entry as the CSV in assets/colormaps says, read here on its
// own (not through the renderer's parser), as 0-255.
inline std::array<int, 3> csv_colour(const std::string& map, int index) {
  std::ifstream f(std::string(GRANULAR_SOURCE_DIR) + "/assets/colormaps/" + map + ".csv");
  std::string line;
  std::getline(f, line);  // header r,g,b
  for (int i = 0; i <= index; ++i) std::getline(f, line);
  std::array<double, 3> v{};
  char comma;
  std::istringstream(line) >> v[0] >> comma >> v[1] >> comma >> v[2];
  return {static_cast<int>(v[0] * 255 + 0.5), static_cast<int>(v[1] * 255 + 0.5), static_cast<int>(v[2] * 255 + 0.5)};
}

inline std::array<int, 3> at(const Image& img, double px, double py_from_bottom) {
  const int x = static_cast<int>(px), y = img.height - 1 - static_cast<int>(py_from_bottom);
  const std::uint8_t* p = img.pixel(x, y);
  return {p[0], p[1], p[2]};
}
inline std::array<int, 3> rgb(Rgb8 c) { return {c.r, c.g, c.b}; }

// |a - b| <= tol in each channel.
inline ::testing::AssertionResult close(const std::array<int, 3>& got, const std::array<int, 3>& want, int tol) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(got[c] - want[c]) > tol)
      return ::testing::AssertionFailure() << "got (" << got[0] << ", " << got[1] << ", " << got[2] << "), want ("
                                           << want[0] << ", " << want[1] << ", " << want[2] << ") within " << tol;
  return ::testing::AssertionSuccess();
}

}  // namespace granular::render::testing
