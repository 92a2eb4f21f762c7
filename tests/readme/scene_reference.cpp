// Prints the scene keys' reference table (docs/scene_reference.md) from the
// settings' specs: tests/readme/update_readme.py writes it into the docs and
// check_scene_reference.py tests that the docs hold what it prints.
#include <iostream>

#include "granular/scene_file.hpp"

int main() {
  std::cout << granular::scene_reference_markdown();
  return 0;
}
