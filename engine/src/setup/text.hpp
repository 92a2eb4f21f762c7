// Text helpers the readers share: trimming, case, quoting a field for a message,
// a whole-field number, and the edit distance behind "did you mean".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace granular::text {

std::string_view trim(std::string_view s);
std::string lower(std::string_view s);
// A field as messages quote it: at most 40 bytes, and every byte that is not
// printable ASCII as \xNN, so a binary file's bytes never reach the terminal raw.
std::string quoted(std::string_view v);
// A decimal number, the whole field; a leading '+' is allowed. A magnitude beyond
// double gives +-HUGE_VAL (for the caller to refuse as not finite).
bool parse_number(std::string_view text, double& out);
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace granular::text
