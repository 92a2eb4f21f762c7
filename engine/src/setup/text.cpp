#include "text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <system_error>
#include <vector>

namespace granular::text {

std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string quoted(std::string_view v) {
  std::string s;
  for (const char ch : v.substr(0, 40)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) s.push_back(ch);
    else s += fmt::format("\\x{:02x}", c);
  }
  if (v.size() > 40) s += "...";
  return "'" + s + "'";
}

bool parse_number(std::string_view text, double& out) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+' || text.front() == ' ') return false;
  const char* end = text.data() + text.size();
  auto res = std::from_chars(text.data(), end, out, std::chars_format::general);
  // out of range: a magnitude beyond double (1e999) is not a finite number either
  if (res.ec == std::errc::result_out_of_range && res.ptr == end) {
    // Beyond double (1e999) or below its smallest subnormal (1e-999): strtod gives
    // +-HUGE_VAL (refused later as not finite) or the underflowed value.
    out = std::strtod(std::string(text).c_str(), nullptr);
    return true;
  }
  return res.ec == std::errc() && res.ptr == end;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace granular::text
