// A guard in front of the TOML parser: keys nested deeper than any scene needs,
// and text the parser mishandles.
//
// Design note. toml++ (3.3, Debian 12) descends recursively into dotted keys
// (`a.b.c = 1`, `[t.u.v]`, keys inside inline tables), one stack frame per part,
// with no limit of its own; an 80 KB line of 40,000 parts overflows the stack and
// the program dies of SIGSEGV before any message. (Nested arrays and inline tables
// are bounded by the library itself, TOML_MAX_NESTED_VALUES = 256, and give its
// ordinary syntax error.) No scene key has more than three parts
// (protocol.fire.n_min), so the text is scanned first and a key of more than
// kMaxKeyParts parts is refused with its line: the scan reads strings and comments
// the way TOML does, so a dot inside "a.b" or after # is not a key's. It also
// refuses text that is not ASCII outside strings and comments, which TOML 1.0
// does not allow there and on which toml++ reaches undefined behaviour (UBSan:
// "unreachable" in its Unicode tables, input `afÑ`).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace granular {

inline constexpr int kMaxKeyParts = 16;

// "SOURCE:LINE: a key of more than 16 parts ..." for the first key with more
// than kMaxKeyParts parts (or the first character that is not ASCII outside
// strings and comments), or nothing.
std::optional<std::string> toml_guard_problem(std::string_view toml_text, const std::string& source);

}  // namespace granular
