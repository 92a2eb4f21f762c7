// Scene files: Settings read from and written to TOML (README, Scene files).
//
// Every key is optional; a missing key keeps the default from settings.hpp. Errors
// are collected, not stopped at: a bad file throws one granular::Error of kind
// ErrorKind::Scene whose message lists every problem, one a line (syntax errors with
// file:line:column, unknown keys with the closest known key, wrong types, unknown
// enum names with the allowed ones, malformed --set overrides, and then everything
// Settings::validate() finds). A file that cannot be read is ErrorKind::Input.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "granular/settings.hpp"

namespace granular {

// Parse a scene TOML file into Settings. `overrides` are "dotted.key=value" strings
// (from --set) applied on top of the file before validation; the value is parsed as a
// TOML value (so 1.5, true, "text" and bare words for enums/strings all work: if the
// value does not parse as TOML, treat it as a string). For a string or enum key a
// value that parses as another TOML type (--set name=2024) is taken as its text.
// A relative grains.initial_configuration in the file is resolved against the file's
// folder; one given by --set is kept as typed (relative to the working directory).
Settings load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// The same for TOML text; `source_name` prefixes messages (file:line), `base_dir`
// resolves a relative grains.initial_configuration from the text.
Settings parse_scene(std::string_view toml_text, const std::string& source_name,
                     const std::vector<std::string>& overrides = {},
                     const std::string& base_dir = ".");

// Serialise Settings back to TOML text that parse_scene reads to equal Settings
// (round trip; doubles are written in the shortest form that reads back to the same
// bits). A grains.radii.seed above the TOML integer range (2^63 - 1) is written as a
// decimal string, which the reader also accepts.
std::string scene_to_toml(const Settings& s);

// Every key a scene file may contain, dotted ("box.width"), in file order.
const std::vector<std::string>& scene_keys();

// Every key's type, default, unit, allowed values, whether it is live and its
// meaning, as the Markdown table of docs/scene_reference.md (from the settings'
// specs; tests/readme/update_readme.py writes it there).
std::string scene_reference_markdown();

}  // namespace granular
