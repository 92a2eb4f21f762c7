// granular export-lammps: a scene written out for LAMMPS (granular/lammps_export.hpp).
//
//   granular export-lammps SCENE DIR [--set key=value]... [--seed N] [--run K]
//                          [--dump-every N] [--pair gran/hooke|granular]
//
// Writes DIR/data.granular (the grains and wall particles as build_scene places
// them) and DIR/in.granular (the same model and, without --run, the same
// compression protocol), plus DIR/mass.granular when some masses need it. Then
//   cd DIR && lmp -in in.granular            (or mpirun -np K lmp -in in.granular)
// runs it. The script's header says how every convention maps.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "front_door.hpp"
#include "granular/error.hpp"
#include "granular/lammps_export.hpp"
#include "granular/presets.hpp"
#include "granular/scene_file.hpp"

namespace granular::app {
namespace {

struct ExportOptions {
  std::string scene, dir;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  bool has_seed = false;
  long long run_steps = 0;
  long long dump_every = 0;
  std::string pair = "gran/hooke";
  bool quiet = false;
  std::string command_line;
};

int run_export(const ExportOptions& o) {
  LammpsExportOptions lo;
  if (o.pair == "gran/hooke") lo.pair = LammpsPairStyle::GranHooke;
  else if (o.pair == "granular") lo.pair = LammpsPairStyle::Granular;
  else {
    std::cerr << "granular: error: --pair " << o.pair << ": must be gran/hooke or granular.\n";
    return kExitUsage;
  }
  if (o.run_steps < 0 || o.dump_every < 0) {
    std::cerr << "granular: error: --run and --dump-every take a step count >= 0.\n";
    return kExitUsage;
  }
  if (o.dump_every > 0 && o.run_steps == 0) {
    std::cerr << "granular: error: --dump-every needs --run K (the protocol run writes relaxed.granular.csv instead).\n";
    return kExitUsage;
  }
  lo.run_steps = o.run_steps;
  lo.dump_every = o.dump_every;
  lo.command_line = o.command_line;
  try {
    const Settings settings =
        resolve_scene(o.scene, o.sets, o.has_seed ? std::optional<std::uint64_t>(o.seed) : std::nullopt);
    std::vector<FileRole> files = scene_inputs(o.scene, settings);
    for (const char* name : {"data.granular", "in.granular", "mass.granular"})
      files.push_back({std::string("DIR's ") + name, (std::filesystem::path(o.dir) / name).string(), true});
    if (const std::string why = same_file_problem(files); !why.empty()) {
      print_error(why);
      return kExitUsage;
    }
    const LammpsExport e = export_lammps(settings, lo);
    for (const std::string& w : e.warnings) std::cerr << "granular: warning: " << w << "\n";
    write_lammps_export(o.dir, e);
    if (!o.quiet) {
      std::cout << "granular: wrote " << o.dir << "/data.granular (" << e.atoms << " atoms), " << o.dir
                << "/in.granular (pair_style " << e.pair_style << ")";
      if (!e.masses.empty())
        std::cout << " and " << o.dir << "/mass.granular (" << e.atoms - e.exact_density_atoms << " exact masses)";
      std::cout << ".\nRun it: cd " << o.dir << " && lmp -in in.granular   (or: mpirun -np K lmp -in in.granular)\n";
    }
  } catch (const Error& err) {
    print_error(err.what());
    return err.exit_code();
  }
  return kExitOk;
}

}  // namespace

void register_export_command(CLI::App& app, Selected& selected) {
  auto o = std::make_shared<ExportOptions>();
  auto* sub = app.add_subcommand(
      "export-lammps",
      "Write a scene as a LAMMPS data file and input script (same model, same compression protocol)");
  add_scene_positional(*sub, o->scene);
  sub->add_option("dir", o->dir, "Folder for data.granular, in.granular (and mass.granular); created if missing")
      ->type_name("DIR")
      ->required();
  add_set_option(*sub, o->sets);
  auto* seed = add_seed_option(*sub, o->seed);
  // Checked as text: a count past 2^63 - 1 became 9223372036854775807 without a word.
  const long long most = std::numeric_limits<long long>::max();
  sub->add_option("--run", o->run_steps, "Instead of the protocol: a plain `run K` from the initial state")
      ->type_name("K")
      ->check(whole_number_in(0, most, "MD steps", "--run 10000"), "K");
  sub->add_option("--dump-every", o->dump_every,
                  "With --run: dump id type x y vx vy (%.17g) to dump.granular every N steps")
      ->type_name("N")
      ->check(whole_number_in(0, most, "MD steps", "--dump-every 1000"), "N");
  sub->add_option("--pair", o->pair,
                  "gran/hooke (default: gran/hooke k_n 0 gamma_n 0 0 0) or granular (hooke, damping "
                  "mass_velocity: the same law); limit_damping is added when contact.non_attractive")
      ->type_name("STYLE");
  sub->add_flag("-q,--quiet", o->quiet, "Say nothing on success");
  sub->footer(std::string(kExitCodeHelp) +
              "\nRun the export with: cd DIR && lmp -in in.granular, or mpirun -np K lmp -in in.granular for scenes "
              "too large for one machine.");
  sub->callback([&selected, o, seed, sub] {
    o->has_seed = seed->count() > 0;
    std::string cl = "granular export-lammps " + o->scene + " " + o->dir;
    for (const auto& s : o->sets) cl += " --set " + s;
    if (o->has_seed) cl += " --seed " + std::to_string(o->seed);
    if (o->run_steps > 0) cl += " --run " + std::to_string(o->run_steps);
    if (o->dump_every > 0) cl += " --dump-every " + std::to_string(o->dump_every);
    if (sub->count("--pair")) cl += " --pair " + o->pair;
    o->command_line = cl;
    selected = [o] { return guarded([o] { return run_export(*o); }); };
  });
}

}  // namespace granular::app
