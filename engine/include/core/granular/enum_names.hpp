// The names of an enum's values, listed once per enum (EnumName tables): the
// scene file's words, labels for people, and the lookups every reader and
// message uses. In the core layer so that the core's own enum (DampingVelocity)
// has its table beside it; settings.hpp holds the others.
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <type_traits>

namespace granular {

template <class E>
struct EnumName {
  E value;
  const char* name;   // in scene files, e.g. "dashpot-fire"
  const char* label;  // for people, e.g. "dashpot then FIRE"
};

template <class E>
inline constexpr std::span<const EnumName<E>> enum_names{};

template <class E>
concept NamedEnum = std::is_enum_v<E> && !enum_names<E>.empty();

// The scene file's word for a value; "unknown" for a value outside the table.
template <NamedEnum E>
constexpr const char* to_string(E value) {
  for (const EnumName<E>& n : enum_names<E>)
    if (n.value == value) return n.name;
  return "unknown";
}

// The label for people; "unknown" for a value outside the table.
template <NamedEnum E>
constexpr const char* label_of(E value) {
  for (const EnumName<E>& n : enum_names<E>)
    if (n.value == value) return n.label;
  return "unknown";
}

// The value a scene file's word names, if any.
template <NamedEnum E>
constexpr std::optional<E> enum_from_name(std::string_view name) {
  for (const EnumName<E>& n : enum_names<E>)
    if (name == n.name) return n.value;
  return std::nullopt;
}

// Whether an integer (a checkpoint's, a cast's) is one of the enum's values.
template <NamedEnum E>
constexpr bool is_enum_value(long long v) {
  for (const EnumName<E>& n : enum_names<E>)
    if (static_cast<long long>(n.value) == v) return true;
  return false;
}

}  // namespace granular
