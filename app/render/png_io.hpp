// PNG files through libpng's simplified API: 8-bit RGB pictures.
#pragma once

#include <string>

#include "render/offscreen.hpp"

namespace granular::render {

// Throws granular::Error(Output) naming the path and the reason.
void write_png(const std::string& path, const Image& image);
// Reads any PNG as 8-bit RGB; throws granular::Error(Input).
Image read_png(const std::string& path);

}  // namespace granular::render
