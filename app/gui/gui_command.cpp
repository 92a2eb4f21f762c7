// granular gui [SCENE]: the live window. With no display it says so and returns
// gui::kNoDisplay, so the no-argument main job can render headless instead.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "cli/exit_codes.hpp"
#include "cli/front_door.hpp"
#include "commands.hpp"
#include "granular/presets.hpp"
#include "gui/gui_app.hpp"

namespace granular::app {

void register_gui_command(CLI::App& app, Selected& selected) {
  auto options = std::make_shared<gui::GuiOptions>();
  auto* sub = app.add_subcommand("gui", "Open the live window on a scene (default: the last one used, first time the seed's)");
  sub->add_option("scene", options->scene,
                  "Scene: a TOML file, or a preset's name when no such file exists (" + join(preset_names(), ", ") + ")")
      ->type_name("SCENE");
  sub->add_option("--set", options->overrides, "Override a scene key, e.g. --set contact.gamma_n=1.5");
  auto threads = std::make_shared<int>(0);
  add_threads_option(*sub, *threads);
  sub->add_option("--script", options->script, "Scripted input (tests): wait/frames/key/set/screenshot/quit lines");
  sub->add_flag("--paused", options->start_paused, "Start paused");
  sub->add_option("--ensemble", options->ensemble,
                  "Show an ensemble's folder (the --out of granular ensemble): its summary and plots")
      ->type_name("DIR");
  sub->add_flag("--lesson", options->lesson,
                "Lesson mode: four chapters (loose, jamming, rigid, rigid means G > 0), a pause at the edge of "
                "rigidity, and a pace a class can follow");
  sub->add_option("--lesson-pace", options->lesson_pace,
                  "Seconds each state at rest stays on screen in the lesson (default 3; 0: as fast as it relaxes)")
      ->type_name("SECONDS")
      ->check(CLI::Range(0.0, 60.0));
  sub->callback([&selected, options, threads] {
    if (*threads > 0) options->overrides.push_back("engine.threads=" + std::to_string(*threads));
    selected = [options] {
      const int code = gui::run_gui(*options);
      return code == gui::kNoDisplay ? kExitNoGraphics : code;
    };
  });
}

}  // namespace granular::app
