#include "front_door.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <new>
#include <iostream>
#include <limits>
#include <sstream>

#include "exit_codes.hpp"
#include "granular/atomic_file.hpp"
#include "granular/error.hpp"
#include "granular/presets.hpp"

namespace granular::app {

namespace fs = std::filesystem;

void print_error(const std::string& message) {
  std::istringstream lines(message);
  std::string line;
  while (std::getline(lines, line)) std::cerr << "granular: error: " << line << "\n";
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

Settings resolve_scene(const std::string& scene, std::vector<std::string> overrides,
                       std::optional<std::uint64_t> seed) {
  if (seed) {
    // Above the TOML integer range the scene reader takes the seed as a decimal string.
    const bool fits = *seed <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
    overrides.push_back("grains.radii.seed=" + (fits ? std::to_string(*seed) : "\"" + std::to_string(*seed) + "\""));
  }
  return load_scene_or_preset(scene, overrides);
}

std::function<std::string(const std::string&)> whole_number_in(long long lo, long long hi, std::string what,
                                                               std::string example) {
  return [=](const std::string& text) {
    long long v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec == std::errc() && end == text.data() + text.size() && v >= lo && v <= hi) return std::string();
    return "'" + text + "' must be a whole number of " + what + " in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "], e.g. " + example;
  };
}

CLI::Option* add_scene_positional(CLI::App& sub, std::string& scene) {
  return sub
      .add_option("scene", scene,
                  "Scene: a TOML file, or a preset's name when no such file exists (" + join(preset_names(), ", ") + ")")
      ->type_name("SCENE")
      ->required();
}

CLI::Option* add_set_option(CLI::App& sub, std::vector<std::string>& sets) {
  return sub
      .add_option("--set", sets, "Override a scene key, dotted as in the file (--set protocol.nu_end=0.8); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

CLI::Option* add_threads_option(CLI::App& sub, int& threads) {
  return sub
      .add_option("--threads", threads,
                  "Threads of each step (engine.threads; default 1): the force pass from 8192 listed pairs, the rest from 16384 "
                  "grains; more than the cores are capped to them")
      ->type_name("T")
      ->check(whole_number_in(1, kMaxThreads, "threads", "--threads 2"), "T");
}

namespace {
std::string seed_check(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 20 &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (digits && (text.size() < 20 || text <= "18446744073709551615")) return "";
  return "'" + text + "' is not a seed: use a whole number from 0 to 18446744073709551615";
}
}  // namespace

CLI::Option* add_seed_option(CLI::App& sub, std::uint64_t& seed) {
  return sub.add_option("--seed", seed, "Seed of the grain radii and placement (grains.radii.seed)")
      ->type_name("N")
      ->check(CLI::Validator(seed_check, "", "seed"));
}

std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_./-+=:,@%", c);
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string output_problem(const std::string& path, bool needs_folder) {
  if (needs_folder) return atomic_write_problem(path);
  std::error_code ec;
  const fs::path p(path);
  const fs::file_status st = fs::status(p, ec);
  const bool exists = fs::exists(st);
  if (exists && fs::is_directory(st)) return "it is a folder";
  if (exists && access(path.c_str(), W_OK) != 0) return std::string("the file is not writable (") + std::strerror(errno) + ")";
  if (exists && !needs_folder) return "";
  fs::path dir = p.parent_path();
  if (dir.empty()) dir = ".";
  const fs::file_status ds = fs::status(dir, ec);
  if (!fs::exists(ds)) return "the folder '" + dir.string() + "' does not exist";
  if (!fs::is_directory(ds)) return "'" + dir.string() + "' is not a folder";
  if (access(dir.c_str(), W_OK | X_OK) != 0)
    return "the folder '" + dir.string() + "' is not writable (" + std::strerror(errno) + ")";
  return "";
}

std::string scene_output_problem(const std::string& key, const std::string& path, const std::string& option) {
  if (path.empty()) return "";
  const fs::path p(path);
  bool up = false;
  for (const fs::path& part : p.lexically_normal()) up = up || part == "..";
  if (!p.is_absolute() && !up) return "";
  return key + " = '" + path + "': " + (p.is_absolute() ? "an absolute path" : "a path out of this folder") +
         "; a scene may only write below the folder it is run in. Name the file on the command line (" + option +
         ") to write there";
}

std::vector<FileRole> scene_inputs(const std::string& scene, const Settings& settings) {
  std::vector<FileRole> in;
  std::error_code ec;
  if (!scene.empty() && fs::exists(scene, ec)) in.push_back({"the scene file", scene, false});
  if (!settings.grains.initial_configuration.empty())
    in.push_back({"the initial configuration (grains.initial_configuration)", settings.grains.initial_configuration, false});
  return in;
}

namespace {
// What makes two paths one file: device and inode of an existing file (stat
// follows links), else the absolute path, links in its folders resolved.
struct Identity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string path;
  bool operator==(const Identity& o) const {
    return exists == o.exists && (exists ? dev == o.dev && ino == o.ino : path == o.path);
  }
};

Identity identity_of(const std::string& path) {
  Identity id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
    return id;
  }
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  const fs::path p = fs::weakly_canonical(ec ? fs::path(path) : abs, ec);
  id.path = (ec ? abs.lexically_normal() : p).string();
  return id;
}
}  // namespace

std::string same_file_problem(const std::vector<FileRole>& files) {
  std::vector<Identity> ids;
  for (const FileRole& f : files) ids.push_back(f.path.empty() ? Identity{} : identity_of(f.path));
  for (std::size_t i = 0; i < files.size(); ++i)
    for (std::size_t j = i + 1; j < files.size(); ++j) {
      const FileRole &a = files[i], &b = files[j];
      if (a.path.empty() || b.path.empty() || !(a.output || b.output) || !(ids[i] == ids[j])) continue;
      const FileRole& out = b.output ? b : a;
      const FileRole& other = b.output ? a : b;
      const std::string shown_a = a.what + " '" + a.path + "'", shown_b = b.what + " '" + b.path + "'";
      if (!other.output)
        return shown_a + " and " + shown_b + " are the same file: writing " + out.what +
               " would destroy " + other.what + ". They must be different files: choose another path for " + out.what + ".";
      return shown_a + " and " + shown_b + " are the same file: one would overwrite the other. They must be different "
             "files: choose another path for one of them.";
    }
  return "";
}

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const Error& e) {
    print_error(e.what());
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    // What the estimate before building (scene_builder.hpp) cannot foresee: a
    // configuration's rows, or memory taken by others meanwhile.
    print_error("out of memory: the scene needs more memory than this machine had free; lower grains.count or "
                "use a smaller initial configuration");
    return static_cast<int>(ErrorKind::Scene);
  } catch (const std::exception& e) {
    std::cerr << "granular: error: internal error: " << e.what() << "\n";
    return kExitUsage;
  }
}

}  // namespace granular::app
