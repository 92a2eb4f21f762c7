// granular: the command line. Subcommands live one per file (commands.hpp).
//
// Exit codes (README, Exit codes; printed by `granular run --help`, exit_codes.hpp):
//
//   code  meaning                                            source
//   ----  -------------------------------------------------  ---------------------------
//   0     success (also --help)
//   1     usage error: unknown option, missing or extra      CLI11 parse errors, mapped
//         argument, conflicting options, an output that  to 1 here; same_file_problem
//         is an input or another output (and an unexpected  (front_door.hpp)
//         internal error, which names itself)
//   2     invalid scene: unknown key (with did-you-mean),    ErrorKind::Scene
//         wrong type, value out of range, geometry that
//         cannot work (box too narrow, grains that cannot
//         be placed, dt above the stability bound)
//   3     unreadable, truncated or corrupt input file:       ErrorKind::Input
//         scene, initial configuration CSV, checkpoint
//   4     an output file cannot be written                   ErrorKind::Output, and the
//         (--out, --dump, --checkpoint)                      check before a run starts
//   5     divergence during the run: NaN, runaway energy,    ErrorKind::Divergence
//         a grain through a wall (names the step and grain)
//   6     a relaxation did not reach                         ErrorKind::Relaxation
//         protocol.relaxation_threshold within
//         protocol.max_relax_steps
//   130   interrupted by Ctrl-C (SIGINT) or SIGTERM: a       128 + SIGINT, the shell's
//         checkpoint was written; `granular run --resume     convention
//         PATH` continues
//
//   7     no display for `granular gui`; no OSMesa / OpenGL 3.3 or no ffmpeg
//         for `granular render`
//   8     `granular run` interrupted while the scene was being set up (placing
//         grains, the first neighbour list): no step had run, so there is no
//         checkpoint; it answers at once instead of after the setup
//
// Every error message starts with "granular: error: " and carries the engine's
// text, which names the value and the fix.
//
// With no arguments, `granular` is the main job: the GUI on the last scene (the
// seed's the first time); with no display it says so and renders the seed's
// scene headless into ./out instead.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <utility>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "granular/build_info.hpp"
#include "gui/gui_app.hpp"

namespace {

int parse_and_run(int argc, char** argv);

// The main job: the window, or pictures when there is no display.
int main_job(char* argv0) {
  granular::gui::GuiOptions options;
  const int code = granular::gui::run_gui(options);
  if (code != granular::gui::kNoDisplay) return code;
  std::cerr << "granular: no display, so no window: rendering the seed's scene headless into ./out instead "
               "(granular render seed --out out --at-nu 0.80,0.84,0.88).\n";
  const char* args[] = {argv0, "render", "seed", "--out", "out", "--at-nu", "0.80,0.84,0.88"};
  return parse_and_run(7, const_cast<char**>(args));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 1) return main_job(argv[0]);
  return parse_and_run(argc, argv);
}

namespace {

int parse_and_run(int argc, char** argv) {
  CLI::App app{"granular: a live 2D granular rigidity-transition visualiser.\n"
               "With no arguments: the GUI on the last scene (first time: the seed's); headless pictures without a display."};
  // The commit it was built from (granular/build_info.hpp), as report.md states it.
  app.set_version_flag("--version", std::string("granular ") + granular::build_commit());
  app.require_subcommand(1);
  granular::app::Selected selected;
  granular::app::register_run_command(app, selected);
  granular::app::register_render_command(app, selected);
  granular::app::register_gui_command(app, selected);
  granular::app::register_export_command(app, selected);
  granular::app::register_jam_command(app, selected);
  granular::app::register_bench_command(app, selected);
  granular::app::register_ensemble_command(app, selected);
  granular::app::register_moduli_command(app, selected);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --help-all arrive as "errors" with exit code 0: CLI11 prints them.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::string what = e.what();
    // CLI11 says "A subcommand is required" for `granular nosuch` too: name the word.
    std::string names;
    bool known = false;
    for (const CLI::App* sub : std::as_const(app).get_subcommands([](const CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || (argc > 1 && sub->get_name() == argv[1]);
    }
    if (argc > 1 && argv[1][0] != '-' && !known)
      what = "unknown subcommand '" + std::string(argv[1]) + "': the subcommands are " + names;
    std::cerr << "granular: error: " << what << "\n"
              << "Run 'granular --help' or 'granular run --help' for the usage.\n";
    return granular::app::kExitUsage;
  }
  if (const std::string why = granular::vector_path_warning(); !why.empty())
    std::cerr << "granular: warning: " << why << "\n";
  return selected ? selected() : granular::app::kExitUsage;
}

}  // namespace
