// Scene files: TOML <-> Settings, with every problem collected and named.
//
// The table of settings (setting_specs.hpp) drives the reader, the --set
// overrides, the "did you mean" suggestions and the writer: a key added there
// needs nothing here.
#include "granular/scene_file.hpp"
#include "granular/toml_guard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <toml++/toml.h>

#include "granular/error.hpp"
#include "input_file.hpp"
#include "user_text.hpp"
#include "setting_specs.hpp"
#include "text.hpp"

namespace granular {
namespace {

// ---------------------------------------------------------------- formatting

// The shortest text that reads back to the same double, always a TOML float.
std::string toml_float(double v) {
  if (std::isnan(v)) return std::signbit(v) ? "-nan" : "nan";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\t': out += "\\t"; break;
      case '\n': out += "\\n"; break;
      case '\f': out += "\\f"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(c));
        } else {
          out += ch;
        }
    }
  }
  out += '"';
  return out;
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::array: return "array";
    case toml::node_type::table: return "table";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    default: return "nothing";
  }
}

// The value as a user would recognise it in a message.
std::string describe(const toml::node& n) {
  if (auto s = n.as_string()) {
    std::string v = s->get();
    if (v.size() > 60) v = v.substr(0, 57) + "...";
    return toml_string(v);
  }
  if (auto i = n.as_integer()) return std::to_string(i->get());
  if (auto f = n.as_floating_point()) return fmt::format("{:.6g}", f->get());
  if (auto b = n.as_boolean()) return b->get() ? "true" : "false";
  if (n.is_array()) return "an array";
  if (n.is_table()) return "a table";
  std::ostringstream o;
  if (auto d = n.as_date())
    o << *d;
  else if (auto t = n.as_time())
    o << *t;
  else if (auto dt = n.as_date_time())
    o << *dt;
  else
    return std::string("a ") + type_name(n);
  return o.str();
}

bool is_integer_text(std::string_view t) {
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) t.remove_prefix(1);
  return !t.empty() && std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The dotted key and the value text written on line `line` (1-based) of a TOML
// document, the table from the last [header] above it; empty when the line holds
// no `key = value`.
std::pair<std::string, std::string> key_on_line(std::string_view doc, std::uint32_t line) {
  std::string table;
  std::uint32_t n = 1;
  for (std::size_t at = 0; at <= doc.size() && n <= line; ++n) {
    std::size_t end = doc.find('\n', at);
    if (end == std::string_view::npos) end = doc.size();
    const std::string_view l = text::trim(doc.substr(at, end - at));
    at = end + 1;
    if (l.starts_with("[") && !l.starts_with("[[")) {
      const std::size_t close = l.find(']');
      if (close != std::string_view::npos) table = std::string(text::trim(l.substr(1, close - 1)));
    } else if (n == line) {
      const std::size_t eq = l.find('=');
      if (eq == std::string_view::npos) break;
      const std::string key(text::trim(l.substr(0, eq)));
      const std::string_view value = text::trim(l.substr(eq + 1, l.find('#', eq) - eq - 1));
      return {table.empty() ? key : table + "." + key, std::string(value)};
    }
  }
  return {};
}

std::string got(const toml::node& n) {
  if (n.is_array() || n.is_table()) return describe(n);
  return std::string(type_name(n)) + " " + describe(n);
}

// "Did you mean": the distance ignores case (box.Width is one letter from box.width).
std::size_t distance(std::string_view a, std::string_view b) {
  return text::edit_distance(text::lower(a), text::lower(b));
}

