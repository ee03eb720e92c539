#pragma once
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "onion/setup/options.hpp"

// The input file: one TOML file per run, `[section] key = value`, overridden from the command
// line by `--set section.key=value`. The key registry below is the single source of truth for
// every key: loading, range checks, to_toml and the README's key table are all driven by it.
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

  KeyValue default_value() const { return get(Options{}); }
};

// Every key, grouped by section, in the order of the sections in Options.
const std::vector<KeySpec>& key_registry();

// nullptr when there is no such key.
const KeySpec* find_key(std::string_view section, std::string_view name);

// Whether a key can change the result of a run. A restart may change only the others: when to
// stop (run.t_end, run.max_steps), the name and the [output] keys.
bool changes_physics(const KeySpec& key);

// "[section] key = a (checkpoint: b)" for every physics key whose values differ.
std::vector<std::string> physics_differences(const Options& checkpoint, const Options& requested);

// The value as TOML text: reals always carry a '.' or an exponent, strings are quoted.
std::string format_key_value(const KeyValue& value);

// What a key accepts, e.g. "> 1", "in [0, 5)", "one of free, pressure", "any".
std::string describe_allowed(const KeySpec& key);

// Reads `file`, then applies each override ("section.key=value", value in TOML syntax; a bare
// word is taken as a string for string keys), then validate_options. Throws InputError with a
// one-line message naming the file (and line), the key, the value and what is allowed.
Options load_options(const std::filesystem::path& file,
                     const std::vector<std::string>& overrides = {});

// The defaults with the overrides applied (paths relative to the working directory), then
// validate_options: for subcommands that take no input file.
Options default_options(const std::vector<std::string>& overrides = {});

// Range of every key and consistency between keys, for Options however they were made.
void validate_options(const Options& options);

// Every key with its value and unit, grouped by section; load_options of it gives back the
// same Options.
std::string to_toml(const Options& options);

// A markdown table of every key: section, key, meaning, unit, default, allowed values.
std::string key_table_markdown();

}  // namespace onion
