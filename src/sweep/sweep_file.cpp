// The sweep file ([sweep], [sweep.set], [sweep.vary]) and the grid of runs it describes.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml.hpp>

#include "../input/input_text.hpp"
#include "../setup/key_values.hpp"
#include "onion/sweep/sweep.hpp"

namespace onion::sweep {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Messages: one line, "file:line: [where] key = value: what is allowed", as for input files.

using input_text::fail;

std::string line_of(const std::string& file, const toml::value& value) {
  return fmt::format("{}:{}", file, value.location().line());
}

// The value as the user wrote it.
std::string source_text(const toml::value& value) {
  const toml::source_location where = value.location();
  const std::string& line = where.line_str();
  const std::size_t begin = where.column() - 1;
  if (begin >= line.size()) return "...";
  std::string text = line.substr(begin, where.region());
  if (text.size() < where.region()) text += " ...";  // a value spanning lines
  return text;
}

// ---------------------------------------------------------------------------------------------
// Reading the file

toml::value parse_file(const fs::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    fail(fmt::format("cannot open sweep file '{}': {}", name,
                     fs::exists(file, ec) ? "not a regular file" : "no such file"));
  std::ifstream in(file, std::ios::binary);
  std::ostringstream whole;
  whole << in.rdbuf();
  if (!in) fail(fmt::format("cannot read sweep file '{}'", name));
  return input_text::parse_document(whole.str(), name);
}

using Entry = std::pair<std::string, const toml::value*>;

bool before_in_file(const Entry& a, const Entry& b) {
  const auto la = a.second->location();
  const auto lb = b.second->location();
  return std::pair(la.line(), la.column()) < std::pair(lb.line(), lb.column());
}

// toml11 3.7 keeps tables unordered; the source locations give back the order of the file,
// which is the order of the grid's loops.
std::vector<Entry> in_file_order(const toml::value& table) {
  std::vector<Entry> entries;
  for (const auto& [name, value] : table.as_table()) entries.emplace_back(name, &value);
  std::sort(entries.begin(), entries.end(), before_in_file);
  return entries;
}

// ---------------------------------------------------------------------------------------------
// Keys and values

bool is_range(const toml::value& value) {
  if (!value.is_table()) return false;
  for (const char* key : {"from", "to", "step", "log10_from", "log10_to"})
    if (value.as_table().count(key)) return true;
  return false;
}

bool is_section(std::string_view name) {
  const auto& keys = key_registry();
  return std::any_of(keys.begin(), keys.end(), [&](const KeySpec& k) { return k.section == name; });
}

// The entries of [sweep.vary] or [sweep.set] as "section.key" and value, in file order. A key
// may be written quoted ("peak.z_c" = ...), dotted (peak.z_c = ..., which TOML makes a table
// peak) or under its own header ([sweep.vary.peak]).
std::vector<Entry> input_keys(const std::string& file, const toml::value& table,
                              const std::string& where) {
  std::vector<Entry> leaves;
  for (const auto& [name, value] : in_file_order(table)) {
    if (name.find('.') != std::string::npos) {
      leaves.emplace_back(name, value);
    } else if (value->is_table() && !is_range(*value) && is_section(name)) {
      for (const auto& [key, inner] : in_file_order(*value))
        leaves.emplace_back(name + "." + key, inner);
    } else {
      fail(fmt::format("{}: [{}] {}: expected an input key \"section.key\", e.g. \"peak.z_c\"",
                       line_of(file, *value), where, name));
    }
  }
  std::sort(leaves.begin(), leaves.end(), before_in_file);
  return leaves;
}

const KeySpec& input_key(const std::string& file, const Entry& entry, const std::string& where) {
  const auto& [name, value] = entry;
  const auto dot = name.find('.');
  if (const KeySpec* spec = find_key(name.substr(0, dot), name.substr(dot + 1))) return *spec;
  fail(fmt::format("{}: [{}] {}: unknown input key; `onion keys` lists them", line_of(file, *value),
                   where, name));
}

// The value as the key's kind; relative paths are resolved against `base`, the sweep file's
// folder, as the input file's own paths are against its folder. Canonically: a run resolves
// the relative path it is given against its working folder, which the kernel reports with
// symbolic links resolved, and the sweep must find the same path in the run's /config.
KeyValue key_value(const std::string& label, const KeySpec& key, const toml::value& value,
                   const fs::path& base) {
  std::optional<KeyValue> v = from_toml(value, key.kind);
  if (!v) fail(label + ": " + expected(key));
  if (key.kind == KeyKind::path) {
    const std::string& path = std::get<std::string>(*v);
    if (!path.empty()) v = fs::weakly_canonical(fs::absolute(base / path)).string();
  }
  return *v;
}

// ---------------------------------------------------------------------------------------------
// Ranges

// from + k step, for k = 0, 1, ... while the value stays within `to` up to rounding (a step
// of 0.1 reaches 1.0 from 0.0 although 10 * 0.1 is not 1.0). A double: a tiny step gives more
// values than any integer type holds, and read_range rejects that before any conversion.
double range_count(double from, double to, double step) {
  return std::floor((to - from) / step + 1e-9) + 1.0;
}

// Rounded to 12 significant digits of `scale`, so that from 0 in steps of 0.1 the fourth value
// is 0.3 and not 0.30000000000000004: the nearest double to the decimal, since both the
// rounded integer and the power of ten are exact and one division or product rounds once.
double decimal_round(double x, double scale) {
  if (!(scale > 0.0)) return x;
  const int shift = 11 - static_cast<int>(std::floor(std::log10(scale)));
  if (shift < -22 || shift > 22) return x;  // 10^shift would not be exact
  double power = 1.0;
  for (int k = 0; k < std::abs(shift); ++k) power *= 10.0;
  return shift >= 0 ? std::nearbyint(x * power) / power : std::nearbyint(x / power) * power;
}

struct Range {
  double from, to, step;
  bool log10;
};

double range_number(const std::string& label, const toml::value& table, const char* key) {
  const toml::value& v = table.as_table().at(key);
  if (v.is_integer()) return static_cast<double>(v.as_integer());
  if (!v.is_floating() || !std::isfinite(v.as_floating()))
    fail(fmt::format("{}: {} must be a finite number", label, key));
  return v.as_floating();
}

Range read_range(const std::string& label, const toml::value& table) {
  std::set<std::string> keys;
  for (const auto& [key, value] : table.as_table()) keys.insert(key);
  const bool log10 = keys.count("log10_from") > 0;
  const std::set<std::string> wanted = log10
                                           ? std::set<std::string>{"log10_from", "log10_to", "step"}
                                           : std::set<std::string>{"from", "to", "step"};
  if (keys != wanted)
    fail(label +
         ": a range is { from = a, to = b, step = s } or { log10_from = a, log10_to = b, "
         "step = s } (values 10^x)");
  Range r{range_number(label, table, log10 ? "log10_from" : "from"),
          range_number(label, table, log10 ? "log10_to" : "to"), range_number(label, table, "step"),
          log10};
  if (r.step == 0.0 || (r.to - r.from) / r.step < -1e-9)
    fail(fmt::format("{}: {} = {} is not reached from {} in steps of {}", label,
                     log10 ? "log10_to" : "to", r.to, r.from, r.step));
  if (const double n = range_count(r.from, r.to, r.step); !(n <= static_cast<double>(max_runs)))
    fail(fmt::format("{}: {:.3g} values; at most {}", label, n, max_runs));
  return r;
}

std::vector<KeyValue> real_range(const Range& r) {
  const auto n = static_cast<std::size_t>(range_count(r.from, r.to, r.step));
  const double scale = std::max(std::abs(r.from), std::abs(r.to));
  std::vector<KeyValue> values;
  for (std::size_t k = 0; k < n; ++k) {
    const double exact = r.from + static_cast<double>(k) * r.step;
    // The last value is the end point as written if it lands there up to rounding.
    const bool end = k + 1 == n && std::abs(exact - r.to) <= 1e-9 * std::abs(r.step);
    const double x = end ? r.to : decimal_round(exact, scale);
    values.emplace_back(r.log10 ? std::pow(10.0, x) : x);
  }
  return values;
}

// Integer keys take linear ranges of integers only: rounding would make a log10 range of
// shell numbers a list of surprises, which an explicit list states better. The count is
// already checked (read_range); integers within 2^53 are exact as the doubles of `r`.
std::vector<KeyValue> integer_range(const std::string& label, const KeySpec& key,
                                    const toml::value& table, const Range& r) {
  bool integers = !r.log10;
  for (const char* k : {"from", "to", "step"})
    integers = integers && table.as_table().at(k).is_integer();
  if (!integers)
    fail(
        fmt::format("{}: [{}] {} is an integer: a range of it needs integer from, to and step "
                    "(no log10); or list its values",
                    label, key.section, key.name));
  constexpr double exact = 9007199254740992.0;  // 2^53
  if (std::max({std::abs(r.from), std::abs(r.to), std::abs(r.step)}) >= exact)
    fail(label + ": from, to and step must be below 2^53 in magnitude");
  const auto from = static_cast<long>(r.from), step = static_cast<long>(r.step);
  const auto n = static_cast<long>(range_count(r.from, r.to, r.step));
  std::vector<KeyValue> values;
  for (long k = 0; k < n; ++k) values.emplace_back(from + k * step);
  return values;
}

std::vector<KeyValue> axis_values(const std::string& file, const KeySpec& key,
                                  const toml::value& value, const fs::path& base) {
  const std::string label = fmt::format("{}: [sweep.vary] {} = {}", line_of(file, value),
                                        dotted_name(key), source_text(value));
  std::vector<KeyValue> values;
  if (value.is_array()) {
    for (const toml::value& item : value.as_array())
      values.push_back(
          key_value(fmt::format("{}: [sweep.vary] {} = [..., {}, ...]", line_of(file, item),
                                dotted_name(key), source_text(item)),
                    key, item, base));
    if (values.empty()) fail(label + ": needs at least one value");
    return values;
  }
  if (!is_range(value))
    fail(label +
         ": expected a list [a, b, ...] or a range { from = a, to = b, step = s } or "
         "{ log10_from = a, log10_to = b, step = s }");
  const Range r = read_range(label, value);
  if (key.kind == KeyKind::real) return real_range(r);
  if (key.kind == KeyKind::integer) return integer_range(label, key, value, r);
  fail(fmt::format("{}: a range needs a numeric key; list the values of [{}] {}", label,
                   key.section, key.name));
}

// ---------------------------------------------------------------------------------------------
// [sweep]

void read_vary(SweepFile& sweep, const toml::value& table, std::set<const KeySpec*>& seen) {
  const std::string file = sweep.file.string();
  for (const Entry& entry : input_keys(file, table, "sweep.vary")) {
    const KeySpec& key = input_key(file, entry, "sweep.vary");
    if (!seen.insert(&key).second)
      fail(fmt::format("{}: [sweep.vary] {}: given twice (or also in [sweep.set])",
                       line_of(file, *entry.second), dotted_name(key)));
    sweep.axes.push_back({&key, axis_values(file, key, *entry.second, sweep.file.parent_path()),
                          line_of(file, *entry.second)});
  }
}

void read_set(SweepFile& sweep, const toml::value& table, std::set<const KeySpec*>& seen) {
  const std::string file = sweep.file.string();
  for (const Entry& entry : input_keys(file, table, "sweep.set")) {
    const KeySpec& key = input_key(file, entry, "sweep.set");
    const std::string at = line_of(file, *entry.second);
    if (!seen.insert(&key).second)
      fail(fmt::format("{}: [sweep.set] {}: given twice (or also in [sweep.vary])", at,
                       dotted_name(key)));
    const std::string label =
        fmt::format("{}: [sweep.set] {} = {}", at, dotted_name(key), source_text(*entry.second));
    sweep.fixed.push_back(
        {&key, key_value(label, key, *entry.second, sweep.file.parent_path()), at});
  }
}

std::string sweep_string(const std::string& file, const toml::value& value, const char* key) {
  if (!value.is_string() || value.as_string().str.empty())
    fail(fmt::format("{}: [sweep] {} = {}: expected a path (a non-empty string)",
                     line_of(file, value), key, source_text(value)));
  return value.as_string().str;
}

unsigned sweep_jobs(const std::string& file, const toml::value& value) {
  constexpr long most = 4096;
  if (!value.is_integer() || value.as_integer() < 1 || value.as_integer() > most)
    fail(fmt::format("{}: [sweep] jobs = {}: must be an integer in [1, {}]", line_of(file, value),
                     source_text(value), most));
  return static_cast<unsigned>(value.as_integer());
}

// A value as it reads in a run's name: {:g} gives six significant digits, enough to read (the
// index keeps names unique), and a path its file name.
std::string name_text(const KeySpec& key, const KeyValue& value) {
  if (key.kind == KeyKind::path) return fs::path(std::get<std::string>(value)).filename().string();
  return std::visit(
      [](const auto& x) -> std::string {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, double>)
          return fmt::format("{:g}", x);
        else
          return fmt::format("{}", x);
      },
      value);
}

}  // namespace

