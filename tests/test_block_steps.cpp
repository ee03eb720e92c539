// Block timesteps: the levels, the neighbour limiter, the work booked between levels, and runs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <doctest/doctest.h>

#include "onion/analysis/energies.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/hydro/block_scheme.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/levels.hpp"
#include "onion/setup/config.hpp"
#include "onion/sim/block_steps.hpp"
#include "onion/sim/simulation.hpp"

using namespace onion;

namespace {

// Four zones between edges at r = 1 ... 5 (the wall at r = 1), with unequal pressures and
// velocities, no gravity: what the booking must conserve to round-off.
GasState four_zones() {
  GasState g;
  g.resize(4);
  g.r = {1.0, 2.0, 3.0, 4.0, 5.0};
  g.v = {0.0, 0.3, -0.2, 0.1, 0.05};
  g.dm = {2.0, 3.0, 4.0, 5.0};
  g.u = {3.0, 1.0, 0.5, 0.2};
  for (std::size_t i = 0; i < 4; ++i)
    g.rho[i] = g.dm[i] / (4.0 * pi / 3.0 * (std::pow(g.r[i + 1], 3) - std::pow(g.r[i], 3)));
  hydro::edge_masses(g.dm, g.dm_edge);
  hydro::equation_of_state(5.0 / 3.0, g.rho, g.u, g.p);
  return g;
}

double kinetic_plus_thermal(const GasState& g) {
  double e = 0.0;
  for (std::size_t k = 0; k < g.edges(); ++k) e += 0.5 * g.dm_edge[k] * g.v[k] * g.v[k];
  for (std::size_t i = 0; i < g.zones(); ++i) e += g.dm[i] * g.u[i];
  return e;
}

// The zones' step ends: their booked work into u (eq 14), and the pressure (eq 4).
void finish_zones(hydro::BlockGas& block, GasState& g, hydro::ZoneWork& work,
                  const std::vector<std::size_t>& zones) {
  for (const std::size_t z : zones) {
    block.finish_zone(g, z, work);
    g.u[z] += work.work[z];
    g.p[z] = (2.0 / 3.0) * g.rho[z] * g.u[z];
  }
}

hydro::ZoneWork sized_work(std::size_t zones) {
  hydro::ZoneWork w;
  w.rho_old.resize(zones);
  w.work.resize(zones);
  w.viscous_work.resize(zones);
  return w;
}

Options sedov_options(long zones, const char* timesteps) {
  Options o = default_options({"initial.profile=\"sedov\"", "run.gravity=false", "run.t_end=0.05",
                               std::string("scheme.timesteps=\"") + timesteps + "\"",
                               "output.progress=false", "output.snapshot_every=0"});
  o.initial.n_shells = zones;
  validate_options(o);
  return o;
}

}  // namespace

TEST_CASE("level_for: the coarsest level whose step fits the limit") {
  CHECK(hydro::level_for(1.0, 1.0, 6) == 0);
  CHECK(hydro::level_for(2.0, 1.0, 6) == 0);
  CHECK(hydro::level_for(0.6, 1.0, 6) == 1);
  CHECK(hydro::level_for(0.5, 1.0, 6) == 1);
  CHECK(hydro::level_for(0.26, 1.0, 6) == 2);
  CHECK(hydro::level_for(1e-3, 1.0, 6) == 6);  // finer than the finest: the finest
  CHECK(hydro::level_for(std::numeric_limits<double>::quiet_NaN(), 1.0, 6) == 6);
  CHECK(hydro::level_for(std::numeric_limits<double>::infinity(), 1.0, 6) == 0);
}

TEST_CASE("the neighbour limiter refines until adjacent zones are at most one level apart") {
  std::vector<int> levels = {0, 0, 5, 0, 0, 0, 0};
  hydro::limit_neighbours(levels);
  CHECK(levels == std::vector<int>{3, 4, 5, 4, 3, 2, 1});
  std::vector<int> smooth = {2, 3, 2, 1};
  hydro::limit_neighbours(smooth);
  CHECK(smooth == std::vector<int>{2, 3, 2, 1});
}

