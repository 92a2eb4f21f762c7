// The table of settings (engine/src/setup/setting_specs.cpp): every key is the path of
// its field, every own rule refuses a value outside it by name and takes the
// default, and the live table and the reference come from it.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "granular/live_parameters.hpp"
#include "granular/scene_file.hpp"
#include "granular/settings.hpp"
#include "setting_specs.hpp"

using namespace granular;

namespace {

bool names_key(const std::vector<std::string>& problems, const std::string& key) {
  for (const auto& p : problems)
    if (p.rfind(key + " = ", 0) == 0 || p.rfind(key + " has ", 0) == 0) return true;
  return false;
}

// A value the rule refuses (a finite one where the rule asks for finiteness
// alone is not enough to break it).
double outside(const spec::Rule& r) {
  using B = spec::Rule::Bound;
  switch (r.bound) {
    case B::Positive: return -1.0;
    case B::NonNegative: return -1.0;
    case B::AtLeast: return r.lo - 1.0;
    case B::OpenClosed: return r.hi + 1.0;
    case B::Open: return r.hi;
    case B::Within: return r.hi + 1.0;
    case B::NoLessThan: return r.lo / 2.0;
  }
  return NAN;
}

}  // namespace

TEST(SettingSpecs, AreTheSceneKeysInFileOrderEachOnce) {
  std::vector<std::string> keys;
  std::set<std::string> seen;
  for (const spec::SettingSpec& k : spec::table()) {
    keys.emplace_back(k.key);
    EXPECT_TRUE(seen.insert(k.key).second) << k.key << " twice";
    EXPECT_NE(std::string(k.help), "") << k.key << " has no help";
    EXPECT_EQ(std::string(k.help).back(), '.') << k.key << ": the help is one sentence";
  }
  EXPECT_EQ(keys, scene_keys());
}

// Written through the spec's accessor, a value lands in the field of the key's
// path: the scene writer puts it under the key, the reader gives it back.
TEST(SettingSpecs, EachAccessorIsItsKeysField) {
  for (const spec::SettingSpec& k : spec::table()) {
    SCOPED_TRACE(k.key);
    Settings s;
    std::string expect;
    switch (k.type) {
      case spec::Type::Float: k.real(s) = 0.123456789; expect = "0.123456789"; break;
      case spec::Type::Int: k.set_int(s, 77); expect = "77"; break;
      case spec::Type::Seed: k.seed(s) = 99; expect = "99"; break;
      case spec::Type::Bool: k.flag(s) = !k.flag(s); expect = k.flag(s) ? "true" : "false"; break;
      case spec::Type::String: k.text(s) = "marker"; expect = "\"marker\""; break;
      case spec::Type::Enum: {
        const int other = (k.get_enum(s) + 1) % static_cast<int>(k.names.size());
        k.set_enum(s, other);
        expect = std::string("\"") + k.names[static_cast<std::size_t>(other)] + "\"";
        break;
      }
    }
    const std::string text = scene_to_toml(s);
    std::string table;  // the key's table header, none for a top-level key
    if (!k.table().empty()) table.append("[").append(k.table()).append("]\n");
    const auto at = text.find(table);
    ASSERT_NE(at, std::string::npos) << text;
    std::string entry = "\n";
    entry.append(k.leaf()).append(" = ").append(expect).append("\n");
    const auto line = text.find(entry, at);
    EXPECT_NE(line, std::string::npos) << text;
    EXPECT_EQ(text.find("\n[", at + 1), text.find("\n[", line)) << "not in its own table:\n" << text;
  }
}

// Every key's own rules: the default holds them, a value outside one is refused
// by a message that starts with the key, and the first rule's message quotes
// the rule's words.
TEST(SettingSpecs, EveryOwnRuleRefusesAValueOutsideItByName) {
  int checked = 0;
  for (const spec::SettingSpec& k : spec::table()) {
    EXPECT_EQ(spec::own_rule_problem(k, Settings{}), "") << k.key;
    for (const spec::Rule& r : k.rules) {
      SCOPED_TRACE(k.key);
      Settings s;
      // Meet the rule's condition: each condition is on a key the defaults leave
      // the other way, or already met.
      if (r.applies && !r.applies(s)) s.protocol.step_unit = StepUnit::WallDisplacement;
      ASSERT_TRUE(!r.applies || r.applies(s)) << "a condition this test does not know how to meet";
      const double bad = outside(r);
      if (k.type == spec::Type::Int) k.set_int(s, static_cast<long long>(bad));
      else k.set_number(s, bad);
      const std::string problem = spec::own_rule_problem(k, s);
      EXPECT_EQ(problem.rfind(std::string(k.key) + " = ", 0), 0u) << problem;
      EXPECT_NE(problem.find(": must be "), std::string::npos) << problem;
      EXPECT_TRUE(names_key(s.validate(), k.key)) << "validate() does not run the rule";
      ++checked;
    }
  }
  EXPECT_GE(checked, 35);
}

