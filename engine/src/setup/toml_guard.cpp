#include "granular/toml_guard.hpp"

#include <cctype>
#include <fmt/format.h>

namespace granular {
namespace {

// A bare run of key or value characters (letters, digits, _ - + : .): a number's
// single dot (1.5, 1e-3, 07:32:00.999) is not a key separator.
int key_dots_in_token(std::string_view t) {
  int dots = 0;
  for (char c : t) dots += c == '.';
  if (dots == 1 && !t.empty() && (std::isdigit(static_cast<unsigned char>(t.front())) || t.front() == '+' ||
                                  t.front() == '-'))
    return 0;
  return dots;
}

}  // namespace

std::optional<std::string> toml_guard_problem(std::string_view s, const std::string& source) {
  // A key is what lies between two of = , { } [ ] or a line's ends; its parts are
  // separated by dots outside quotes.
  int line = 1, parts = 1, key_line = 1;
  std::size_t i = 0;
  const std::size_t n = s.size();
  auto problem = [&]() -> std::optional<std::string> {
    return fmt::format(
        "{}:{}: a key of more than {} parts: scene keys have at most 3 (table.key or protocol.fire.key), and "
        "the TOML reader is not given deeper ones (fix that line)",
        source, key_line, kMaxKeyParts);
  };
  auto end_key = [&]() {
    parts = 1;
    key_line = line;
  };
  while (i < n) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      end_key();
      ++i;
    } else if (c == '#') {  // a comment runs to the end of the line
      while (i < n && s[i] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const bool basic = c == '"';
      const bool multi = i + 2 < n && s[i + 1] == c && s[i + 2] == c;
      i += multi ? 3 : 1;
      while (i < n) {
        if (basic && s[i] == '\\') {
          i += 2;
          continue;
        }
        if (s[i] == '\n') {
          if (!multi) break;  // an unterminated string: the parser names it
          ++line;
        }
        if (s[i] == c && (!multi || (i + 2 < n && s[i + 1] == c && s[i + 2] == c))) {
          i += multi ? 3 : 1;
          break;
        }
        ++i;
      }
    } else if (c == '=' || c == ',' || c == '{' || c == '}' || c == '[' || c == ']') {
      end_key();
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {  // \f and \v too: the token loop stops at them
      ++i;
    } else {
      std::size_t j = i;
      while (j < n && !std::isspace(static_cast<unsigned char>(s[j])) && s[j] != '#' && s[j] != '"' &&
             s[j] != '\'' && s[j] != '=' && s[j] != ',' && s[j] != '{' && s[j] != '}' && s[j] != '[' &&
             s[j] != ']') {
        // TOML 1.0 has non-ASCII text only in strings and comments; toml++ 3.3
        // reads it in bare keys as its unreleased Unicode keys, and on input such
        // as `afÑ` its tables reach __builtin_unreachable (UBSan, found by fuzzing).
        if (static_cast<unsigned char>(s[j]) >= 0x80)
          return fmt::format("{}:{}: a character that is not ASCII outside a quoted string: TOML keys and values "
                             "are ASCII unless quoted (write \"...\" around the text, or fix that line)",
                             source, line);
        ++j;
      }
      parts += key_dots_in_token(s.substr(i, j - i));
      if (parts > kMaxKeyParts) return problem();
      i = j;
    }
  }
  return std::nullopt;
}

}  // namespace granular
