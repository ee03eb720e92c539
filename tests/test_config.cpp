#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <doctest/doctest.h>

#include <unistd.h>
#include "scratch_dir.hpp"

#include "onion/core/error.hpp"
#include "onion/problems/polytrope.hpp"
#include "onion/problems/table.hpp"
#include "onion/setup/config.hpp"

using namespace onion;
namespace fs = std::filesystem;

namespace {

// A folder of its own per test, so that parallel runs do not share files.
class TempDir : public onion::testing::ScratchDir {
 public:
  TempDir() : ScratchDir("config", "input.toml") {}
};

// The message of the InputError that loading throws; "" when it loads.
std::string load_error(const fs::path& file, const std::vector<std::string>& overrides = {}) {
  try {
    load_options(file, overrides);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

std::string error_for(std::string_view text, const std::vector<std::string>& overrides = {}) {
  const TempDir dir;
  return load_error(dir.write(text), overrides);
}

void check_message(const std::string& message, std::initializer_list<std::string_view> parts) {
  CHECK_MESSAGE(!message.empty(), "no InputError was thrown");
  CHECK_MESSAGE(message.find('\n') == std::string::npos, message);
  for (const std::string_view part : parts)
    CHECK_MESSAGE(message.find(part) != std::string::npos, message, "\n  lacks: ", part);
}

void check_same_keys(const Options& a, const Options& b) {
  for (const KeySpec& key : key_registry()) {
    INFO("[", key.section, "] ", key.name);
    CHECK(format_key_value(key.get(a)) == format_key_value(key.get(b)));
    CHECK(key.get(a) == key.get(b));
  }
}

}  // namespace

TEST_CASE("the registry is consistent with Options") {
  std::set<std::string> names;
  for (const KeySpec& key : key_registry()) {
    const std::string name = std::string(key.section) + "." + std::string(key.name);
    CHECK_MESSAGE(names.insert(name).second, "duplicate key ", name);
    CHECK(find_key(key.section, key.name) == &key);
    CHECK_FALSE(key.unit.empty());
    CHECK_FALSE(key.meaning.empty());
  }
  CHECK(names.size() == 117);
  CHECK(find_key("scheme", "c_qq") == nullptr);
  // The defaults satisfy their own ranges and each other.
  CHECK_NOTHROW(validate_options(Options{}));
}

TEST_CASE("every key can be set and read back through its binding") {
  Options options;
  const KeySpec& c_q = *find_key("scheme", "c_q");
  c_q.set(options, 2.5);
  CHECK(options.scheme.c_q == 2.5);
  CHECK(std::get<double>(c_q.get(options)) == 2.5);
  CHECK(std::get<long>(find_key("initial", "n_shells")->default_value()) == 500);
  CHECK(find_key("boundary", "outer")->kind == KeyKind::choice);
  CHECK(find_key("table", "file")->kind == KeyKind::path);
  CHECK(describe_allowed(*find_key("polytrope", "index")) == "in (0, 5)");
  CHECK(describe_allowed(*find_key("gas", "gamma")) == "> 1");
  CHECK(describe_allowed(*find_key("initial", "n_shells")) == "in [0, 100000000]");
  CHECK(describe_allowed(*find_key("initial", "profile")) ==
        "one of polytrope, table, tophat, gaussian, peak, noh, sedov");
}

TEST_CASE("an empty file gives the defaults") {
  const TempDir dir;
  const fs::path file = dir.write("");
  const Options options = load_options(file, {});
  check_same_keys(options, Options{});
  CHECK(options.source_file == file.string());
}

TEST_CASE("values from the file, with integers accepted for reals") {
  const TempDir dir;
  const Options options = load_options(dir.write(R"(
[run]
name = "collapse"
gravity = false
[gas]
gamma = 2
[initial]
n_shells = 1000
[boundary]
outer = "pressure"
p_ext = 1e-3
)"));
  CHECK(options.run.name == "collapse");
  CHECK_FALSE(options.run.gravity);
  CHECK(options.gas.gamma == 2.0);
  CHECK(options.initial.n_shells == 1000);
  CHECK(options.boundary.outer == OuterBoundary::pressure);
  CHECK(options.boundary.p_ext == 1e-3);
}

TEST_CASE("a relative table file resolves against the input file's folder") {
  const TempDir dir;
  fs::create_directories(dir.path() / "runs");
  const fs::path file = dir.write(
      "[initial]\nprofile = \"table\"\n[table]\nfile = \"profile.txt\"\n", "runs/input.toml");
  const Options options = load_options(file);
  CHECK(fs::path(options.problem<problems::TableOptions>().file) ==
        fs::absolute(dir.path() / "runs" / "profile.txt"));
}

TEST_CASE("unknown keys and sections name the nearest valid one") {
  SUBCASE("typo within the section") {
    const std::string message = error_for("[scheme]\nc_q = 4\n\nc_qq = 2\n");
    check_message(message, {"input.toml:4: unknown key [scheme] c_qq; did you mean c_q?"});
  }
  SUBCASE("key in the wrong section") {
    check_message(error_for("[gas]\nc_q = 2\n"),
                  {"input.toml:2:", "unknown key [gas] c_q; did you mean [scheme] c_q?"});
  }
  SUBCASE("nothing near: the keys of the section are listed") {
    check_message(error_for("[gas]\nzzzzzz = 2\n"), {"unknown key [gas] zzzzzz; [gas] has gamma"});
  }
  SUBCASE("unknown section") {
    check_message(error_for("[run]\nt_end = 1\n[shceme]\nc_q = 2\n"),
                  {"input.toml:3: unknown section [shceme]; did you mean [scheme]?"});
  }
  SUBCASE("key outside any section") {
    check_message(error_for("gamma = 1.4\n"),
                  {"input.toml:1: key gamma is outside any section; did you mean [gas] gamma?"});
  }
}

TEST_CASE("a value of the wrong kind names the key, the value and the kind expected") {
  check_message(error_for("[run]\nt_end = 1\n[gas]\ngamma = \"fast\"\n"),
                {"input.toml:4: [gas] gamma = \"fast\": expected a real number"});
  check_message(error_for("[initial]\nn_shells = 100.5\n"),
                {"input.toml:2: [initial] n_shells = 100.5: expected an integer"});
  check_message(error_for("[run]\ngravity = 1\n"),
                {"input.toml:2: [run] gravity = 1: expected true or false"});
  check_message(error_for("[initial]\nprofile = 3\n"),
                {"[initial] profile = 3: expected a string, one of polytrope, table, tophat, "
                 "gaussian, peak"});
}

TEST_CASE("a value out of range names what is allowed") {
  check_message(error_for("[gas]\n\ngamma = 0.5\n"),
                {"input.toml:3: [gas] gamma = 0.5: must be > 1"});
  check_message(error_for("[polytrope]\nindex = 5\n"),
                {"[polytrope] index = 5: must be in (0, 5)"});
  check_message(error_for("[polytrope]\namplitude = 0.6\n"),
                {"[polytrope] amplitude = 0.6: must be in [0, 0.5]"});
  check_message(error_for("[initial]\nn_shells = 1\n"),
                {"[initial] n_shells = 1: must be 0 (no gas) or at least 2"});
  check_message(error_for("[scheme]\nc_q = -1\n"), {"[scheme] c_q = -1: must be >= 0"});
  check_message(
      error_for("[scheme]\ntimesteps = \"individual\"\n"),
      {"input.toml:2: [scheme] timesteps = \"individual\": must be one of global, block"});
  check_message(error_for("[scheme]\nblock_levels = 41\n"),
                {"[scheme] block_levels = 41: must be in [0, 40]"});
  check_message(error_for("[run]\nt_end = inf\n"), {"[run] t_end = inf: must be finite"});
  check_message(error_for("[initial]\nprofile = \"sphere\"\n"),
                {"input.toml:2: [initial] profile = \"sphere\": must be one of polytrope, table, "
                 "tophat, gaussian, peak"});
}

TEST_CASE("a TOML syntax error is one line with the file and line number") {
  check_message(error_for("[run]\nname = \"x\nt_end = 3\n"), {"input.toml:2: TOML syntax error"});
  check_message(error_for("[run]\nt_end = 1\nt_end = 2\n"),
                {"input.toml:3: TOML syntax error", "already exists"});
  check_message(error_for("[run]\nt_end = 1 2\n"), {"input.toml:2: TOML syntax error"});
}

TEST_CASE("a missing input file") {
  const TempDir dir;
  const fs::path file = dir.path() / "x.toml";
  CHECK(load_error(file) ==
        "cannot open input file '" + file.string() + "': No such file or directory");
  check_message(load_error(dir.path()), {"cannot open input file", "Is a directory"});
}

TEST_CASE("overrides apply after the file and take TOML values or bare words") {
  const TempDir dir;
  const fs::path file = dir.write("[scheme]\nc_q = 3\n[run]\nname = \"file\"\n");
  const Options options = load_options(
      file, {"scheme.c_q=2", "run.name=x", " initial.profile = table ", "table.file=p.txt",
             "run.gravity=false", "output.dir=\"out dir\"", "gas.gamma=1.4"});
  CHECK(options.scheme.c_q == 2.0);
  CHECK(options.run.name == "x");
  CHECK(options.initial.profile == "table");
  // A path typed on the command line is relative to the working directory.
  CHECK(fs::path(options.problem<problems::TableOptions>().file) == fs::absolute("p.txt"));
  CHECK_FALSE(options.run.gravity);
  CHECK(options.output.dir == "out dir");
  CHECK(options.gas.gamma == 1.4);
  // The last of two overrides of one key wins.
  CHECK(load_options(file, {"scheme.c_q=2", "scheme.c_q=5"}).scheme.c_q == 5.0);
}

TEST_CASE("bad overrides are named as typed") {
  const TempDir dir;
  const fs::path file = dir.write("");
  check_message(load_error(file, {"scheme.c_q"}),
                {"--set scheme.c_q: malformed override; expected --set section.key=value"});
  check_message(load_error(file, {"c_q=2"}), {"--set c_q=2: malformed override"});
  check_message(load_error(file, {"scheme.c_qq=2"}),
                {"--set scheme.c_qq=2: unknown key [scheme] c_qq; did you mean c_q?"});
  check_message(load_error(file, {"shceme.c_q=2"}),
                {"--set shceme.c_q=2: unknown section [shceme]; did you mean [scheme]?"});
  check_message(load_error(file, {"scheme.c_q=abc"}),
                {"--set scheme.c_q=abc: expected a real number"});
  check_message(load_error(file, {"gas.gamma=0.5"}), {"--set gas.gamma=0.5: must be > 1"});
  check_message(load_error(file, {"initial.n_shells=2.5"}),
                {"--set initial.n_shells=2.5: expected an integer"});
  check_message(
      load_error(file, {"initial.profile=sphere"}),
      {"--set initial.profile=sphere: must be one of polytrope, table, tophat, gaussian, peak"});
  check_message(load_error(file, {"scheme.c_q=1\n2"}),
                {"--set scheme.c_q=1 2: expected a real number"});
}

TEST_CASE("keys that contradict each other") {
  check_message(error_for("[boundary]\nouter = \"free\"\np_ext = 0.5\n"),
                {"input.toml:", "[boundary] p_ext = 0.5", "outer = \"pressure\""});
  check_message(error_for("[initial]\nprofile = \"table\"\n"),
                {"input.toml:", "[initial] profile = \"table\" needs [table] file"});
  check_message(error_for("[boundary]\nr_min = 2\n"),
                {"input.toml:", "[boundary] r_min = 2.0 must be < [polytrope] radius = 1.0"});
  // Gas and dark shells against their mass shares, the profile and the central sphere.
  check_message(error_for("[initial]\nprofile = \"tophat\"\n[dark]\nn_shells = 100\nr_c = 0.1\n"),
                {"input.toml:", "[dark] n_shells = 100 needs [cosmology] omega_b < omega_m = 1"});
  check_message(error_for("[initial]\nprofile = \"tophat\"\n[cosmology]\nomega_b = 0.5\n"),
                {"input.toml:", "[cosmology] omega_b = 0.5 needs [dark] n_shells > 0"});
  check_message(error_for("[initial]\nprofile = \"tophat\"\nn_shells = 0\n[dark]\nn_shells = 10\n"
                          "r_c = 0.1\n[cosmology]\nomega_b = 0.2\n"),
                {"input.toml:", "[initial] n_shells = 0 (no gas) needs [cosmology] omega_b = 0"});
  check_message(error_for("[initial]\nprofile = \"tophat\"\n[dark]\nn_shells = 10\nr_c = 0.1\n"
                          "[cosmology]\nomega_b = 0\n"),
                {"input.toml:", "[cosmology] omega_b = 0 (no gas) needs [initial] n_shells = 0"});
  check_message(error_for("[dark]\nn_shells = 10\nr_c = 0.1\n[cosmology]\nomega_b = 0.5\n"),
                {"input.toml:", "[initial] profile = \"polytrope\" is gas only"});
  check_message(error_for("[initial]\nprofile = \"tophat\"\n[dark]\nn_shells = 10\n"
                          "[cosmology]\nomega_b = 0.5\n"),
                {"input.toml:", "[dark] r_c = 0.0 (from [boundary] r_min): dark shells need"});
  check_message(error_for("[initial]\nprofile = \"tophat\"\n[tophat]\nr_outer = 0.5\n"
                          "[boundary]\nr_min = 0.5\n"),
                {"input.toml:", "[tophat] r_outer = 0.5 must be > [boundary] r_min = 0.5"});
  check_message(error_for("[scheme]\ntimesteps = \"block\"\nenergy_update = \"paper\"\n"),
                {"input.toml:",
                 "[scheme] timesteps = \"block\" needs [scheme] energy_update = "
                 "\"compatible\", not \"paper\""});
  // An override can settle what the file left contradictory.
  const TempDir dir;
  CHECK(load_error(dir.write("[boundary]\np_ext = 0.5\n"), {"boundary.outer=pressure"}).empty());
}

TEST_CASE("validate_options checks Options built in code") {
  Options options;
  options.gas.gamma = 1.0;
  CHECK_THROWS_WITH_AS(validate_options(options), "options: [gas] gamma = 1.0: must be > 1",
                       InputError);
}

TEST_CASE("to_toml gives back the same Options") {
  const TempDir dir;
  Options options;
  options.run.name = "quote \" and \\ backslash";
  options.run.max_steps = 12345;
  options.run.gravity = false;
  options.gas.gamma = 5.0 / 3.0;
  options.scheme.c_courant = 0.1;
  options.scheme.energy_update = EnergyUpdate::compatible;
  options.units.length_cm = 3.0856775814913673e21;
  options.problem<problems::PolytropeOptions>().mass = 2.0;
  options.boundary.outer = OuterBoundary::pressure;
  options.boundary.p_ext = 1.0 / 3.0;
  options.initial.profile = "table";
  options.problem<problems::TableOptions>().file = (dir.path() / "profile.txt").string();
  options.problem<problems::TableOptions>().energy = problems::TableEnergy::temperature;

  const std::string text = to_toml(options);
  // Reals stay reals: "2.0", not "2", which TOML reads as an integer.
  CHECK(text.find("mass = 2.0 ") != std::string::npos);
  CHECK(text.find("[scheme]\nc_q = 4.0 ") != std::string::npos);
  CHECK(text.find("# [code time]") != std::string::npos);

  const Options loaded = load_options(dir.write(text, "resolved.toml"));
  check_same_keys(loaded, options);
  CHECK(to_toml(loaded) == text);
  // ... and the defaults too.
  check_same_keys(load_options(dir.write(to_toml(Options{}), "defaults.toml")), Options{});
}

TEST_CASE("the markdown key table has a row per key") {
  const std::string table = key_table_markdown();
  std::size_t rows = 0;
  for (const char c : table) rows += c == '\n' ? 1 : 0;
  CHECK(rows == key_registry().size() + 2);
  CHECK(table.find(
            "| scheme | `c_courant` | Courant factor (c_C, eq 20) | - | `0.2` | in (0, 1] |") !=
        std::string::npos);
  CHECK(table.find("| initial | `profile` |") != std::string::npos);
}

TEST_CASE("invalid UTF-8 is a one-line error naming the line, not a crash in the parser") {
  // The input that crashed toml11 3.7 (heap overflow in its literal-string parser), found by
  // fuzz/fuzz_input_file: an unterminated literal string holding bytes that are not UTF-8.
  const std::string text =
      "# fine\n'## \xc2\xa7 3.1: th\xff\xff\xff\xff\xff\xff\xff\xff"
      "d\n";
  const fs::path file = fs::temp_directory_path() / "onion-test-utf8.toml";
  std::ofstream(file, std::ios::binary) << text;
  try {
    (void)load_options(file);
    FAIL("no error");
  } catch (const InputError& e) {
    const std::string message = e.what();
    CHECK(message.find("onion-test-utf8.toml:2") != std::string::npos);
    CHECK(message.find("UTF-8") != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
  }
  // Valid multi-byte UTF-8 (here in a comment and a string) still loads.
  std::ofstream(file, std::ios::binary) << "# \xc2\xa7 3.1\n[run]\nname = \"\xce\xbb-run\"\n";
  CHECK(load_options(file).run.name == "\xce\xbb-run");
  fs::remove(file);
}

TEST_CASE("hostile input: deep nesting, overflowing literals, invalid UTF-8 through --set") {
  // toml11 recurses into arrays and inline tables: 10,000 levels crashed it (issue 22, item 4).
  std::string deep_array;  // an array may span lines
  for (int k = 0; k < 10000; ++k) deep_array += "[\n";
  for (int k = 0; k < 10000; ++k) deep_array += "]\n";
  check_message(error_for("[run]\nt_end = " + deep_array),
                {"input.toml:102: nested too deeply (more than 100 levels"});
  std::string deep_table;  // an inline table may not
  for (int k = 0; k < 2000; ++k) deep_table += "{a = ";
  deep_table += "1" + std::string(2000, '}');
  check_message(error_for("[run]\nt_end = " + deep_table + "\n"), {"nested too deeply"});
  // Brackets inside strings and comments do not count; 100 levels are still read.
  CHECK(
      error_for("[run]\nname = \"" + std::string(500, '[') + "\" # " + std::string(500, '{') + "\n")
          .empty());
  CHECK(error_for("[run]\nname = '''" + std::string(500, '[') + "'''\n").empty());
  check_message(
      error_for("[run]\nt_end = " + std::string(100, '[') + "1" + std::string(100, ']') + "\n"),
      {"[run] t_end", "expected a real number"});
  check_message(error_for("[run]\n", {"run.t_end=" + std::string(10000, '[')}),
                {"--set run.t_end=", "nested too deeply"});
  // Literals beyond a double or a 64-bit integer (issue 22, item 6).
  check_message(error_for("[run]\nt_end = 1e999\n"), {"[run] t_end", "out of range of a double"});
  check_message(error_for("[run]\nt_end = -1e999\n"), {"out of range of a double"});
  check_message(error_for("[run]\nmax_steps = 99999999999999999999\n"),
                {"[run] max_steps", "out of range of a 64-bit integer"});
  check_message(error_for("[run]\n", {"run.t_end=1e400"}), {"out of range of a double"});
  // Invalid UTF-8 in a --set value, quoted or not (issue 22, item 7).
  check_message(error_for("[run]\n", {"run.name=a\xff"
                                      "b"}),
                {"--set run.name=", "not valid UTF-8"});
  check_message(error_for("[run]\n", {"run.name=\"a\xff"
                                      "b\""}),
                {"not valid UTF-8"});
  // What toml11 takes quadratic time over is refused first (issue 22, item 5): a line of
  // 160,000 numbers, 16,000 keys in one section.
  std::string numbers = "[run]\nt_end = [1.0";
  for (int k = 1; k < 160000; ++k) numbers += ", 1.0";
  check_message(error_for(numbers + "]\n"),
                {"input.toml:2: a line of 800008 characters, longer than an input line may be"});
  std::string keys = "[run]\n";
  for (int k = 0; k < 16000; ++k) {  // appended piece by piece: gcc 12 warns on a + b + c
    keys += 'k';
    keys += std::to_string(k);
    keys += " = 1\n";
  }
  check_message(error_for(keys), {"input.toml: [run] has 16000 entries, more than an input file"});
  // A huge value is quoted in part (issue 22, item 10).
  const std::string huge = error_for("[run]\nt_end = \"" + std::string(10000, 'x') + "\"\n");
  check_message(huge, {"[run] t_end = \"xxx", "x ...: expected a real number"});
  CHECK(huge.size() < 300);
  const std::string huge_set =
      error_for("[run]\n", {"run.t_end=" + std::string(100000, '1') + "x"});
  check_message(huge_set, {"--set run.t_end=111", "1 ...: expected a real number"});
  CHECK(huge_set.size() < 300);
}
