// The subcommands of the `granular` program. Each registers itself on the CLI11
// app and, when chosen on the command line, sets `selected` to the function that
// runs it and returns the exit code (README, Exit codes).
#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace granular::app {

using Selected = std::function<int()>;

void register_run_command(CLI::App& app, Selected& selected);     // app/cli/
void register_render_command(CLI::App& app, Selected& selected);  // app/render/
void register_gui_command(CLI::App& app, Selected& selected);     // app/gui/
void register_export_command(CLI::App& app, Selected& selected);  // app/cli/export_command.cpp
void register_jam_command(CLI::App& app, Selected& selected);     // app/cli/jam_command.cpp
void register_bench_command(CLI::App& app, Selected& selected);   // app/cli/bench_command.cpp
void register_ensemble_command(CLI::App& app, Selected& selected);  // app/cli/ensemble_command.cpp
void register_moduli_command(CLI::App& app, Selected& selected);    // app/cli/moduli_command.cpp

}  // namespace granular::app
