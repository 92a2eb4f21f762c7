// What every subcommand shares at the door: the scene (one resolver, in the
// engine: load_scene_or_preset), the seed option, error reporting and exit codes
// (exit_codes.hpp), and checks of output paths before a long run.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "granular/settings.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace granular::app {

// Each line of the message as "granular: error: <line>" on stderr.
void print_error(const std::string& message);

std::string join(const std::vector<std::string>& v, const char* sep);

// SCENE with its --set overrides and --seed (grains.radii.seed).
Settings resolve_scene(const std::string& scene, std::vector<std::string> overrides,
                       std::optional<std::uint64_t> seed);

// The SCENE positional (required) and --set KEY=VALUE (repeatable), as every
// subcommand that takes a scene spells them.
CLI::Option* add_scene_positional(CLI::App& sub, std::string& scene);
CLI::Option* add_set_option(CLI::App& sub, std::vector<std::string>& sets);

// The --seed option, checked as a whole number in [0, 2^64 - 1] (parsed as uint64
// directly, "-1" would wrap without a word).
CLI::Option* add_seed_option(CLI::App& sub, std::uint64_t& seed);

// A CLI11 check: the text is a whole number in [lo, hi]; the message names the
// value, what it counts and an example ("'0' must be a whole number of MD steps
// in [1, 1000000000], e.g. --steps 1000").
std::function<std::string(const std::string&)> whole_number_in(long long lo, long long hi, std::string what,
                                                               std::string example);

// --threads T: the threads of each step (engine.threads), a whole number >= 1;
// more than the cores are capped with a warning where the scene is built.
CLI::Option* add_threads_option(CLI::App& sub, int& threads);

// A path as a shell reads it back: bare when it is plain, single-quoted otherwise.
std::string shell_quote(const std::string& s);

// Why `path` cannot be written, or "" when it can. `needs_folder`: the file is
// written whole by a rename (atomic_file.hpp), so its folder must be writable and
// the path may name nothing but a regular file; otherwise (the results CSV,
// streamed) any writable file will do, /dev/stdout included.
std::string output_problem(const std::string& path, bool needs_folder);

// A file a subcommand reads or writes, as its messages name it.
struct FileRole {
  std::string what;  // "the scene file", "--dump (the final configuration)"
  std::string path;  // empty: none
  bool output = false;
};

// The files a scene brings as inputs: SCENE when it is a file (not a preset) and
// its grains.initial_configuration.
std::vector<FileRole> scene_inputs(const std::string& scene, const Settings& settings);

// Before anything is written: "" or a message naming two of `files` that are one
// file, where one of them is an output (an output over an input destroys it, two
// outputs overwrite each other). Compared by device and inode where the file
// exists (links and spellings such as ./a.csv resolved), else by the absolute path
// it would be created at. Every subcommand checks its files with it (exit 1).
std::string same_file_problem(const std::vector<FileRole>& files);

// An output path that came from the scene file, not the command line: "" when it
// stays below the folder the command runs in, else why not (an absolute path, or a
// '..' part), naming `key` and the command-line `option` that may name it
// instead. A scene shared by someone else must not write outside where it is run
// (issue 31, item 6b).
std::string scene_output_problem(const std::string& key, const std::string& path, const std::string& option);

// Runs a subcommand's body: granular::Error becomes its message and exit code, any
// other exception one line and exit code 1, never std::terminate.
int guarded(const std::function<int()>& body);

}  // namespace granular::app