std::string dotted_name(const KeySpec& spec) {
  return fmt::format("{}.{}", spec.section, spec.name);
}

SweepFile read_sweep_file(const fs::path& file) {
  SweepFile sweep;
  sweep.file = file;
  const std::string name = file.string();
  const fs::path folder = file.parent_path();
  const toml::value root = parse_file(file);
  for (const auto& [section, body] : in_file_order(root))
    if (section != "sweep" || !body->is_table())
      fail(fmt::format(
          "{}: {} [{}]: a sweep file has one table, [sweep] (with [sweep.vary] and "
          "[sweep.set])",
          line_of(name, *body), body->is_table() ? "unknown section" : "unknown key", section));
  if (!root.contains("sweep"))
    fail(name + ": no [sweep] table: a sweep file needs [sweep] input and [sweep.vary]");

  std::optional<fs::path> out;
  std::optional<unsigned> jobs;
  const toml::value* input_value = nullptr;
  std::set<const KeySpec*> seen;
  for (const auto& [key, value] : in_file_order(root.at("sweep"))) {
    if (key == "input") {
      sweep.input = folder / sweep_string(name, *value, "input");
      input_value = value;
    } else if (key == "out") {
      out = folder / sweep_string(name, *value, "out");
    } else if (key == "jobs") {
      jobs = sweep_jobs(name, *value);
    } else if (key == "vary" || key == "set") {
      if (!value->is_table())
        fail(fmt::format("{}: [sweep] {} = {}: expected a table of input keys, [sweep.{}]",
                         line_of(name, *value), key, source_text(*value), key));
      (key == "vary" ? read_vary : read_set)(sweep, *value, seen);
    } else {
      fail(
          fmt::format("{}: unknown key [sweep] {}; [sweep] has input, out, jobs and the tables "
                      "vary and set",
                      line_of(name, *value), key));
    }
  }
  if (sweep.input.empty())
    fail(name + ": [sweep] input is missing: the run input file to vary (relative to this file)");
  std::error_code ec;
  if (!fs::is_regular_file(sweep.input, ec))
    fail(fmt::format("{}: [sweep] input = {}: no such file{}", line_of(name, *input_value),
                     source_text(*input_value),
                     folder.empty() ? "" : fmt::format(" ({})", sweep.input.string())));
  sweep.out = out ? *out : folder / file.stem();
  sweep.jobs = jobs ? *jobs : std::max(1u, std::thread::hardware_concurrency());
  return sweep;
}

