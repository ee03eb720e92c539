#pragma once
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "onion/input/key_spec.hpp"
#include "onion/input/options.hpp"

// The input file: one TOML file per run, `[section] key = value`, overridden from the command
// line by `--set section.key=value`. The key registry below is the single source of truth for
// every key: loading, range checks, to_toml and the key table in docs/input.md are all driven by
// it.
namespace onion {

// Every key, grouped by section: the sections of Options, each problem's own after [initial].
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