std::string_view leaf(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

// ---------------------------------------------------------------- the keys

using spec::SettingSpec;
using spec::Type;

const SettingSpec* find_key(std::string_view key) { return spec::find(key); }

bool is_table_name(std::string_view key) {
  const auto& t = spec::table_names();
  return std::find(t.begin(), t.end(), key) != t.end();
}

// Keys an earlier version read, with what replaced them.
struct RetiredKey {
  const char* key;
  const char* instead;
};
const RetiredKey kRetired[] = {
    {"protocol.fire.force_tolerance",
     "it was replaced by protocol.force_tolerance, which is relative to the mean contact force and applies to "
     "every relaxation (e.g. protocol.force_tolerance = 1e-3)"},
};

// " (did you mean box.width?)", or for a retired key what replaced it.
std::string suggestion(std::string_view key) {
  for (const RetiredKey& r : kRetired)
    if (key == r.key) return std::string(": ") + r.instead;
  // No key is longer than 30 characters: a far longer word is no typo of one, and
  // the edit distance would cost its length squared.
  if (key.size() > 48) return " (the scene's keys are listed in docs/scene_reference.md)";
  std::string best;
  std::size_t best_score = std::numeric_limits<std::size_t>::max();
  auto consider = [&](std::string_view cand, bool table) {
    const std::size_t full = distance(key, cand);
    const std::size_t by_leaf = distance(leaf(key), leaf(cand)) + 1;
    const std::size_t score = std::min(full, by_leaf);
    if (score < best_score) {
      best_score = score;
      best = table ? "[" + std::string(cand) + "]" : std::string(cand);
    }
  };
  for (const auto& k : spec::table()) consider(k.key, false);
  for (const auto& t : spec::table_names()) consider(t, true);
  return " (did you mean " + best + "?)";
}

std::string enum_list(const SettingSpec& k) {
  return quoted_name_list(std::vector<std::string_view>(k.names.begin(), k.names.end()));
}

// ---------------------------------------------------------------- applying values

struct Problem {
  std::uint32_t line = 0, column = 0;
  std::string text;
};

// Sets one key from one TOML value; `where` prefixes the message ("scene.toml:3: " or
// "--set box.width=x: "). `raw` (from --set) is the text to use for a string key when
// the value parsed as some other TOML type.
void apply(Settings& s, const SettingSpec& k, const toml::node& n, const std::string& where,
           const std::string* raw, std::vector<std::string>& problems) {
  const std::string key = k.key;
  auto type_error = [&](const char* expected) {
    problems.push_back(where + key + ": expected " + expected + ", got " + got(n));
  };
  switch (k.type) {
    case Type::Float:
      if (auto f = n.as_floating_point())
        k.real(s) = f->get();
      else if (auto i = n.as_integer())
        k.real(s) = static_cast<double>(i->get());
      else
        type_error("a number (float or integer)");
      return;
    case Type::Int: {
      long long v = 0;
      if (auto i = n.as_integer()) {
        v = i->get();
      } else if (auto f = n.as_floating_point()) {
        const double d = f->get();
        if (!std::isfinite(d) || d != std::floor(d)) {
          type_error("an integer");
          return;
        }
        if (d < -9.2e18 || d > 9.2e18) {
          problems.push_back(
              fmt::format("{}{} = {:.6g}: out of range (must be {})", where, key, d, spec::integer_range_text(k)));
          return;
        }
        v = static_cast<long long>(d);
      } else if (auto str = n.as_string(); str && raw && is_integer_text(str->get())) {
        // --set gives a number beyond 64 bits to us as text: it is out of range, not a string.
        problems.push_back(where + key + " = " + str->get() + ": out of range (must be " +
                           spec::integer_range_text(k) + ")");
        return;
      } else {
        type_error("an integer");
        return;
      }
      if (v < k.int_min || v > k.int_max) {
        problems.push_back(where + key + " = " + std::to_string(v) + ": out of range (must be " +
                           spec::integer_range_text(k) + ")");
        return;
      }
      k.set_int(s, v);
      return;
    }
    case Type::Seed: {
      const std::string range = "must be an integer in [0, 18446744073709551615]; larger than 2^63 - 1 as a "
                                "decimal string, e.g. \"18446744073709551615\"";
      if (auto i = n.as_integer()) {
        if (i->get() < 0) {
          problems.push_back(where + key + " = " + std::to_string(i->get()) + ": " + range);
          return;
        }
        k.seed(s) = static_cast<std::uint64_t>(i->get());
      } else if (auto f = n.as_floating_point()) {
        const double d = f->get();
        if (!std::isfinite(d) || d != std::floor(d) || d < 0 || d >= 18446744073709551616.0) {
          problems.push_back(fmt::format("{}{} = {:.6g}: {}", where, key, d, range));
          return;
        }
        k.seed(s) = static_cast<std::uint64_t>(d);
      } else if (auto str = n.as_string()) {
        const std::string& t = str->get();
        std::uint64_t v = 0;
        auto res = std::from_chars(t.data(), t.data() + t.size(), v);
        if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size()) {
          problems.push_back(where + key + " = " + describe(n) + ": " + range);
          return;
        }
        k.seed(s) = v;
      } else {
        type_error("a non-negative integer");
      }
      return;
    }
    case Type::Bool:
      if (auto b = n.as_boolean())
        k.flag(s) = b->get();
      else
        type_error("a boolean (true or false)");
      return;
    case Type::String: {
      std::string text;
      if (auto str = n.as_string())
        text = str->get();
      else if (raw)
        text = *raw;
      else {
        type_error("a string");
        return;
      }
      // The name and the paths go into files other programs read (a LAMMPS script,
      // a data file's title, CSV rows): a line break there would start a command.
      if (const auto at = control_character_at(text)) {
        problems.push_back(where + key + " = " + describe(toml::value<std::string>(text)) + ": " +
                           control_character_name(static_cast<unsigned char>(text[*at])) + " at byte " +
                           std::to_string(*at + 1) +
                           "; text keys may hold no control character (line break, tab, NUL, any byte below "
                           "0x20, DEL): remove it");
        return;
      }
      k.text(s) = std::move(text);
      return;
    }
    case Type::Enum: {
      std::string text;
      if (auto str = n.as_string())
        text = str->get();
      else if (raw)
        text = *raw;
      else {
        type_error(("a string, one of " + enum_list(k)).c_str());
        return;
      }
      for (std::size_t i = 0; i < k.names.size(); ++i) {
        if (text == k.names[i]) {
          k.set_enum(s, static_cast<int>(i));
          return;
        }
      }
      problems.push_back(where + key + " = " + toml_string(text) + ": unknown value (allowed: " + enum_list(k) +
                         ")");
      return;
    }
  }
}

