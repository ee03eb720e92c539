#include <cmath>
#include <cstddef>
#include <vector>

#include <doctest/doctest.h>

#include "onion/analysis/energies.hpp"
#include "onion/boundary/inner_wall.hpp"
#include "onion/boundary/wall_zones.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/zone_registry.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/hydro/gas_scheme.hpp"

using namespace onion;

namespace {

double cube(double x) {
  return x * x * x;
}

// Four zones on a wall at r = 1: a light hot zone 0, a dense cold sheet 1 (1e-4 thick, at
// rest), then two more. Temperatures are 1e6 K per unit of u.
struct FourZones {
  State state;
  ZoneRegistry registry;
  std::vector<double> extra = {10.0, 11.0, 12.0, 13.0};  // some other owner's per-zone array
  boundary::ZoneTemperatures temperatures{[this](std::size_t i) { return 1e6 * state.gas.u[i]; }};
  hydro::SchemeParams scheme;
  boundary::WallZones zones;

  explicit FourZones(std::vector<double> r = {1.0, 1.1, 1.1001, 1.5, 2.0})
      : state(make_state(std::move(r))), zones(state, registry, temperatures, scheme, false) {
    registry.add(extra);
    temperatures.forget(state.gas.zones());
  }

  static State make_state(std::vector<double> r) {
    State s;
    s.gas.resize(4);
    s.gas.r = std::move(r);
    s.gas.dm = {0.1, 0.1, 0.5, 0.5};
    s.gas.u = {1.0, 1e-3, 0.5, 0.5};
    for (std::size_t i = 0; i < 4; ++i)
      s.gas.rho[i] = s.gas.dm[i] / (4.0 * pi / 3.0 * (cube(s.gas.r[i + 1]) - cube(s.gas.r[i])));
    s.core_mass = 1.0;
    hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
    hydro::equation_of_state(5.0 / 3.0, s.gas.rho, s.gas.u, s.gas.p);
    gravity::interior_mass_gas_only(s);
    hydro::edge_acceleration(s.gas, hydro::SchemeParams{}, s.gas.accel);
    return s;
  }

  [[nodiscard]] double energy() const { return analysis::energies(state, scheme.gravity).total(); }
  [[nodiscard]] double volume(std::size_t i) const {
    return cube(state.gas.r[i + 1]) - cube(state.gas.r[i]);
  }
};

boundary::WallRules cushion_rules(long cushion) {
  boundary::WallRules rules;
  rules.cushion = cushion;
  rules.accrete_width = 1e-3;
  return rules;
}

}  // namespace

TEST_CASE("zone registry: erase and move every registered array, leave empty ones alone") {
  std::vector<double> a = {0.0, 1.0, 2.0, 3.0};
  std::vector<std::size_t> ids = {7, 8, 9, 10};
  std::vector<double> empty;
  ZoneRegistry registry;
  registry.add(a);
  registry.add(ids);
  registry.add(empty);
  registry.move_to_front(2);
  CHECK(a == std::vector<double>{2.0, 0.0, 1.0, 3.0});
  CHECK(ids == std::vector<std::size_t>{9, 7, 8, 10});
  registry.erase_front(1);
  CHECK(a == std::vector<double>{0.0, 1.0, 3.0});
  CHECK(ids == std::vector<std::size_t>{7, 8, 10});
  CHECK(empty.empty());
}

TEST_CASE("wall zones: the innermost zone leaves into the core, its edge becomes the wall") {
  FourZones w;
  const double e0 = w.energy(), core = w.state.core_mass, dm0 = w.state.gas.dm[0];
  (void)w.temperatures(1);
  w.zones.remove_innermost();
  const GasState& gas = w.state.gas;
  REQUIRE(gas.zones() == 3);
  CHECK(gas.edges() == 4);
  CHECK(w.state.core_mass == core + dm0);
  CHECK(gas.r.front() == 1.0);
  CHECK(gas.v.front() == 0.0);
  CHECK(w.zones.ids() == std::vector<std::size_t>{1, 2, 3});
  CHECK(w.extra == std::vector<double>{11.0, 12.0, 13.0});
  CHECK(w.temperatures.values()[0] == doctest::Approx(1e3));  // asked before it moved down
  // The zone now at the wall fills the space from the wall to its outer edge.
  CHECK(gas.rho[0] == doctest::Approx(gas.dm[0] / (4.0 * pi / 3.0 * w.volume(0))).epsilon(1e-14));
  CHECK(gas.m[0] == w.state.core_mass);
  // E_frozen holds what the change took out of the gas.
  CHECK(w.energy() + w.zones.frozen_energy() == doctest::Approx(e0).epsilon(1e-14));
}

