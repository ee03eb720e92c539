// JSON as onion writes it (io/json.hpp) and summary.json through a run and back through the
// sweep's reader.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "onion/io/json.hpp"
#include "onion/problems/polytrope.hpp"
#include "onion/setup/config.hpp"
#include "onion/sim/simulation.hpp"
#include "onion/sweep/sweep.hpp"
#include "scratch_dir.hpp"

using namespace onion;
using nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> keys_of(const ordered_json& object) {
  std::vector<std::string> keys;
  for (const auto& item : object.items()) keys.push_back(item.key());
  return keys;
}

}  // namespace

TEST_CASE("json_text: keys in the order set, integers as integers, non-finite as null") {
  ordered_json o;
  o["zeta"] = 1;
  o["alpha"] = 2.0;
  o["run"] = {{"name", "t"}, {"empty", ordered_json::object()}};
  o["nan"] = std::nan("");
  o["list"] = {1.5, -std::numeric_limits<double>::infinity()};
  CHECK(json_text(o) ==
        "{\n"
        "  \"zeta\": 1,\n"
        "  \"alpha\": 2.0,\n"
        "  \"run\": {\n"
        "    \"name\": \"t\",\n"
        "    \"empty\": {}\n"
        "  },\n"
        "  \"nan\": null,\n"
        "  \"list\": [\n"
        "    1.5,\n"
        "    null\n"
        "  ]\n"
        "}");
}

TEST_CASE("json_text: doubles read back to the same double") {
  const std::vector<double> values = {0.1, 1.0 / 3.0, 1e300, -5e-324, 1e12, 2.0 / 3.0 * 1e-17};
  const ordered_json back = ordered_json::parse(json_text(ordered_json(values)));
  REQUIRE(back.size() == values.size());
  for (std::size_t i = 0; i < values.size(); ++i) CHECK(back[i].get<double>() == values[i]);
}

TEST_CASE("json_text: bytes that are not UTF-8 become U+FFFD instead of an exception") {
  const ordered_json o = {{"name", "caf\xe9"}};
  std::string text;
  REQUIRE_NOTHROW(text = json_text(o));
  CHECK(text == "{\n  \"name\": \"caf\xef\xbf\xbd\"\n}");
}

TEST_CASE("summary.json of a run holds its summary, in order, and the sweep reads it back") {
  const onion::testing::ScratchDir dir("json", "");
  Options opts;
  opts.initial.n_shells = 20;
  opts.run.t_end = 0.2;
  opts.problem<problems::PolytropeOptions>().relax_time = 0.0;
  opts.output.progress = false;
  validate_options(opts);
  Simulation sim(opts);
  const RunSummary summary = sim.run(dir.path());

  const fs::path file = dir.path() / "summary.json";
  const ordered_json json = ordered_json::parse(std::ifstream(file));
  const std::vector<std::string> keys = keys_of(json);
  REQUIRE(keys.size() > 4);
  CHECK(std::vector<std::string>(keys.begin(), keys.begin() + 4) ==
        std::vector<std::string>{"name", "onion_version", "status", "inputs"});
  CHECK(keys_of(json["shell_masses"]).front() == "shocked");
  CHECK(json["steps"].is_number_integer());
  CHECK(json["steps"].get<long>() == summary.steps);
  CHECK(json["inputs"]["n_shells"].is_number_integer());
  CHECK(json["t"].get<double>() == summary.t);
  CHECK(json["energy_error"].get<double>() == summary.energy_error);
  CHECK(json["limiter_steps"]["courant"].get<long>() ==
        summary.limiter_steps[static_cast<std::size_t>(hydro::Limiter::courant)]);

  const auto record = sweep::read_run_record(file);
  REQUIRE(record);
  CHECK(record->status == "ok");
  CHECK(record->steps == summary.steps);
  CHECK(record->wall_seconds == summary.wall_seconds);
  CHECK(record->energy_error == summary.energy_error);
  CHECK(record->unit_msun == json["shell_masses"]["unit_msun"].get<double>());
  CHECK_FALSE(record->z);  // no cosmological clock
}