struct Reader {
  Settings& settings;
  const std::string& source;
  std::vector<Problem> problems;

  std::string where(const toml::node& n) const {
    const auto& b = n.source().begin;
    if (b.line == 0) return source + ": ";
    return source + ":" + std::to_string(b.line) + ": ";
  }

  void add(const toml::node& n, std::string text) {
    problems.push_back({n.source().begin.line, n.source().begin.column, std::move(text)});
  }

  void walk(const toml::table& t, const std::string& prefix) {
    for (auto&& [k, node] : t) {
      const std::string full = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const SettingSpec* k = find_key(full)) {
        std::vector<std::string> out;
        apply(settings, *k, node, where(node), nullptr, out);
        for (auto& m : out) add(node, std::move(m));
      } else if (is_table_name(full)) {
        if (auto sub = node.as_table())
          walk(*sub, full);
        else
          add(node, where(node) + full + ": expected a table ([" + full + "]), got " + got(node));
      } else if (node.is_table()) {
        add(node, where(node) + "unknown table [" + full + "]" + suggestion(full));
      } else {
        add(node, where(node) + "unknown key " + full + suggestion(full));
      }
    }
  }
};

void apply_override(Settings& s, const std::string& o, std::vector<std::string>& problems) {
  // An override is one line of text: a control character is refused wherever it
  // stands (a newline after the value would hide a second TOML line in it), and the
  // message shows it escaped rather than echoing it to the terminal.
  if (const auto at = control_character_at(o)) {
    problems.push_back("--set " + escape_control_characters(o) + ": " +
                       control_character_name(static_cast<unsigned char>(o[*at])) + " at byte " +
                       std::to_string(*at + 1) +
                       "; an override may hold no control character (line break, tab, NUL, any byte below 0x20, "
                       "DEL): remove it");
    return;
  }
  const std::string where = "--set " + o + ": ";
  const auto eq = o.find('=');
  if (eq == std::string::npos) {
    problems.push_back(where + "malformed override, expected key=value (e.g. --set box.width=12)");
    return;
  }
  const std::string key(text::trim(std::string_view(o).substr(0, eq)));
  const std::string value(text::trim(std::string_view(o).substr(eq + 1)));
  if (key.empty()) {
    problems.push_back(where + "empty key, expected key=value (e.g. --set box.width=12)");
    return;
  }
  const SettingSpec* k = find_key(key);
  if (!k) {
    if (is_table_name(key)) {
      std::string example = "?";
      for (const auto& candidate : spec::table())
        if (std::string_view(candidate.key).substr(0, key.size() + 1) == key + ".") {
          example = candidate.key;
          break;
        }
      problems.push_back(where + key + " is a table, not a key; set one of its keys (e.g. --set " + example +
                         "=...)");
    } else {
      problems.push_back(where + "unknown key " + key + suggestion(key));
    }
    return;
  }
  // The value as TOML; anything that is not exactly one TOML value is a string.
  std::optional<toml::table> parsed;
  try {
    const std::string doc = "v = " + value + "\n";
    if (!toml_guard_problem(doc, "--set"))  // a value too deep for the parser is taken as text
      parsed = toml::parse(std::string_view(doc), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    parsed.reset();
  }
  if (parsed && parsed->size() == 1 && parsed->get("v")) {
    apply(s, *k, *parsed->get("v"), where, &value, problems);
  } else {
    const toml::value<std::string> as_string(value);
    apply(s, *k, as_string, where, &value, problems);
  }
}

std::string resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || base_dir.empty() || base_dir == ".") return path;
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

}  // namespace

