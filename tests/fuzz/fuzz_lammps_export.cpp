// libFuzzer target: the LAMMPS writer's user text (lammps_export.hpp). The input
// is a scene name, then optionally a NUL byte and a command line; both go into
// the export of one fixed small state, whose input script must hold exactly the
// commands of a plain name's export as LAMMPS reads them (lammps_script_model.hpp)
// and whose data file must keep its title on one line (issue 31, item 1).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "../lammps/lammps_script_model.hpp"
#include "granular/lammps_export.hpp"
#include "granular/presets.hpp"
#include "granular/scene_builder.hpp"

namespace {

struct Fixture {
  granular::Settings settings = granular::load_preset("seed");
  granular::InitialScene scene = granular::build_scene(settings);
  std::vector<std::string> commands;
  std::string data_body;
  Fixture() {
    settings.name = "scene";
    granular::LammpsExportOptions o;
    o.command_line = "granular export-lammps seed out";
    const granular::LammpsExport e = granular::export_lammps(settings, scene.state, scene.box, scene.world, o);
    commands = granular::testing::lammps_commands(e.input);
    data_body = e.data.substr(e.data.find('\n'));
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Fixture f;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  granular::Settings s = f.settings;
  s.name = std::string(input.substr(0, nul));
  granular::LammpsExportOptions o;
  o.command_line = nul == std::string_view::npos ? "granular export-lammps seed out" : std::string(input.substr(nul + 1));
  const granular::LammpsExport e = granular::export_lammps(s, f.scene.state, f.scene.box, f.scene.world, o);
  if (granular::testing::lammps_commands(e.input) != f.commands) __builtin_trap();  // user text became a command
  if (e.data.substr(e.data.find('\n')) != f.data_body) __builtin_trap();          // or a data-file line
  return 0;
}
