// What a run writes (io/run_report.hpp), built from a hand-made state of three gas zones, one
// of them frozen at the wall and one accreted.
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"

#include "onion/io/run_report.hpp"

using namespace onion;
using nlohmann::ordered_json;

namespace {

std::vector<std::string> keys_of(const ordered_json& object) {
  std::vector<std::string> keys;
  for (const auto& item : object.items()) keys.push_back(item.key());
  return keys;
}

// Zones 0 and 1 at t = 0 have left the gas at the wall (0 frozen, 1 accreted); zone 2 is left.
struct ThreeZones {
  State state;
  std::vector<double> dm0 = {1.0, 2.0, 4.0};
  std::vector<std::size_t> ids = {2};
  analysis::ShellEvents events{3};
  Units units = Units::from_cgs(1e10, 1e33);

  ThreeZones() {
    state.t = 3.0;
    state.step = 7;
    state.dt_prev = 0.5;
    state.core_mass = 3.5;
    state.gas.resize(1);
    state.gas.r = {1.0, 2.0};
    state.gas.v = {0.0, -1.0};
    state.gas.accel = {0.0, 2.0};
    state.gas.dm = {4.0};
    events.freeze(0, 0, 2.5, 1.0);
  }
};

}  // namespace

TEST_CASE("snapshot_groups: gas velocities at t^n, ids as doubles, no dark group without dark") {
  const ThreeZones run;
  io::ComputedArrays computed;
  const std::vector<double> T = {1e4};
  const auto groups = io::snapshot_groups(run.state, T, run.ids, false, false, run.units, computed);
  REQUIRE(groups.size() == 1);
  CHECK(groups[0].first == "gas");
  std::vector<std::string> names;
  for (const Field& f : groups[0].second) names.push_back(f.name);
  CHECK(names == std::vector<std::string>{"r", "v", "m", "dm", "rho", "u", "p", "q", "T", "id"});
  CHECK(groups[0].second[1].data[1] == -1.0 + 0.5 * 0.5 * 2.0);  // v + a dt^{n-1/2} / 2
  // The compatible update's are at t^n already.
  const auto synchronous =
      io::snapshot_groups(run.state, T, run.ids, false, true, run.units, computed);
  CHECK(synchronous[0].second[1].data[1] == -1.0);
  CHECK(groups[0].second[8].unit.unit == "K");
  CHECK(groups[0].second[8].unit.to_cgs == 1.0);
  CHECK(groups[0].second[9].data[0] == 2.0);
  CHECK(groups[0].second[0].unit.label == "code length unit = 1e+10 cm");
  CHECK(groups[0].second[0].unit.unit == "cm");
  CHECK(groups[0].second[0].unit.to_cgs == 1e10);
}

TEST_CASE("shell_fields: the mass inside each shell at t = 0 starts from the core's") {
  const ThreeZones run;
  io::ComputedArrays computed;
  const auto fields = io::shell_fields(run.dm0, 0.5, run.events, run.units, computed);
  REQUIRE(fields.size() == 6);
  CHECK(fields[0].name == "m");
  CHECK(std::vector<double>(fields[0].data.begin(), fields[0].data.end()) ==
        std::vector<double>{1.5, 3.5, 7.5});
  CHECK(fields[4].name == "t_frozen");
  CHECK(fields[4].data[0] == 2.5);
}