std::vector<Run> expand_grid(const SweepFile& sweep) {
  std::size_t count = 1;
  for (const Axis& axis : sweep.axes) {
    count *= axis.values.size();
    if (count > max_runs)
      fail(fmt::format("{}: the grid has more than {} runs", sweep.file.string(), max_runs));
  }
  std::vector<Run> runs(count);
  for (std::size_t i = 0; i < count; ++i) {
    Run& run = runs[i];
    run.index = i;
    run.settings = sweep.fixed;
    // The last axis varies fastest: index i read as a number whose digits are the axes.
    std::size_t rest = i;
    run.values.resize(sweep.axes.size());
    for (std::size_t a = sweep.axes.size(); a-- > 0;) {
      const Axis& axis = sweep.axes[a];
      run.values[a] = axis.values[rest % axis.values.size()];
      rest /= axis.values.size();
    }
    for (std::size_t a = 0; a < sweep.axes.size(); ++a)
      run.settings.push_back({sweep.axes[a].spec, run.values[a], sweep.axes[a].where});
    run.name = run_name(i, count, sweep.axes, run.values);
  }
  return runs;
}

std::string run_name(std::size_t index, std::size_t count, const std::vector<Axis>& axes,
                     const std::vector<KeyValue>& values) {
  const std::size_t width =
      std::max<std::size_t>(4, fmt::format("{}", count > 0 ? count - 1 : 0).size());
  std::string name = fmt::format("{:0{}}", index, width);
  for (std::size_t a = 0; a < axes.size(); ++a) {
    name += fmt::format("_{}={}", dotted_name(*axes[a].spec), name_text(*axes[a].spec, values[a]));
  }
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) &&
        std::string_view("._+-=").find(c) == std::string_view::npos)
      c = '-';
  // Far below the 255 bytes of a file name, whatever the values.
  constexpr std::size_t longest = 200;
  if (name.size() > longest) name.resize(longest);
  return name;
}

std::string override_text(const Setting& setting, const fs::path& base) {
  KeyValue value = setting.value;
  if (setting.spec->kind == KeyKind::path && !base.empty()) {
    const std::string& path = std::get<std::string>(value);
    std::error_code ec;
    const fs::path relative = fs::relative(path, base, ec);
    if (!path.empty() && !ec && !relative.empty()) value = relative.string();
  }
  return fmt::format("{}={}", dotted_name(*setting.spec), format_key_value(value));
}

}  // namespace onion::sweep
