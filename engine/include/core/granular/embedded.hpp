// Text files compiled into the binary (engine/cmake/embed_text.cmake).
#pragma once

#include <cstddef>
#include <string_view>

namespace granular {

struct EmbeddedFile {
  std::string_view name;  // file name without folder and extension
  std::string_view text;
};

}  // namespace granular
