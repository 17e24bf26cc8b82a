// One name table per enum. Every place that turns an enum into text or text into an enum (the
// scenario loader, run overrides, bench suites, results, plots, the CLI's allowed values) reads
// the table declared next to the enum, so a new value is added in one place.
//
//   template <> struct EnumNames<swarm::DelayMode> {
//     static constexpr std::array table{NamedValue{swarm::DelayMode::kNone, "none"}, ...};
//   };
//   enumName(DelayMode::kCdd) == "cdd"; parseEnum<DelayMode>("all") == kAll; enumNames<DelayMode>()
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmplan {

template <typename E>
struct NamedValue {
  E value;
  std::string_view name;
};
// Clang before 17 does not deduce aggregate template arguments (C++20 P1816): spell it out.
template <typename E>
NamedValue(E, const char*) -> NamedValue<E>;

/// Specialized next to each enum with `static constexpr std::array<NamedValue<E>, N> table`.
template <typename E>
struct EnumNames;

/// The name of `value` ("?" for a value missing from the table, which a test rules out).
template <typename E>
constexpr std::string_view enumName(E value) {
  for (const auto& nv : EnumNames<E>::table) {
    if (nv.value == value) return nv.name;
  }
  return "?";
}

/// The value named `text`, or nothing.
template <typename E>
constexpr std::optional<E> parseEnum(std::string_view text) {
  for (const auto& nv : EnumNames<E>::table) {
    if (nv.name == text) return nv.value;
  }
  return std::nullopt;
}

/// Every name, in table order (the order results and plots list them in).
template <typename E>
std::vector<std::string> enumNames() {
  std::vector<std::string> names;
  for (const auto& nv : EnumNames<E>::table) names.emplace_back(nv.name);
  return names;
}

/// "none, all, cdd": the allowed values in error messages.
template <typename E>
std::string enumNamesJoined() {
  std::string out;
  for (const auto& nv : EnumNames<E>::table) {
    if (!out.empty()) out += ", ";
    out += nv.name;
  }
  return out;
}

/// Position of `value` in the table (for ordering rows and choosing colours).
template <typename E>
constexpr int enumIndex(E value) {
  int i = 0;
  for (const auto& nv : EnumNames<E>::table) {
    if (nv.value == value) return i;
    ++i;
  }
  return static_cast<int>(EnumNames<E>::table.size());
}

}  // namespace swarmplan