TEST_CASE("levels fall at once and rise by one where the coarser step can start") {
  const hydro::BlockClock c(0.0, 1.0, 4);  // 16 ticks; level 3 steps 2 ticks, level 2 four
  CHECK(c.end() == 16);
  CHECK(c.ticks(0) == 16);
  CHECK(c.ticks(3) == 2);
  CHECK(hydro::next_level(1, 4, 2, c) == 4);
  CHECK(hydro::next_level(3, 0, 4, c) == 2);
  CHECK(hydro::next_level(3, 0, 2, c) == 3);  // 2 is no tick of level 2
  CHECK(hydro::next_level(0, 0, 8, c) == 0);
  CHECK(hydro::aligned_level(0, c) == 0);
  CHECK(hydro::aligned_level(8, c) == 1);
  CHECK(hydro::aligned_level(4, c) == 2);
  CHECK(hydro::aligned_level(1, c) == 4);
  const std::vector<int> zones = {2, 5, 1};
  CHECK(hydro::edge_level(0, zones, 0) == 2);
  CHECK(hydro::edge_level(0, zones, 1) == 5);
  CHECK(hydro::edge_level(6, zones, 2) == 6);
  CHECK(hydro::edge_level(0, zones, 3) == 1);
  CHECK(c.duration(2) == 0.125);
  CHECK(c.half_duration(1) == 1.0 / 32.0);
}

TEST_CASE("on one level with no acceleration yet, a block is the global compatible step") {
  GasState g = four_zones();
  GasState global = g;
  const hydro::SchemeParams params{.gravity = false, .compatible = true};
  const double dt = 0.01;
  hydro::ZoneWork gw;
  hydro::CompatibleScratch scratch;
  hydro::compatible_predict(global, params, dt, gw, scratch);
  hydro::compatible_correct(global, params, dt, gw, scratch);
  hydro::BlockGas block;
  const hydro::BlockClock c(0.0, dt, 0);
  block.begin(g);
  hydro::ZoneWork w = sized_work(4);
  for (std::size_t z = 0; z < 4; ++z) block.start_zone(g, params, c, z, 0, c.ticks(0));
  for (std::size_t e = 1; e < 5; ++e) block.start_edge(e, 0, c.ticks(0));
  for (std::size_t e = 1; e < 5; ++e) block.step_edge(g, params, c, e);
  for (std::size_t e = 1; e < 5; ++e) block.commit_edge(g, e);
  for (std::size_t z = 0; z < 4; ++z) block.finish_zone(g, z, w);
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(g.r[k] == global.r[k]);
    CHECK(g.v[k] == global.v[k]);
  }
  for (std::size_t z = 0; z < 4; ++z) {
    CHECK(g.rho[z] == global.rho[z]);
    CHECK(w.work[z] == doctest::Approx(gw.work[z]).epsilon(1e-14));  // summed edge by edge
  }
}