TEST_CASE("history_row: one value per column, z only with a clock, E_tot with E_rad and E_frozen") {
  const ThreeZones run;
  for (const bool clock : {false, true}) {
    const auto columns = io::history_columns(run.units, clock);
    analysis::Energies e;
    e.kinetic = 1.0;
    e.thermal = 2.0;
    e.potential = -4.0;
    const io::HistoryPoint point{.state = run.state,
                                 .z = clock ? std::optional<double>(9.0) : std::nullopt,
                                 .dt = {0.25, hydro::Limiter::courant, 1},
                                 .energies = e,
                                 .radiated = 0.5,
                                 .frozen = 0.25,
                                 .entropy = 1.0,
                                 .shocked_mass = 5.0,
                                 .cooled_mass = 1.0};
    const auto row = io::history_row(point);
    REQUIRE(row.size() == columns.size());
    const auto at = [&](const std::string& name) {
      for (std::size_t c = 0; c < columns.size(); ++c)
        if (columns[c].name == name) return row[c];
      FAIL("no column " << name);
      return 0.0;
    };
    CHECK(at("t") == 3.0);
    CHECK(at("step") == 7.0);
    CHECK(at("limiter") == static_cast<double>(hydro::Limiter::courant));
    CHECK(at("E_tot") == doctest::Approx(e.total() + 0.75));
    CHECK(at("r_out") == 2.0);
    CHECK(at("M_c") == 1.0);
    if (clock) CHECK(at("z") == 9.0);
  }
  const auto columns = io::history_columns(run.units, false);
  CHECK(columns[3].name == "limiter");
  CHECK(columns[3].codes.size() == hydro::limiter_names.size());
}

TEST_CASE(
    "summary_json: keys in order, the zones removed at the wall split into frozen and "
    "accreted") {
  const ThreeZones run;
  Options opts;
  RunSummary summary;
  summary.steps = 7;
  summary.limiter_steps[static_cast<std::size_t>(hydro::Limiter::courant)] = 7;
  energy::SolverStats stats;
  stats.advances = 7;
  io::SummaryInputs in{.options = opts,
                       .input_file = "in.toml",
                       .summary = summary,
                       .state = run.state,
                       .units = run.units,
                       .dm0 = run.dm0,
                       .events = run.events,
                       .zone_ids = run.ids,
                       .frozen_energy = 0.125,
                       .sunk_zones = 1,
                       .radiated = 2.0,
                       .freezing = true};
  ordered_json s = io::summary_json(in);
  CHECK(keys_of(s) == std::vector<std::string>{"name",
                                               "onion_version",
                                               "status",
                                               "inputs",
                                               "cooling",
                                               "integrator",
                                               "radiated_energy",
                                               "freezing",
                                               "frozen_energy",
                                               "frozen_zones",
                                               "accreted_zones",
                                               "sunk_zones",
                                               "steps",
                                               "t",
                                               "wall_seconds",
                                               "wall_seconds_parts",
                                               "energy_error",
                                               "entropy_change_per_mass",
                                               "limiter_steps",
                                               "zone_updates",
                                               "edge_updates",
                                               "dark_updates",
                                               "core_mass",
                                               "dark_shells",
                                               "shell_masses",
                                               "code_units",
                                               "physical",
                                               "build"});
  CHECK(s["integrator"] == "adiabatic");
  CHECK(s["inputs"]["input_file"] == "in.toml");
  CHECK(s["frozen_zones"] == 1);
  CHECK(s["accreted_zones"] == 1);
  CHECK(s["limiter_steps"]["courant"] == 7);
  CHECK(s["shell_masses"]["frozen"] == 1.0);
  CHECK(s["shell_masses"]["accreted"] == 2.0);
  CHECK(s["shell_masses"]["gas"] == 7.0);
  CHECK(s["code_units"]["mass_g"] == 1e33);
  CHECK(s["code_units"]["time_s"] == run.units.time_s());
  CHECK(s["physical"]["frozen_energy_erg"] == 0.125 * run.units.energy_erg());
  CHECK(s["physical"]["shell_masses_msun"]["gas"] == 7.0 * 1e33 / cgs::M_sun);
  CHECK(s["physical"]["t_s"] == s["t"].get<double>() * run.units.time_s());

  summary.status = "failed";
  summary.failure = "broken";
  in.integrator = "explicit";
  in.solver_stats = stats;
  in.z = 4.0;
  s = io::summary_json(in);
  const auto keys = keys_of(s);
  CHECK(keys[3] == "failure");
  CHECK(s["integrator"] == "explicit");
  CHECK(s["solver_stats"]["advances"] == 7);
  CHECK(keys[keys.size() - 5] == "z");
  CHECK(keys[keys.size() - 4] == "virial");
  CHECK(s["virial"]["collapse"]["V_c_km_s"].is_null());  // not reached
  CHECK(keys.back() == "build");
}
