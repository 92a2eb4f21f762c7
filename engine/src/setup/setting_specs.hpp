// One spec per scene setting (after MuJoCo's mjxmacro.h, which lists each model
// field once and builds the parser, the UI and the I/O from the list).
//
// Design note. A setting is its field in settings.hpp (type and default, a plain
// struct the GUI and the Python module read directly) and one entry in the table
// of setting_specs.cpp: its key (the field's path), unit, one-sentence help, its
// own range and, for a live one, how a control shows it. From the table come the
// scene file's reader and writer and the --set overrides (scene_file.cpp), each
// key's own range check with its message (Settings::validate, which adds only the
// rules across keys), the live table (live_parameters.cpp), the text keys the
// checkpoint keeps as bytes (checkpoint.cpp) and the reference of
// docs/scene_reference.md (scene_reference_markdown). The table's order is the
// scene file's order.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "granular/live_parameters.hpp"
#include "granular/settings.hpp"

namespace granular::spec {

enum class Type { Float, Int, Seed, Bool, String, Enum };

// A bound on one key's value. Messages read "KEY = VALUE: must be RULE (FIX)".
struct Rule {
  enum class Bound {
    Positive,     // finite, > 0
    NonNegative,  // finite, >= 0
    AtLeast,      // finite, >= lo (an integer: >= lo)
    OpenClosed,   // finite, in (lo, hi]
    Open,         // finite, in (lo, hi)
    Within,       // in [lo, hi] (an integer: the same)
    NoLessThan,   // not below lo: a second bound, after one that asks for a finite value
  };
  Bound bound = Bound::Positive;
  double lo = 0, hi = 0;
  const char* fix = "";   // "{default}" stands for the key's default
  const char* note = "";  // appended to the rule in messages, e.g. ": the factor dt grows by"
  // When the bound applies (nullptr: always), and the condition in words.
  bool (*applies)(const Settings&) = nullptr;
  const char* when = "";

  Rule& with_note(const char* text) { return note = text, *this; }
  Rule& only(bool (*condition)(const Settings&), const char* words) { return applies = condition, when = words, *this; }
};

Rule positive(const char* fix);
Rule non_negative(const char* fix);
Rule at_least(double lo, const char* fix);
Rule open_closed(double lo, double hi, const char* fix);
Rule open_interval(double lo, double hi, const char* fix);
Rule within(double lo, double hi, const char* fix);
Rule no_less_than(double lo, const char* fix);

// How a live control shows the setting (live_parameters.hpp).
struct Live {
  const char* label;
  LiveKind kind;
  bool world;  // changes the world's contact law or step
  void (*range)(const LiveContext&, double& lo, double& hi);
  // The value a control shows when it is not the field's own (nullptr: the field).
  double (*shown)(const LiveContext&) = nullptr;
};

struct SettingSpec {
  const char* key;  // the field's path in Settings, dotted: "grains.radii.mean"
  Type type = Type::Float;
  const char* unit = "";
  const char* help = "";
  // Checked in order; the first that fails gives the message, and later ones are
  // not checked.
  std::vector<Rule> rules;
  bool is_live = false;
  Live live{};

  // The field, by type (the others are null).
  double& (*real)(Settings&) = nullptr;
  long long (*get_int)(const Settings&) = nullptr;
  void (*set_int)(Settings&, long long) = nullptr;
  long long int_min = 0, int_max = 0;  // what the field's type holds
  std::uint64_t& (*seed)(Settings&) = nullptr;
  bool& (*flag)(Settings&) = nullptr;
  std::string& (*text)(Settings&) = nullptr;
  std::vector<const char*> names;                 // an enum's, in its table's order
  int (*get_enum)(const Settings&) = nullptr;     // the index in `names`; -1 outside
  void (*set_enum)(Settings&, int) = nullptr;

  SettingSpec& rule(Rule r) { return rules.push_back(r), *this; }
  SettingSpec& live_as(Live l) { return is_live = true, live = l, *this; }

  // The table the key is in ("grains.radii"), and its last part ("mean").
  std::string_view table() const;
  std::string_view leaf() const;
  // A number key's value as a double (a toggle as 0 or 1), and set from one.
  double number(const Settings& s) const;
  void set_number(Settings& s, double v) const;
  // The value as messages and the reference quote it: "0.5", "100", "\"walls\"".
  std::string quote(const Settings& s) const;
};

// Every setting, in the scene file's order.
const std::vector<SettingSpec>& table();
const SettingSpec* find(std::string_view key);
// The tables a scene file may hold ("box", "grains.radii", ...), in file order.
const std::vector<std::string>& table_names();

// The first of the key's rules that `s` breaks, as its message; empty when none.
std::string own_rule_problem(const SettingSpec& k, const Settings& s);
// An integer key's range as the parser states it: "an integer in [1, 10000000]".
std::string integer_range_text(const SettingSpec& k);
// The key's rules as the reference states them: "(0, 0.6]", "> 0".
std::string rules_text(const SettingSpec& k);

}  // namespace granular::spec