const std::vector<std::string>& scene_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out;
    for (const auto& k : spec::table()) out.emplace_back(k.key);
    return out;
  }();
  return keys;
}

Settings parse_scene(std::string_view toml_text, const std::string& source_name,
                     const std::vector<std::string>& overrides, const std::string& base_dir) {
  const std::string source = source_name.empty() ? std::string("<scene>") : source_name;
  Settings s;
  std::vector<std::string> problems;

  std::optional<toml::table> table;
  if (auto deep = toml_guard_problem(toml_text, source)) {
    problems.push_back(*deep);  // the parser would overflow the stack on it (toml_guard.hpp)
  } else {
    try {
      table = toml::parse(toml_text, source);
    } catch (const toml::parse_error& e) {
      const auto& b = e.source().begin;
      // An integer too large for 64 bits is a syntax error to the parser; to the
      // user it is a value out of its key's range.
      const auto [key, value] = key_on_line(toml_text, b.line);
      const SettingSpec* k = key.empty() ? nullptr : spec::find(key);
      if (k && k->type == Type::Int && std::string_view(e.description()).find("not representable") != std::string_view::npos) {
        problems.push_back(source + ":" + std::to_string(b.line) + ": " + key + " = " + escape_control_characters(value) +
                           ": out of range (must be " + spec::integer_range_text(*k) + ")");
      } else {
        problems.push_back(source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                         ": TOML syntax error: " + std::string(e.description()) +
                         " (fix the file at that position; the format is described at https://toml.io)");
      }
    }
  }

  if (table) {
    Reader r{s, source, {}};
    r.walk(*table, "");
    std::stable_sort(r.problems.begin(), r.problems.end(), [](const Problem& a, const Problem& b) {
      return a.line != b.line ? a.line < b.line : a.column < b.column;
    });
    for (auto& p : r.problems) problems.push_back(std::move(p.text));
    s.grains.initial_configuration = resolve(s.grains.initial_configuration, base_dir);
  }

  for (const auto& o : overrides) apply_override(s, o, problems);

  if (table) {
    for (auto& p : s.validate()) problems.push_back(source + ": " + p);
  }
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);
  return s;
}

Settings load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw Error(ErrorKind::Input, "cannot read scene file '" + path + "': it is a folder (give the path of a .toml file)");
  // A scene is a few kilobytes; 16 MiB is far more than any, and bounds what a
  // file that is not one can cost (issue 31, item 7).
  const std::string text = read_input_file(
      path, "scene file", " (check the path; scene files are TOML, e.g. assets/scenes/seed.toml)", 16u << 20);
  std::string base = fs::path(path).parent_path().string();
  if (base.empty()) base = ".";
  return parse_scene(text, path, overrides, base);
}

std::string scene_to_toml(const Settings& settings) {
  std::string out = "# granular scene\n";
  std::string table;
  for (const auto& k : spec::table()) {
    const std::string key = k.key;
    const auto dot = key.rfind('.');
    const std::string t = dot == std::string::npos ? "" : key.substr(0, dot);
    if (t != table) {
      out += "\n[" + t + "]\n";
      table = t;
    }
    out += std::string(leaf(key)) + " = ";
    Settings& s = const_cast<Settings&>(settings);  // the accessors only read here
    switch (k.type) {
      case Type::Float: out += toml_float(k.real(s)); break;
      case Type::Int: out += std::to_string(k.get_int(s)); break;
      case Type::Seed: {
        const std::uint64_t v = k.seed(s);
        out += v <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                   ? std::to_string(v)
                   : toml_string(std::to_string(v));
        break;
      }
      case Type::Bool: out += k.flag(s) ? "true" : "false"; break;
      case Type::String: out += toml_string(k.text(s)); break;
      case Type::Enum: {
        const int i = k.get_enum(s);
        out += toml_string(i >= 0 && i < static_cast<int>(k.names.size()) ? k.names[static_cast<std::size_t>(i)]
                                                                           : "unknown");
        break;
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace granular
