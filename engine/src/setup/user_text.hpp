// Text a user gave (a scene's name, a path) on its way into messages and into
// files that other programs read. A control character there (a byte below 0x20,
// or DEL) ends a line, and in a script a line is a command: the scene reader
// refuses them in every text key, and writers escape what reaches them anyway.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace granular {

// The offset of the first byte below 0x20 or equal to 0x7f, or none.
std::optional<std::size_t> control_character_at(std::string_view text);

// The text with each such byte written as \xNN; other bytes (UTF-8 included) as
// they are, so plain text comes back unchanged.
std::string escape_control_characters(std::string_view text);

// "U+000A, a line break": what a message calls the byte.
std::string control_character_name(unsigned char c);

}  // namespace granular