TEST(SettingSpecs, EveryEnumKeyHasEachValueOfItsTable) {
  int enums = 0;
  for (const spec::SettingSpec& k : spec::table()) {
    if (k.type != spec::Type::Enum) continue;
    ++enums;
    Settings s;
    for (std::size_t i = 0; i < k.names.size(); ++i) {
      k.set_enum(s, static_cast<int>(i));
      EXPECT_EQ(k.get_enum(s), static_cast<int>(i)) << k.key;
      EXPECT_EQ(spec::own_rule_problem(k, s), "") << k.key;
    }
  }
  EXPECT_EQ(enums, 9);
}

// The limits are stated once (settings.hpp): the reader's range, validate's rule
// and the reference say the same.
TEST(SettingSpecs, LimitsComeFromTheirConstants) {
  EXPECT_EQ(spec::integer_range_text(*spec::find("grains.count")),
            "an integer in [1, " + std::to_string(kMaxGrains) + "]");
  EXPECT_EQ(spec::integer_range_text(*spec::find("engine.threads")),
            "an integer in [1, " + std::to_string(kMaxThreads) + "]");
  EXPECT_EQ(spec::integer_range_text(*spec::find("protocol.max_relax_steps")),
            "an integer in [1, 9223372036854775807]");
  Settings s;
  s.grains.count = kMaxGrains + 1;
  EXPECT_TRUE(names_key(s.validate(), "grains.count"));
  s.grains.count = kMaxGrains;
  EXPECT_FALSE(names_key(s.validate(), "grains.count"));
  EXPECT_NE(scene_reference_markdown().find("[1, " + std::to_string(kMaxGrains) + "]"), std::string::npos);
}

// The live table is the live specs, in the table's order, with their unit and help.
TEST(SettingSpecs, TheLiveTableIsTheLiveSpecs) {
  std::vector<std::string> live;
  for (const spec::SettingSpec& k : spec::table())
    if (k.is_live) live.emplace_back(k.key);
  std::vector<std::string> table;
  for (const LiveParameter& p : live_parameters()) {
    table.emplace_back(p.key);
    const spec::SettingSpec& k = *spec::find(p.key);
    EXPECT_STREQ(p.unit, k.unit);
    EXPECT_STREQ(p.help, k.help);
    Settings s;
    p.set(s, p.kind == LiveKind::Toggle ? 1.0 : 0.5);
    EXPECT_EQ(p.get(s), p.kind == LiveKind::Toggle ? 1.0 : 0.5) << p.key;
    EXPECT_EQ(k.number(s), p.get(s)) << p.key;
  }
  EXPECT_EQ(table, live);
  EXPECT_EQ(table, (std::vector<std::string>{"contact.gamma_n", "contact.non_attractive", "time.dt", "protocol.step",
                                             "protocol.relaxation_threshold", "protocol.force_tolerance"}));
}

// One row a key, in the table's order, each with its default and help.
TEST(SettingSpecs, TheReferenceHasARowPerKey) {
  const std::string md = scene_reference_markdown();
  std::size_t at = 0;
  for (const spec::SettingSpec& k : spec::table()) {
    const auto row = md.find("\n| `" + std::string(k.key) + "` |", at);
    ASSERT_NE(row, std::string::npos) << k.key;
    EXPECT_NE(md.substr(row, md.find('\n', row + 1) - row).find(k.help), std::string::npos) << k.key;
    at = row + 1;
  }
  EXPECT_NE(md.find("| `box.width` | float | `10` | `x0` | > 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `protocol.force_tolerance` | float | `0.001` | `<f>` | (0, 1] | yes |"), std::string::npos)
      << md;
}
