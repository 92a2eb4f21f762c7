#include "user_text.hpp"

#include <fmt/format.h>

namespace granular {
namespace {
bool is_control(unsigned char c) { return c < 0x20 || c == 0x7f; }
}  // namespace

std::optional<std::size_t> control_character_at(std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i)
    if (is_control(static_cast<unsigned char>(text[i]))) return i;
  return std::nullopt;
}

std::string escape_control_characters(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (is_control(c))
      out += fmt::format("\\x{:02x}", static_cast<unsigned>(c));
    else
      out += ch;
  }
  return out;
}

std::string control_character_name(unsigned char c) {
  const char* what = c == '\n'   ? "a line break"
                     : c == '\r' ? "a carriage return"
                     : c == '\t' ? "a tab"
                     : c == 0    ? "a NUL byte"
                     : c == 0x7f ? "DEL"
                                 : "a control character";
  return fmt::format("U+{:04X}, {}", static_cast<unsigned>(c), what);
}

}  // namespace granular
