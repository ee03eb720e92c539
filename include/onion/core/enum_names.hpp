#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace onion {

// The names of the values 0, 1, ..., N-1 of an enumeration, in that order: the one place each
// name is written. An input key choosing among them (input/key_spec.hpp, Section::choice) takes
// its choices from here, and messages and outputs print them from here.
template <class Enum, std::size_t N>
struct EnumNames {
  std::array<std::string_view, N> names;

  [[nodiscard]] constexpr std::string_view operator[](Enum value) const {
    return names[static_cast<std::size_t>(value)];
  }
  // The value called `name`; nothing if no value is.
  [[nodiscard]] constexpr std::optional<Enum> find(std::string_view name) const {
    for (std::size_t k = 0; k < N; ++k)
      if (names[k] == name) return static_cast<Enum>(k);
    return std::nullopt;
  }
};

}  // namespace onion