TEST_CASE("work booked between two levels conserves the energy to round-off") {
  GasState g = four_zones();
  const double e0 = kinetic_plus_thermal(g);
  const hydro::SchemeParams params{.gravity = false, .compatible = true};
  hydro::BlockGas block;
  const hydro::BlockClock c(0.0, 0.02, 1);  // two ticks: zones 0, 1 at level 1, 2, 3 at 0
  block.begin(g);
  hydro::ZoneWork w = sized_work(4);
  const std::vector<int> zone_level = {1, 1, 0, 0};
  auto start = [&](hydro::Tick at, const std::vector<std::size_t>& zones,
                   const std::vector<std::size_t>& edges) {
    for (const std::size_t z : zones) block.start_zone(g, params, c, z, at, c.ticks(zone_level[z]));
    for (const std::size_t e : edges)
      block.start_edge(e, at, c.ticks(hydro::edge_level(0, zone_level, e)));
  };
  start(0, {0, 1, 2, 3}, {1, 2, 3, 4});
  CHECK(block.edge_end(2) == 1);  // as fine as zone 1
  CHECK(block.edge_end(3) == 2);
  for (const std::size_t e : {1, 2}) block.step_edge(g, params, c, e);
  for (const std::size_t e : {1, 2}) block.commit_edge(g, e);
  finish_zones(block, g, w, {0, 1});
  start(1, {0, 1}, {1, 2});
  for (std::size_t e = 1; e < 5; ++e) block.step_edge(g, params, c, e);
  for (std::size_t e = 1; e < 5; ++e) block.commit_edge(g, e);
  finish_zones(block, g, w, {0, 1, 2, 3});
  const double e1 = kinetic_plus_thermal(g);
  double kinetic0 = 0.0, kinetic1 = 0.0;
  const GasState g0 = four_zones();
  for (std::size_t k = 0; k < 5; ++k) {
    kinetic0 += 0.5 * g0.dm_edge[k] * g0.v[k] * g0.v[k];
    kinetic1 += 0.5 * g.dm_edge[k] * g.v[k] * g.v[k];
  }
  CHECK(std::abs(kinetic1 - kinetic0) > 1e-4 * e0);  // work was done
  CHECK(std::abs(e1 - e0) < 1e-14 * e0);
}

TEST_CASE("with self-gravity too, the energy of two levels is conserved to round-off") {
  GasState g = four_zones();
  g.m = {0.5, 2.5, 5.5, 9.5, 14.5};  // a core of 0.5 and the zones inside each edge
  const auto energy = [](const GasState& s) {
    double w = 0.0;
    for (std::size_t k = 0; k < s.edges(); ++k) w -= s.dm_edge[k] * s.m[k] / s.r[k];
    return kinetic_plus_thermal(s) + w;
  };
  const double e0 = energy(g);
  const hydro::SchemeParams params{.gravity = true, .compatible = true};
  hydro::BlockGas block;
  const hydro::BlockClock c(0.0, 0.05, 1);
  block.begin(g);
  hydro::ZoneWork w = sized_work(4);
  const std::vector<int> zone_level = {1, 1, 0, 0};
  for (std::size_t z = 0; z < 4; ++z) block.start_zone(g, params, c, z, 0, c.ticks(zone_level[z]));
  for (std::size_t e = 1; e < 5; ++e)
    block.start_edge(e, 0, c.ticks(hydro::edge_level(0, zone_level, e)));
  for (const std::size_t e : {1, 2}) block.step_edge(g, params, c, e);
  for (const std::size_t e : {1, 2}) block.commit_edge(g, e);
  finish_zones(block, g, w, {0, 1});
  for (const std::size_t z : {0, 1}) block.start_zone(g, params, c, z, 1, c.ticks(1));
  for (const std::size_t e : {1, 2}) block.start_edge(e, 1, c.ticks(1));
  for (std::size_t e = 1; e < 5; ++e) block.step_edge(g, params, c, e);
  for (std::size_t e = 1; e < 5; ++e) block.commit_edge(g, e);
  finish_zones(block, g, w, {0, 1, 2, 3});
  CHECK(std::abs(g.r[4] - 5.0) > 1e-3);  // it fell
  CHECK(std::abs(energy(g) - e0) < 1e-14 * std::abs(e0));
}

TEST_CASE("a Sedov blast on block steps: fewer zone updates, energy to round-off, levels") {
  Simulation global(sedov_options(100, "global"));
  Simulation block(sedov_options(100, "block"));
  while (global.state().t < 0.05) global.step();
  long blocks = 0;
  while (block.state().t < 0.05) {
    block.step();
    ++blocks;
  }
  CHECK(block.state().t == doctest::Approx(global.state().t).epsilon(1e-15));
  const auto energy = [](const Simulation& s) {
    const analysis::Energies e =
        analysis::energies(s.state(), hydro::SchemeParams{.gravity = false, .compatible = true});
    return e.kinetic + e.thermal;
  };
  CHECK(energy(block) == doctest::Approx(energy(global)).epsilon(1e-13));
  CHECK(blocks < global.state().step / 4);
  // The shock (the outermost zone above twice the ambient density) in the same zone. Not the
  // edges near the centre: the start of a point blast in one zone is resolved by no step, and
  // there the density of zone 1 differs by 30% between the two runs.
  auto shock_zone = [](const GasState& gas) {
    std::size_t z = gas.zones();
    while (z-- > 0)
      if (gas.rho[z] > 2.0) return z;
    return gas.zones();
  };
  const std::size_t shock = shock_zone(global.state().gas);
  CHECK(shock > 10);
  CHECK(shock < 100);
  CHECK(shock_zone(block.state().gas) == shock);
}

