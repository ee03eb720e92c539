#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "onion/input/options.hpp"
#include "onion/io/checkpoint.hpp"
#include "onion/problems/peak.hpp"
#include "onion/sim/simulation.hpp"
#include "scratch_dir.hpp"

using namespace onion;

namespace {

// A small cooling collapse that freezes zones at the wall within its first few hundred steps.
Options freezing_collapse() {
  Options o;
  o.units.system = UnitSystem::cosmic;
  o.initial.profile = "peak";
  o.initial.n_shells = 100;
  o.problem<problems::PeakOptions>().filter_mass = 1e9;
  o.cooling.enabled = true;
  o.energy.integrator = "explicit";
  o.run.t_end = 1.0;
  o.output.snapshot_every = 0.0;
  o.output.checkpoint_every = 0.0;
  o.output.progress = false;
  return o;
}

// The checkpoint as the version before the zone registry wrote it: the shell events' sums by
// zone index at t = 0, no zone ids (the count of zones removed instead), no count of sunk
// zones, no rate memo and no count of the acceleration criterion.
Checkpoint as_older_version(Checkpoint cp, std::size_t zones_at_start) {
  const std::vector<double> ids = cp.arrays.at("zone_id");
  for (const char* name : {"heat_q", "kin_max", "radiated"}) {
    std::vector<double> by_id(zones_at_start, 0.0);
    const std::vector<double>& by_zone = cp.arrays.at(std::string("zones.") + name);
    for (std::size_t i = 0; i < ids.size(); ++i)
      by_id[static_cast<std::size_t>(ids[i])] = by_zone[i];
    cp.arrays[std::string("shells.") + name] = by_id;
  }
  for (const char* name : {"zones.heat_q", "zones.kin_max", "zones.radiated", "zones.stage",
                           "zone_id", "integrator.rate_memo"})
    cp.arrays.erase(name);
  cp.scalars["zone_offset"] = ids.front();
  cp.scalars.erase("sunk_zones");
  REQUIRE(cp.scalars.at("limiter_steps.acc") == 0.0);
  cp.scalars.erase("limiter_steps.acc");
  return cp;
}

}  // namespace

TEST_CASE("a checkpoint of the older layout restarts to the same state as today's") {
  Options o = freezing_collapse();
  o.run.max_steps = 4000;
  o.output.checkpoint_every_steps = 3000;
  testing::ScratchDir dir("restart-formats", "unused");
  Simulation(o).run(dir.path());
  const Checkpoint cp = read_checkpoint(dir.path() / "checkpoint.h5");
  REQUIRE(cp.scalars.at("step") == 3000.0);
  const std::size_t zones_at_start = cp.arrays.at("shells.dm0").size();
  REQUIRE(cp.arrays.at("zone_id").size() < zones_at_start);  // zones have frozen
  REQUIRE(cp.arrays.at("zone_id").front() > 0.0);
  Simulation today(o, cp), older(o, as_older_version(cp, zones_at_start));
  for (int n = 0; n < 1000; ++n) {
    (void)today.step();
    (void)older.step();
  }
  CHECK(today.state().gas.r == older.state().gas.r);
  CHECK(today.state().gas.u == older.state().gas.u);
  CHECK(today.state().gas.zones() == older.state().gas.zones());
  CHECK(today.state().core_mass == older.state().core_mass);
  const auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
    return true;
  };
  CHECK(same(today.shell_events().t_shock(), older.shell_events().t_shock()));
  CHECK(same(today.shell_events().t_cool(), older.shell_events().t_cool()));
}