TEST_CASE("wall zones: a sheet sinks below the zones beneath it, each keeping its volume") {
  FourZones w;
  const double e0 = w.energy();
  const std::vector<double> volumes = {w.volume(1), w.volume(0), w.volume(2), w.volume(3)};
  const std::vector<double> rho = {w.state.gas.rho[1], w.state.gas.rho[0], w.state.gas.rho[2],
                                   w.state.gas.rho[3]};
  w.zones.sink(1);
  CHECK(w.zones.ids() == std::vector<std::size_t>{1, 0, 2, 3});
  CHECK(w.extra == std::vector<double>{11.0, 10.0, 12.0, 13.0});
  CHECK(w.state.gas.rho == rho);
  for (std::size_t i = 0; i < 4; ++i)
    CHECK(w.volume(i) == doctest::Approx(volumes[i]).epsilon(1e-12));
  CHECK(w.state.gas.r.front() == 1.0);
  CHECK(w.state.gas.r[2] == 1.1001);
  CHECK(w.zones.sunk_zones() == 1);
  CHECK(w.energy() + w.zones.frozen_energy() == doctest::Approx(e0).epsilon(1e-14));
  CHECK(w.zones.frozen_energy() > 0.0);  // the dense sheet fell through the light zone
}

TEST_CASE("cushion: a cold, dense, thin sheet at rest sinks through a lighter zone") {
  FourZones w;
  CHECK(boundary::sink_through_cushion(w.zones, cushion_rules(1)));
  CHECK(w.zones.ids() == std::vector<std::size_t>{1, 0, 2, 3});
  // Now the sheet is at the wall: nothing lighter is beneath anything cold.
  CHECK_FALSE(boundary::sink_through_cushion(w.zones, cushion_rules(3)));
}

TEST_CASE("cushion: no sheet sinks without a cushion, if it moves, is thick or is hot") {
  SUBCASE("cushion = 0") {
    FourZones w;
    CHECK_FALSE(boundary::sink_through_cushion(w.zones, cushion_rules(0)));
  }
  SUBCASE("falling at the free-fall speed") {
    FourZones w;
    w.state.gas.v[2] = -std::sqrt(2.0 * w.state.gas.m[2] / w.state.gas.r[2]);
    CHECK_FALSE(boundary::sink_through_cushion(w.zones, cushion_rules(1)));
  }
  SUBCASE("thicker than accrete_width r_min") {
    FourZones w({1.0, 1.1, 1.102, 1.5, 2.0});
    CHECK_FALSE(boundary::sink_through_cushion(w.zones, cushion_rules(1)));
  }
  SUBCASE("hot") {
    FourZones w;
    w.state.gas.u[1] = 0.1;  // 1e5 K
    CHECK_FALSE(boundary::sink_through_cushion(w.zones, cushion_rules(1)));
  }
  SUBCASE("no lighter zone beneath") {
    FourZones w;
    w.state.gas.rho[0] = 2.0 * w.state.gas.rho[1];
    CHECK_FALSE(boundary::sink_through_cushion(w.zones, cushion_rules(1)));
  }
}

TEST_CASE("accretion: cold thin zones on the wall join the core, hot ones stay") {
  SUBCASE("cold") {
    FourZones w({1.0, 1.0005, 1.1, 1.5, 2.0});
    w.state.gas.u[0] = 1e-3;
    w.state.gas.u[1] = 1.0;
    boundary::WallRules rules = cushion_rules(0);
    rules.accrete = true;
    analysis::ShellEvents events(4);
    boundary::apply_wall_rules(w.zones, rules, nullptr, events);
    CHECK(w.zones.ids() == std::vector<std::size_t>{1, 2, 3});
    CHECK(std::isnan(events.t_frozen()[0]));  // accreted, not frozen
  }
  SUBCASE("hot") {
    FourZones w({1.0, 1.0005, 1.1, 1.5, 2.0});
    boundary::WallRules rules = cushion_rules(0);
    rules.accrete = true;
    analysis::ShellEvents events(4);
    boundary::apply_wall_rules(w.zones, rules, nullptr, events);
    CHECK(w.zones.ids().size() == 4);
  }
}

TEST_CASE("freezing: flagged zones inside 1.1 r_min freeze, with their shell event") {
  FourZones w({1.0, 1.05, 1.08, 1.5, 2.0});
  w.state.t = 0.25;
  boundary::FreezeFlags flags(4);
  flags.values() = {1.0, 1.0, 1.0, 0.0};
  boundary::WallRules rules = cushion_rules(0);
  rules.freeze = true;
  analysis::ShellEvents events(4);
  boundary::apply_wall_rules(w.zones, rules, &flags, events);
  // Zones 0 and 1 end inside 1.1; zone 2 reaches out to 1.5 and stays, flagged.
  CHECK(w.zones.ids() == std::vector<std::size_t>{2, 3});
  CHECK(events.t_frozen()[0] == 0.25);
  CHECK(events.t_frozen()[1] == 0.25);
  CHECK(std::isnan(events.t_frozen()[2]));
  CHECK(w.state.core_mass == doctest::Approx(1.2));
}