TEST_CASE("block steps need the compatible update") {
  CHECK_THROWS_AS(default_options({"scheme.timesteps=\"block\"", "scheme.energy_update=\"paper\""}),
                  InputError);
}

TEST_CASE("the neighbour limiter wakes sleeping zones, by hand") {
  // Six zones (a block of 16 ticks, depth 4), zone 2 on level 2, the rest on level 0, edges as
  // fine as their zones. At tick 4 zone 2 ends and falls to level 4, so zones 1 and 3 need
  // level 3 at least, 0 and 4 level 2, 5 level 1: all sleep on level 0 and are woken, with
  // their edges.
  sim::BlockSteps b;
  GasState g;
  g.resize(6);
  for (std::size_t k = 0; k < 7; ++k) g.r[k] = 1.0 + static_cast<double>(k);
  for (std::size_t z = 0; z < 6; ++z) {
    g.dm[z] = 1.0;
    g.u[z] = 1.0;
    g.rho[z] = g.dm[z] / (4.0 * pi / 3.0 * (std::pow(g.r[z + 1], 3) - std::pow(g.r[z], 3)));
  }
  hydro::edge_masses(g.dm, g.dm_edge);
  hydro::equation_of_state(5.0 / 3.0, g.rho, g.u, g.p);
  b.clock = hydro::BlockClock(0.0, 1.0, 4);
  b.gas.begin(g);
  b.zone_level = {0, 0, 2, 0, 0, 0};
  b.edge_level = {0, 0, 2, 2, 0, 0, 0};
  const hydro::SchemeParams params{.gravity = false, .compatible = true};
  for (std::size_t z = 0; z < 6; ++z) {
    b.gas.start_zone(g, params, b.clock, z, 0, b.clock.ticks(b.zone_level[z]));
    b.zones_at.add(z, b.zone_level[z]);
  }
  for (std::size_t e = 1; e < 7; ++e) {
    b.gas.start_edge(e, 0, b.clock.ticks(b.edge_level[e]));
    b.edges_at.add(e, b.edge_level[e]);
  }
  b.now = 4;
  b.edges_at.take_from(2, b.ended_edges);  // edges 2, 3 end with zone 2
  b.zones_at.take_from(2, b.ended_zones);
  CHECK(b.ended_zones == std::vector<std::size_t>{2});
  CHECK(b.ended_edges == std::vector<std::size_t>{2, 3});
  b.zone_level[2] = 4;
  CHECK(b.wake_neighbours(0));
  CHECK(b.zone_level == std::vector<int>{2, 3, 4, 3, 2, 1});
  std::vector<std::size_t> zones = b.ended_zones, edges = b.ended_edges;
  std::sort(zones.begin(), zones.end());
  std::sort(edges.begin(), edges.end());
  CHECK(zones == std::vector<std::size_t>{0, 1, 2, 3, 4, 5});
  CHECK(edges == std::vector<std::size_t>{1, 2, 3, 4, 5, 6});
  for (std::size_t z = 0; z < 6; ++z) CHECK(b.gas.zone_end(z) == 4);  // woken now
  for (std::size_t e = 1; e < 7; ++e) CHECK(b.gas.edge_end(e) == 4);
  CHECK(b.zones_at.finest() == -1);  // every zone left its level's list to be restarted
  // Levels already within one of their neighbours' wake nobody.
  b.ended_zones = {2};
  CHECK_FALSE(b.wake_neighbours(0));
}
