// The parameters a running experiment takes live (GUI sliders, typed values,
// script verbs), each declared once (after MuJoCo simulate's mjuiDef table).
//
// Design note. A live change edits the experiment's Settings, the one truth of
// what runs: Experiment::set_parameter copies them, sets the value, checks the
// copy with the same code a scene file goes through (Settings::validate, and the
// stability bound of stability.hpp) and only then applies it to the world. So the
// checkpoint, the status line and a saved scene read the settings as they are, and
// nothing needs mending afterwards. The GUI builds its controls from this table
// (label, unit, scale, the range allowed now), the script verb `set KEY VALUE`
// takes the same keys, and LiveStatus carries one LiveValue per entry.
//
// The table is built from the settings' specs (engine/src/setup/setting_specs.cpp): a
// setting becomes live with `.live_as({label, kind, world, range})` in its entry
// (docs/contributing.md); if it changes the world's law or step, `world = true`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "granular/settings.hpp"
#include "granular/stability.hpp"

namespace granular {

enum class LiveKind { Log, Linear, Toggle };

// What a range may depend on: the settings running now and the scene's pairs.
struct LiveContext {
  const Settings& settings;
  const StabilityInfo& stability;
  double dt;  // the step running now
};

struct LiveParameter {
  const char* key;    // the scene key, e.g. "contact.gamma_n"
  const char* label;  // for people, e.g. "damping gamma_n"
  const char* unit;   // in the program's units, e.g. "1/t0"
  const char* help;   // one sentence: what it does to the physics
  LiveKind kind;
  bool world;  // changes the world's contact law or step (else only the protocol)
  // The range a control offers now, [lo, hi]; values outside are refused by the
  // same validation as the scene file (a typed value may try).
  void (*range)(const LiveContext&, double& lo, double& hi);
  // The value a control shows when it is not the setting's own (time.dt = 0: the
  // step derived from dt_fraction); nullptr: the setting's.
  double (*shown)(const LiveContext&) = nullptr;
  // The field in Settings: a number, or a toggle read and written as 0 or 1.
  double& (*number)(Settings&) = nullptr;
  bool& (*toggle)(Settings&) = nullptr;

  double get(const Settings& s) const;
  void set(Settings& s, double v) const;
  double value(const LiveContext& c) const { return shown ? shown(c) : get(c.settings); }
};

const std::vector<LiveParameter>& live_parameters();
const LiveParameter* find_live_parameter(std::string_view key);

// One parameter as the status carries it.
struct LiveValue {
  const LiveParameter* parameter = nullptr;
  double value = 0.0, lo = 0.0, hi = 0.0;
};
std::vector<LiveValue> live_values(const LiveContext& context);

// Every problem of running `s` (Settings::validate, then the stability bound for
// its law and step against the scene's pairs), each naming the key, the value and
// the fix. Empty: it may run. `changed`, the key a live change set, leads the
// first problem (the stability bound then told as that key's bound).
std::vector<std::string> validate_running(const Settings& s, const StabilityInfo& stability,
                                          std::string_view changed = {});

}  // namespace granular
