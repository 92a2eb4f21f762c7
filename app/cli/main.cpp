// Temporary driver while the full command line is written.
#include <cstdio>
#include <iostream>

#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/results_csv.hpp"
#include "granular/scene_file.hpp"

int main(int argc, char** argv) {
  try {
    granular::Settings s = granular::load_scene(argv[1]);
    granular::Experiment e(s);
    for (auto& w : e.warnings()) std::cerr << "warning: " << w << "\n";
    std::cout << granular::results_header() << "\n";
    while (!e.done())
      for (auto& m : e.advance(100000)) std::cout << granular::results_row(m) << std::endl;
  } catch (const granular::Error& err) {
    std::cerr << "error: " << err.what() << "\n";
    return err.exit_code();
  }
  (void)argc;
}
