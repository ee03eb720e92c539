#pragma once
#include <functional>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "onion/core/enum_names.hpp"
#include "onion/input/options.hpp"

// One input key: its section and name, kind, allowed values, unit, the paper's symbol, its
// meaning, and how it reads and writes its field of Options. The registry of every key
// (setup/config.hpp) is made of these; each problem (problems/) declares its own section's.
namespace onion {

using KeyValue = std::variant<bool, long, double, std::string>;

enum class KeyKind {
  real,     // TOML float or integer
  integer,  // TOML integer only
  boolean,
  string,
  choice,  // a string from a fixed list
  path,    // a string naming a file; relative paths resolve against the input file's folder
};

struct Bound {
  double value;
  bool inclusive;
};

// What a key accepts beyond its kind: a numeric range (either end may be open) or a list of
// choices.
struct Allowed {
  std::optional<Bound> lower;
  std::optional<Bound> upper;
  std::vector<std::string_view> choices;
};

struct KeySpec {
  std::string_view section;
  std::string_view name;
  KeyKind kind;
  Allowed allowed;
  std::string_view unit;     // "code time", "cm", "K", "-" for dimensionless
  std::string_view symbol;   // the paper's symbol and equation, "" where there is none
  std::string_view meaning;  // one line
  std::function<KeyValue(const Options&)> get;
  std::function<void(Options&, const KeyValue&)> set;

  [[nodiscard]] KeyValue default_value() const { return get(Options{}); }
};

namespace keys {

constexpr Bound incl(double x) {
  return {x, true};
}
constexpr Bound excl(double x) {
  return {x, false};
}

inline Allowed anything() {
  return {};
}
inline Allowed above(double x) {
  return {excl(x), std::nullopt, {}};
}
inline Allowed at_least(double x) {
  return {incl(x), std::nullopt, {}};
}
inline Allowed between(Bound lower, Bound upper) {
  return {lower, upper, {}};
}
inline Allowed one_of(std::vector<std::string_view> choices) {
  return {std::nullopt, std::nullopt, std::move(choices)};
}

template <class T>
KeyKind kind_of(const Allowed& allowed) {
  if constexpr (std::is_same_v<T, double>) {
    return KeyKind::real;
  } else if constexpr (std::is_same_v<T, long>) {
    return KeyKind::integer;
  } else if constexpr (std::is_same_v<T, bool>) {
    return KeyKind::boolean;
  } else {
    static_assert(std::is_same_v<T, std::string>, "a key is a double, long, bool or string");
    return allowed.choices.empty() ? KeyKind::string : KeyKind::choice;
  }
}

// Shortest text that reads back to the same double; TOML reads "1" as an integer, so a real
// without a fraction or an exponent gets ".0" ("inf" and "nan" need none).
inline std::string format_real(double x) {
  std::string text = fmt::format("{}", x);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

// The keys of one TOML section, bound to one group of Options: a member of Options, or (a
// problem's section) the problem's own inputs in Options::problems.
template <class Group>
struct Section {
  std::string_view name;
  const Group& (*read)(const Options&);
  Group& (*write)(Options&);

  template <class T>
  KeySpec key(T Group::*field, std::string_view key_name, Allowed allowed, std::string_view unit,
              std::string_view symbol, std::string_view meaning) const {
    const KeyKind kind = kind_of<T>(allowed);
    return {name,
            key_name,
            kind,
            std::move(allowed),
            unit,
            symbol,
            meaning,
            [r = read, field](const Options& o) { return KeyValue{r(o).*field}; },
            [w = write, field](Options& o, const KeyValue& v) { w(o).*field = std::get<T>(v); }};
  }

  // A choice among the values of an enumeration, written in TOML as their names; `onion keys`
  // lists them in the enumeration's order.
  template <class Enum, std::size_t N>
  KeySpec choice(Enum Group::*field, std::string_view key_name, const EnumNames<Enum, N>& names,
                 std::string_view unit, std::string_view symbol, std::string_view meaning) const {
    return enum_key(field, key_name, names, {names.names.begin(), names.names.end()}, unit, symbol,
                    meaning);
  }
  // The same, listing the values in the order of `listed`.
  template <class Enum, std::size_t N>
  KeySpec choice(Enum Group::*field, std::string_view key_name, const EnumNames<Enum, N>& names,
                 std::initializer_list<Enum> listed, std::string_view unit, std::string_view symbol,
                 std::string_view meaning) const {
    std::vector<std::string_view> choices;
    for (const Enum value : listed) choices.push_back(names[value]);
    return enum_key(field, key_name, names, std::move(choices), unit, symbol, meaning);
  }

  KeySpec path(std::string Group::*field, std::string_view key_name,
               std::string_view meaning) const {
    KeySpec spec = key(field, key_name, anything(), "-", "", meaning);
    spec.kind = KeyKind::path;
    return spec;
  }

 private:
  // The value is checked against the choices before set() sees it (setup/config.cpp), so a
  // name that is none of them is a caller's mistake.
  template <class Enum, std::size_t N>
  KeySpec enum_key(Enum Group::*field, std::string_view key_name, const EnumNames<Enum, N>& names,
                   std::vector<std::string_view> choices, std::string_view unit,
                   std::string_view symbol, std::string_view meaning) const {
    return {name,
            key_name,
            KeyKind::choice,
            one_of(std::move(choices)),
            unit,
            symbol,
            meaning,
            [r = read, field, names](const Options& o) {
              return KeyValue{std::string(names[r(o).*field])};
            },
            [w = write, field, names, section = name, key_name](Options& o, const KeyValue& v) {
              const std::string& text = std::get<std::string>(v);
              const std::optional<Enum> value = names.find(text);
              if (!value)
                throw std::invalid_argument(
                    fmt::format("[{}] {} = \"{}\": not a choice", section, key_name, text));
              w(o).*field = *value;
            }};
  }
};

// [name], the group Options::*member.
template <auto Member>
auto options_section(std::string_view name) {
  using Group = std::remove_reference_t<decltype(std::declval<Options&>().*Member)>;
  return Section<Group>{name, [](const Options& o) -> const Group& { return o.*Member; },
                        [](Options& o) -> Group& { return o.*Member; }};
}

// [name], a problem's own inputs.
template <class Inputs>
Section<Inputs> problem_section(std::string_view name) {
  return {name, [](const Options& o) -> const Inputs& { return o.problem<Inputs>(); },
          [](Options& o) -> Inputs& { return o.problem<Inputs>(); }};
}

}  // namespace keys
}  // namespace onion
