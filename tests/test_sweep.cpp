#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <doctest/doctest.h>

#include <unistd.h>
#include "scratch_dir.hpp"

#include "onion/core/error.hpp"
#include "onion/io/json.hpp"
#include "onion/io/text_file.hpp"
#include "onion/setup/config.hpp"
#include "onion/sweep/sweep.hpp"

using namespace onion;
using namespace onion::sweep;
namespace fs = std::filesystem;

namespace {

// A folder of its own per test, with a base input file beside the sweep file.
class TempDir : public onion::testing::ScratchDir {
 public:
  TempDir() : ScratchDir("sweep", "sweep.toml") {
    write("[run]\nt_end = 1.0\n[initial]\nn_shells = 50\n", "base.toml");
  }
};

// A sweep file of the base input with these lines after [sweep] input.
SweepFile sweep_of(const TempDir& dir, std::string_view body) {
  return read_sweep_file(dir.write("[sweep]\ninput = \"base.toml\"\n" + std::string(body)));
}

std::vector<double> reals(const Axis& axis) {
  std::vector<double> out;
  for (const KeyValue& v : axis.values) out.push_back(std::get<double>(v));
  return out;
}

// The message of the InputError that reading and checking the sweep throws; "" if none.
std::string sweep_error(std::string_view body, bool run = false) {
  const TempDir dir;
  try {
    const fs::path file = dir.write("[sweep]\ninput = \"base.toml\"\n" + std::string(body));
    if (run) {
      SweepCommand command;
      command.file = file;
      command.quiet = true;
      command.executable = "/bin/false";  // never reached: the checks come first
      run_sweep(command);
    } else {
      expand_grid(read_sweep_file(file));
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void check_message(const std::string& message, std::initializer_list<std::string_view> parts) {
  CHECK_MESSAGE(!message.empty(), "no InputError was thrown");
  CHECK_MESSAGE(message.find('\n') == std::string::npos, message);
  for (const std::string_view part : parts)
    CHECK_MESSAGE(message.find(part) != std::string::npos, message, "\n  lacks: ", part);
}

}  // namespace

TEST_CASE("the [sweep] table: input, out, jobs and their defaults") {
  const TempDir dir;
  SweepFile s = sweep_of(dir, "[sweep.vary]\n\"polytrope.amplitude\" = [0.01]\n");
  CHECK(s.input == dir.path() / "base.toml");
  CHECK(s.out == dir.path() / "sweep");  // the sweep file's stem beside it
  CHECK(s.jobs >= 1);
  s = sweep_of(dir, "out = \"elsewhere/grid\"\njobs = 3\n");
  CHECK(s.out == dir.path() / "elsewhere/grid");
  CHECK(s.jobs == 3);
  CHECK(s.axes.empty());
  CHECK(expand_grid(s).size() == 1);  // no axis: the base input once
}

TEST_CASE("explicit lists take the kind of their key") {
  const TempDir dir;
  const SweepFile s = sweep_of(dir, R"([sweep.vary]
"polytrope.amplitude" = [0.01, 1, 0.2]
"initial.n_shells" = [100, 200]
"boundary.outer" = ["free"]
"run.gravity" = [true, false]
)");
  REQUIRE(s.axes.size() == 4);
  CHECK(reals(s.axes[0]) == std::vector<double>{0.01, 1.0, 0.2});  // an integer read as a real
  CHECK(std::get<long>(s.axes[1].values[1]) == 200);
  CHECK(std::get<std::string>(s.axes[2].values[0]) == "free");
  CHECK(std::get<bool>(s.axes[3].values[1]) == false);
  CHECK(s.axes[0].where == dir.path().string() + "/sweep.toml:4");
}

TEST_CASE("a log10 range includes its end point despite rounding") {
  const TempDir dir;
  const SweepFile s = sweep_of(dir, R"([sweep.vary]
"peak.filter_mass" = { log10_from = 7.0, log10_to = 17.0, step = 0.25 }
"peak.nu" = { log10_from = 0, log10_to = 1, step = 0.1 }
)");
  const std::vector<double> masses = reals(s.axes[0]);
  REQUIRE(masses.size() == 41);
  CHECK(masses.front() == 1e7);
  CHECK(masses[4] == 1e8);
  CHECK(masses.back() == 1e17);
  CHECK(masses[1] == doctest::Approx(std::pow(10.0, 7.25)).epsilon(1e-15));
  // 10 steps of 0.1 do not add up to 1.0 in binary; the end point is there all the same.
  const std::vector<double> nu = reals(s.axes[1]);
  REQUIRE(nu.size() == 11);
  CHECK(nu.back() == 10.0);
  CHECK(nu[3] == std::pow(10.0, 0.3));
}

TEST_CASE("a linear range gives the decimal values, in either direction") {
  const TempDir dir;
  const SweepFile s = sweep_of(dir, R"([sweep.vary]
"polytrope.amplitude" = { from = 0.0, to = 0.5, step = 0.1 }
"peak.z_c" = { from = 3, to = 1, step = -0.5 }
"initial.n_shells" = { from = 100, to = 400, step = 100 }
)");
  CHECK(reals(s.axes[0]) ==
        std::vector<double>{0.0, 0.1, 0.2, 0.3, 0.4, 0.5});  // not 0.30000000000000004
  CHECK(reals(s.axes[1]) == std::vector<double>{3.0, 2.5, 2.0, 1.5, 1.0});
  REQUIRE(s.axes[2].values.size() == 4);
  CHECK(std::get<long>(s.axes[2].values[3]) == 400);
}

TEST_CASE("the grid is the Cartesian product in file order, the first key slowest") {
  const TempDir dir;
  // File order, not alphabetical: polytrope before initial, and the dotted and sectioned
  // spellings of keys keep their place.
  const SweepFile s = sweep_of(dir, R"([sweep.set]
run.t_end = 2.0
[sweep.vary]
"polytrope.amplitude" = [0.01, 0.02]
initial.n_shells = [100, 200, 300]
[sweep.vary.scheme]
c_q = [3.0, 4.0]
)");
  REQUIRE(s.axes.size() == 3);
  CHECK(dotted_name(*s.axes[0].spec) == "polytrope.amplitude");
  CHECK(dotted_name(*s.axes[1].spec) == "initial.n_shells");
  CHECK(dotted_name(*s.axes[2].spec) == "scheme.c_q");
  const std::vector<Run> runs = expand_grid(s);
  REQUIRE(runs.size() == 12);
  auto triple = [&](std::size_t i) {
    return std::tuple(std::get<double>(runs[i].values[0]), std::get<long>(runs[i].values[1]),
                      std::get<double>(runs[i].values[2]));
  };
  CHECK(triple(0) == std::tuple(0.01, 100L, 3.0));
  CHECK(triple(1) == std::tuple(0.01, 100L, 4.0));
  CHECK(triple(2) == std::tuple(0.01, 200L, 3.0));
  CHECK(triple(6) == std::tuple(0.02, 100L, 3.0));
  CHECK(triple(11) == std::tuple(0.02, 300L, 4.0));
  // [sweep.set] first, then the axes, as --set overrides.
  std::vector<std::string> overrides;
  for (const Setting& setting : runs[5].settings) overrides.push_back(override_text(setting));
  CHECK(overrides == std::vector<std::string>{"run.t_end=2.0", "polytrope.amplitude=0.01",
                                              "initial.n_shells=300", "scheme.c_q=4.0"});
}

TEST_CASE("run names: index first, then key=value, safe as a file name") {
  const TempDir dir;
  const SweepFile s = sweep_of(dir, R"([sweep.vary]
"peak.filter_mass" = { log10_from = 7.0, log10_to = 17.0, step = 0.25 }
"run.name" = ["a b/c"]
"table.file" = ["tables/hot sphere.txt"]
)");
  const std::vector<Run> runs = expand_grid(s);
  CHECK(runs[8].name == "0008_peak.filter_mass=1e+09_run.name=a-b-c_table.file=hot-sphere.txt");
  CHECK(runs[1].name.starts_with("0001_peak.filter_mass=1.77828e+07_"));
  // Wide enough for the last index, so that names sort in grid order.
  CHECK(run_name(7, 12345, {}, {}) == "00007");
  CHECK(run_name(7, 10000, {}, {}) == "0007");
}

TEST_CASE(
    "path values resolve against the sweep file and are passed relative to the run's folder") {
  const TempDir dir;
  const SweepFile s = sweep_of(dir, "[sweep.set]\n\"table.file\" = \"tables/hot.txt\"\n");
  REQUIRE(s.fixed.size() == 1);
  const fs::path resolved = fs::weakly_canonical(dir.path() / "tables/hot.txt");
  CHECK(std::get<std::string>(s.fixed[0].value) == resolved.string());
  CHECK(override_text(s.fixed[0], fs::weakly_canonical(dir.path()) / "out") ==
        "table.file=\"../tables/hot.txt\"");
}

TEST_CASE(
    "bad sweep files: one line naming the file, the line, the key, the value, what is allowed") {
  check_message(sweep_error("jbos = 2\n"), {"sweep.toml:3", "unknown key [sweep] jbos", "jobs"});
  check_message(sweep_error("jobs = 0\n"), {"sweep.toml:3", "[sweep] jobs = 0", "[1, 4096]"});
  check_message(sweep_error("[sweep.vary]\n\"polytrope.amplitud\" = [0.1]\n"),
                {"sweep.toml:4", "polytrope.amplitud", "unknown input key"});
  check_message(sweep_error("[sweep.vary]\namplitude = [0.1]\n"),
                {"sweep.toml:4", "amplitude", "\"section.key\""});
  check_message(sweep_error("[sweep.vary]\n\"polytrope.amplitude\" = [0.1, \"x\"]\n"),
                {"sweep.toml:4", "polytrope.amplitude", "\"x\"", "expected a real number"});
  check_message(sweep_error("[sweep.vary]\n\"polytrope.amplitude\" = []\n"),
                {"at least one value"});
  check_message(sweep_error("[sweep.vary]\n\"polytrope.amplitude\" = 0.1\n"),
                {"sweep.toml:4", "polytrope.amplitude = 0.1", "expected a list"});
  check_message(sweep_error("[sweep.vary]\n\"polytrope.amplitude\" = { from = 0.1, to = 0.2 }\n"),
                {"sweep.toml:4", "{ from = 0.1, to = 0.2 }", "step = s"});
  check_message(
      sweep_error("[sweep.vary]\n\"polytrope.amplitude\" = { from = 0.5, to = 0.1, step = 0.1 }\n"),
      {"sweep.toml:4", "not reached"});
  check_message(
      sweep_error(
          "[sweep.vary]\n\"initial.n_shells\" = { log10_from = 2, log10_to = 3, step = 0.5 }\n"),
      {"sweep.toml:4", "[initial] n_shells is an integer"});
  check_message(sweep_error("[sweep.vary]\n\"initial.profile\" = { from = 1, to = 2, step = 1 }\n"),
                {"sweep.toml:4", "numeric key"});
  check_message(sweep_error("[sweep.set]\n\"run.t_end\" = 1.0\n[sweep.vary]\nrun.t_end = [1.0]\n"),
                {"sweep.toml:6", "run.t_end", "twice"});
  check_message(
      sweep_error(
          "[sweep.vary]\n\"peak.filter_mass\" = { log10_from = 0, log10_to = 9, step = 1e-5 }\n"),
      {"sweep.toml:4", "at most 100000"});
  check_message(sweep_error("[swep]\nx = 1\n"), {"sweep.toml:3", "unknown section [swep]"});
  check_message(sweep_error("[sweep.vary\n"), {"sweep.toml:3", "TOML syntax error"});
  check_message(sweep_error("vary = 1\n"),
                {"sweep.toml:3", "[sweep] vary = 1", "expected a table"});
  {
    const TempDir dir;
    check_message(
        [&] {
          try {
            read_sweep_file(dir.write("[sweep]\ninput = \"missing.toml\"\n"));
          } catch (const InputError& e) {
            return std::string(e.what());
          }
          return std::string();
        }(),
        {"sweep.toml:2", "[sweep] input = \"missing.toml\"", "no such file"});
  }
}

TEST_CASE("a TOML syntax error reads as in an input file, toml11's note included") {
  const std::string text = "[sweep]\ninput = \"base.toml\"\n[sweep.vary\n";
  const TempDir dir;
  std::string as_input;
  try {
    load_options(dir.write(text, "input.toml"));
  } catch (const InputError& e) {
    as_input = e.what();
  }
  const std::string as_sweep = sweep_error("[sweep.vary\n");
  check_message(as_input, {"input.toml:3: TOML syntax error: ", "("});
  check_message(as_sweep, {"sweep.toml:3: "});
  CHECK(as_sweep.substr(as_sweep.find("sweep.toml:3: ") + 14) ==
        as_input.substr(as_input.find("input.toml:3: ") + 14));
}

TEST_CASE("every run's options are checked before anything is written or run") {
  // A value out of its key's range, at its line of the sweep file.
  check_message(sweep_error("[sweep.vary]\n\"polytrope.amplitude\" = [0.01, 0.7]\n", true),
                {"sweep.toml:4", "[sweep.vary] polytrope.amplitude = 0.7", "must be in [0, 0.5]"});
  check_message(sweep_error("[sweep.set]\n\"run.t_end\" = -1.0\n", true),
                {"sweep.toml:4", "[sweep.set] run.t_end = -1.0", "must be > 0"});
  // A clash between keys, in the run that has it.
  check_message(sweep_error("[sweep.vary]\n\"dark.n_shells\" = [0, 10]\n", true),
                {"sweep.toml: run 0001_dark.n_shells=10", "omega_b"});
  const TempDir dir;
  const fs::path file =
      dir.write("[sweep]\ninput = \"base.toml\"\n[sweep.vary]\n\"gas.gamma\" = [0.5]\n");
  SweepCommand command;
  command.file = file;
  command.quiet = true;
  command.executable = "/bin/false";
  CHECK_THROWS_AS(run_sweep(command), InputError);
  CHECK_FALSE(fs::exists(dir.path() / "sweep"));
}

TEST_CASE("a run's record comes from its summary.json") {
  const TempDir dir;
  const nlohmann::ordered_json summary = {
      {"name", "x \"quoted\" \\ \u00e9"},
      {"status", "ok"},
      {"steps", 1234},
      {"wall_seconds", 1.5},
      {"energy_error", std::numeric_limits<double>::quiet_NaN()},
      {"limiter_steps", {{"courant", 3}}},
      {"shell_masses",
       {{"shocked", 0.5},
        {"cooled", 0.25},
        {"cooled_within_dynamical_time", 0.125},
        {"gas", 1.0},
        {"unit_msun", 1e12}}},
      {"z", 0.0},
      {"virial", {{"collapse", {{"V_c_km_s", nullptr}}}, {"end", {{"V_c_km_s", 210.5}}}}},
      {"profile", {1.0, 2.0}}};
  write_text_atomic(dir.path() / "summary.json", json_text(summary));
  const auto r = read_run_record(dir.path() / "summary.json");
  REQUIRE(r);
  CHECK(r->status == "ok");
  CHECK(r->steps == 1234);
  CHECK(r->wall_seconds == 1.5);
  CHECK(std::isnan(r->energy_error));  // written as null
  CHECK(r->cooled_within_dynamical_time == 0.125);
  CHECK(r->unit_msun == 1e12);
  REQUIRE(r->z);
  CHECK(*r->z == 0.0);
  CHECK(!r->v_c_collapse);  // null: none found there
  REQUIRE(r->v_c_end);
  CHECK(*r->v_c_end == 210.5);

  std::ofstream(dir.path() / "torn.json") << json_text(summary).substr(0, 100);
  CHECK_FALSE(read_run_record(dir.path() / "torn.json"));
  CHECK_FALSE(read_run_record(dir.path() / "absent.json"));
  // Valid JSON that is not a summary is no record either, and no exception.
  for (const char* foreign : {R"({"status": "ok", "steps": 1, "shell_masses": 3})",
                              R"({"status": 1})", "[1, 2]", "null"}) {
    std::ofstream(dir.path() / "foreign.json") << foreign;
    CHECK_FALSE(read_run_record(dir.path() / "foreign.json"));
  }
}

TEST_CASE("results.csv: one row per run in grid order, unfinished runs pending") {
  const TempDir dir;
  const SweepFile s = sweep_of(dir, "[sweep.vary]\n\"run.name\" = [\"a,b\", \"c\"]\n");
  const std::vector<Run> runs = expand_grid(s);
  RunRecord record;
  record.status = "ok";
  record.steps = 10;
  record.wall_seconds = 0.5;
  record.energy_error = 1e-6;
  record.shocked = 0.5;
  record.cooled = 0.25;
  record.cooled_within_dynamical_time = 0.125;
  record.gas = 1.0;
  record.unit_msun = 1e12;
  record.z = 0.5;
  record.v_c_end = 150.0;  // and none found at the collapse
  const std::vector<ResultRow> rows = {{"ok", "ran", record}, {}};
  const std::string csv = results_csv(s.axes, runs, rows, true);
  CHECK(csv ==
        "name,run.name,status,origin,steps,wall_seconds,energy_error,M_s_msun,M_c_msun,"
        "M_c_dyn_msun,M_s,M_c,M_c_dyn,M_gas,unit_msun,z,V_c_collapse_km_s,V_c_end_km_s\n"
        "0000_run.name=a-b,\"a,b\",ok,ran,10,0.5,1e-06,500000000000,250000000000,125000000000,"
        "0.5,0.25,0.125,1,1000000000000,0.5,,150\n"
        "0001_run.name=c,c,pending,,,,,,,,,,,,,,,\n");  // 18 fields, as the header
}
