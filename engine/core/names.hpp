#pragma once
// Enums whose values have names in files and reports. Each such enum has one table of
// (value, name) pairs; the name of a value and the value of a name are both read from it, so
// that a name is spelled in one place.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace olp {

template <class E, std::size_t N>
using NameTable = std::array<std::pair<E, std::string_view>, N>;

/// The name `table` gives `value` ("" when it has none: a table missing a value).
template <class E, std::size_t N>
constexpr std::string_view nameIn(const NameTable<E, N>& table, E value) {
  for (const auto& [v, n] : table)
    if (v == value) return n;
  return {};
}

/// The value `table` names `name`; nullopt for a name it does not have.
template <class E, std::size_t N>
constexpr std::optional<E> valueIn(const NameTable<E, N>& table, std::string_view name) {
  for (const auto& [v, n] : table)
    if (n == name) return v;
  return std::nullopt;
}

/// Whether `table` lists each of the values 0 .. N-1 once, and no name twice (checked where each
/// table is defined, so that a table missing or repeating an entry does not compile).
template <class E, std::size_t N>
constexpr bool distinctNames(const NameTable<E, N>& table) {
  for (std::size_t i = 0; i < N; ++i) {
    const auto v = static_cast<long long>(table[i].first);
    if (v < 0 || v >= static_cast<long long>(N)) return false;
    for (std::size_t j = i + 1; j < N; ++j)
      if (table[i].first == table[j].first || table[i].second == table[j].second) return false;
  }
  return true;
}

}  // namespace olp
