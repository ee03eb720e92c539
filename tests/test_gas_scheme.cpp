#include <algorithm>
#include <cmath>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/problems/polytrope.hpp"
#include "onion/problems/problem.hpp"

using namespace onion;

namespace {

// Two zones between edges at r = 1, 2, 3 with masses 4 and 6 and a core of mass 0.5 inside
// the wall; the edges move inwards at 0, -1, -2 (the wall at r = 1 stays).
State two_zones() {
  State s;
  s.gas.resize(2);
  s.gas.r = {1.0, 2.0, 3.0};
  s.gas.v = {0.0, -1.0, -2.0};
  s.gas.dm = {4.0, 6.0};
  s.gas.u = {1.0, 0.5};
  s.gas.rho = {4.0 / (4.0 * pi / 3.0 * 7.0), 6.0 / (4.0 * pi / 3.0 * 19.0)};
  s.core_mass = 0.5;
  hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
  hydro::equation_of_state(5.0 / 3.0, s.gas.rho, s.gas.u, s.gas.p);
  return s;
}

}  // namespace

TEST_CASE("edge masses, eq (13)") {
  const State s = two_zones();
  CHECK(s.gas.dm_edge[0] == 2.0);
  CHECK(s.gas.dm_edge[1] == 5.0);
  CHECK(s.gas.dm_edge[2] == 3.0);
}

TEST_CASE("interior masses include the core") {
  State s = two_zones();
  gravity::interior_mass_gas_only(s);
  CHECK(s.gas.m[0] == 0.5);
  CHECK(s.gas.m[1] == 4.5);
  CHECK(s.gas.m[2] == 10.5);
}

TEST_CASE("drift, density, viscosity, energy and pressure against hand-computed values") {
  // Values computed by hand (in Python, from eqs 10, 11, 15, 14 and 4 as written in the paper
  // with P = p^n + q^{n+1}) for dt = 0.1 and zero acceleration.
  State s = two_zones();
  hydro::SchemeParams params;
  hydro::drift(s.gas, 0.1);
  CHECK(s.gas.r[1] == doctest::Approx(1.9).epsilon(1e-15));
  CHECK(s.gas.r[2] == doctest::Approx(2.8).epsilon(1e-15));
  hydro::update_zones(s.gas, params);
  const double expected[2][4] = {
      {0.16298509277203829, 0.59409264082828972, 1.8185196878969339, 0.19759440002643996},
      {0.09490455759802946, 0.33611462477976323, 1.4853302967476485, 0.093976409799856941}};
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(s.gas.rho[i] == doctest::Approx(expected[i][0]).epsilon(1e-13));
    CHECK(s.gas.q[i] == doctest::Approx(expected[i][1]).epsilon(1e-13));
    CHECK(s.gas.u[i] == doctest::Approx(expected[i][2]).epsilon(1e-13));
    CHECK(s.gas.p[i] == doctest::Approx(expected[i][3]).epsilon(1e-13));
  }
  // eq (9): the bracket at each edge, free surface outside, the wall at edge 0.
  gravity::interior_mass_gas_only(s);
  hydro::edge_acceleration(s.gas, params, s.gas.accel);
  CHECK(s.gas.accel[0] == 0.0);
  CHECK(s.gas.accel[1] == doctest::Approx(2.0341940905512894).epsilon(1e-13));
  CHECK(s.gas.accel[2] == doctest::Approx(12.784953410172577).epsilon(1e-13));
}

TEST_CASE("no viscosity in expanding zones") {
  State s = two_zones();
  s.gas.v = {0.0, 1.0, 3.0};  // v grows outwards
  hydro::drift(s.gas, 0.01);
  hydro::update_zones(s.gas, hydro::SchemeParams{});
  CHECK(s.gas.q[0] == 0.0);
  CHECK(s.gas.q[1] == 0.0);
  // v_{i+1} < v_i but r^2 v grows outwards: the zone expands, so q stays off too.
  State t = two_zones();
  t.gas.v = {0.0, 1.0, 0.9};
  hydro::drift(t.gas, 0.01);
  hydro::update_zones(t.gas, hydro::SchemeParams{});
  CHECK(t.gas.q[1] == 0.0);
}

TEST_CASE("kick: eq (9) with the wall fixed, and the damping of the relaxation") {
  State s = two_zones();
  s.gas.accel = {5.0, 2.0, -1.0};
  hydro::kick(s.gas, 0.5, 0.0);
  CHECK(s.gas.v[0] == 0.0);
  CHECK(s.gas.v[1] == doctest::Approx(0.0));
  CHECK(s.gas.v[2] == doctest::Approx(-2.5));
  // With -v/t_relax taken time-centred: v' = (v (1 - h) + a dt) / (1 + h), h = dt / (2 t_relax).
  State d = two_zones();
  d.gas.accel = {0.0, 0.0, 0.0};
  hydro::kick(d.gas, 0.5, 1.0);
  CHECK(d.gas.v[2] == doctest::Approx(-2.0 * 0.75 / 1.25));
}

TEST_CASE("uniform gas held by an equal external pressure stays at rest without gravity") {
  State s;
  s.gas.resize(20);
  for (std::size_t i = 0; i <= 20; ++i) s.gas.r[i] = 1.0 + 0.1 * static_cast<double>(i);
  for (std::size_t i = 0; i < 20; ++i) {
    const double vol = 4.0 * pi / 3.0 * (std::pow(s.gas.r[i + 1], 3) - std::pow(s.gas.r[i], 3));
    s.gas.rho[i] = 2.0;
    s.gas.dm[i] = 2.0 * vol;
    s.gas.u[i] = 3.0;
  }
  hydro::SchemeParams params;
  params.gravity = false;
  params.p_ext = (params.gamma - 1.0) * 2.0 * 3.0;
  hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
  hydro::equation_of_state(params.gamma, s.gas.rho, s.gas.u, s.gas.p);
  gravity::interior_mass_gas_only(s);
  hydro::edge_acceleration(s.gas, params, s.gas.accel);
  for (int n = 0; n < 100; ++n) hydro::advance(s, params, 1e-3, gravity::interior_mass_gas_only);
  for (std::size_t i = 0; i <= 20; ++i) CHECK(std::abs(s.gas.v[i]) < 1e-12);
  // With a free surface instead, the outer edge is pushed outwards.
  params.p_ext = 0.0;
  hydro::edge_acceleration(s.gas, params, s.gas.accel);
  hydro::advance(s, params, 1e-3, gravity::interior_mass_gas_only);
  CHECK(s.gas.v[20] > 0.0);
}

TEST_CASE(
    "the step with the energy apart (update_zones_work, then eq 14) is the adiabatic step to the "
    "bit") {
  // A 15% mode 2 of the polytrope shocks its outer shells within a few periods: q, expanding
  // and shrinking zones all occur.
  Options o;
  o.initial.n_shells = 100;
  o.problem<problems::PolytropeOptions>().mode = 2;
  o.problem<problems::PolytropeOptions>().amplitude = 0.15;
  o.problem<problems::PolytropeOptions>().relax_time = 0.0;
  State fused = problems::initial_state(o), split = fused;
  const hydro::SchemeParams params = problems::scheme_params(o);
  hydro::ZoneWork work;
  double rho_checked = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const double dt = hydro::gas_timestep(fused.gas, problems::timestep_params(o)).dt;
    hydro::advance(fused, params, dt, gravity::interior_mass_gas_only);
    // The step loop's order (Simulation::step) with eq (14) as the energy.
    GasState& gas = split.gas;
    hydro::kick(gas, 0.5 * (split.dt_prev + dt), params.t_relax);
    hydro::drift(gas, dt);
    hydro::update_zones_work(gas, params, work);
    for (std::size_t i = 0; i < gas.zones(); ++i) gas.u[i] += work.work[i];
    rho_checked += work.rho_old[3];
    hydro::equation_of_state(params.gamma, gas.rho, gas.u, gas.p);
    gravity::interior_mass_gas_only(split);
    hydro::edge_acceleration(gas, params, gas.accel);
    split.advance_clock(dt);
  }
  CHECK(rho_checked > 0.0);
  CHECK(fused.gas.r == split.gas.r);
  CHECK(fused.gas.v == split.gas.v);
  CHECK(fused.gas.u == split.gas.u);
  CHECK(fused.gas.p == split.gas.p);
  CHECK(fused.gas.q == split.gas.q);
  CHECK(fused.gas.rho == split.gas.rho);
  CHECK(*std::max_element(fused.gas.q.begin(), fused.gas.q.end()) > 0.0);
}

namespace {

// Spherical Noh on a grid: N zones of equal width in r in [0, 1], rho = 1, u = 1e-6, v = -1
// (the centre at rest), no gravity, a free surface.
State noh_state(std::size_t n) {
  State s;
  s.gas.resize(n);
  for (std::size_t i = 0; i <= n; ++i) s.gas.r[i] = static_cast<double>(i) / static_cast<double>(n);
  for (std::size_t i = 1; i <= n; ++i) s.gas.v[i] = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    s.gas.rho[i] = 1.0;
    s.gas.dm[i] = 4.0 * pi / 3.0 * (std::pow(s.gas.r[i + 1], 3) - std::pow(s.gas.r[i], 3));
    s.gas.u[i] = 1e-6;
  }
  hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
  hydro::equation_of_state(5.0 / 3.0, s.gas.rho, s.gas.u, s.gas.p);
  gravity::interior_mass_gas_only(s);
  return s;
}

double kinetic_plus_thermal(const GasState& gas) {
  double e = 0.0;
  for (std::size_t i = 0; i < gas.edges(); ++i) e += 0.5 * gas.dm_edge[i] * gas.v[i] * gas.v[i];
  for (std::size_t i = 0; i < gas.zones(); ++i) e += gas.dm[i] * gas.u[i];
  return e;
}

// One step of [scheme] energy_update = "compatible" as Simulation::step takes it, the energy
// being eq (14)'s work alone.
void compatible_adiabatic_step(State& s, const hydro::SchemeParams& params, double dt,
                               hydro::ZoneWork& work, hydro::CompatibleScratch& scratch) {
  hydro::compatible_predict(s.gas, params, dt, work, scratch);
  hydro::compatible_correct(s.gas, params, dt, work, scratch);
  for (std::size_t i = 0; i < s.gas.zones(); ++i) s.gas.u[i] += work.work[i];
  hydro::equation_of_state(params.gamma, s.gas.rho, s.gas.u, s.gas.p);
  s.advance_clock(dt);
}

}  // namespace

TEST_CASE(
    "compatible update: the total energy of a Noh shock kept to round-off; eq (14) loses it") {
  hydro::SchemeParams params;
  params.gravity = false;
  State compatible = noh_state(200), paper = compatible;
  const double e0 = kinetic_plus_thermal(compatible.gas);
  hydro::ZoneWork work;
  hydro::CompatibleScratch scratch;
  hydro::TimestepParams dt_params;
  dt_params.gravity = false;
  auto dt_of = [&](const State& s) {
    return std::min(hydro::gas_timestep(s.gas, dt_params).dt, 0.3 - s.t);
  };
  double worst = 0.0;
  while (compatible.t < 0.3) {  // the shock is at r = 0.1, 20 zones out
    compatible_adiabatic_step(compatible, params, dt_of(compatible), work, scratch);
    worst = std::max(worst, std::abs(kinetic_plus_thermal(compatible.gas) - e0) / e0);
  }
  CHECK(worst < 1e-13);
  CHECK(*std::max_element(compatible.gas.q.begin(), compatible.gas.q.end()) > 0.0);
  // Behind the shock (at r = 0.1) the gas has u = v^2/2 = 0.5; in front it is still cold. (Its
  // density, 64, is reached only at higher resolution: these equal-width zones put little
  // mass near the centre, where wall heating lowers it.)
  for (const std::size_t i : {40, 60, 70}) {
    CAPTURE(i);
    CHECK(compatible.gas.r[i] < 0.1);
    CHECK(compatible.gas.u[i] == doctest::Approx(0.5).epsilon(0.1));
  }
  CHECK(compatible.gas.r[90] > 0.1);
  CHECK(compatible.gas.u[90] < 1e-5);
  hydro::edge_acceleration(paper.gas, params, paper.gas.accel);
  while (paper.t < 0.3)
    hydro::advance(paper, params, dt_of(paper), gravity::interior_mass_gas_only);
  CHECK(std::abs(kinetic_plus_thermal(paper.gas) - e0) / e0 > 1e-4);
}

TEST_CASE("compatible update: second order in dt on a smooth flow") {
  // A shell of gas between r = 0.5 and 1.5 with a smooth pressure bump, held outside by the
  // mean pressure: sound waves and no shock within t = 0.2 (q off to keep the flow smooth).
  hydro::SchemeParams params;
  params.gravity = false;
  params.c_q = 0.0;
  params.p_ext = (params.gamma - 1.0) * 1.0;
  const std::size_t n = 40;
  State s0;
  s0.gas.resize(n);
  for (std::size_t i = 0; i <= n; ++i) s0.gas.r[i] = 0.5 + static_cast<double>(i) / n;
  for (std::size_t i = 0; i < n; ++i) {
    const double rc = 0.5 * (s0.gas.r[i] + s0.gas.r[i + 1]);
    s0.gas.rho[i] = 1.0;
    s0.gas.dm[i] = 4.0 * pi / 3.0 * (std::pow(s0.gas.r[i + 1], 3) - std::pow(s0.gas.r[i], 3));
    s0.gas.u[i] = 1.0 + 0.2 * std::cos(pi * (rc - 1.0));
  }
  hydro::edge_masses(s0.gas.dm, s0.gas.dm_edge);
  hydro::equation_of_state(params.gamma, s0.gas.rho, s0.gas.u, s0.gas.p);
  auto run = [&](int steps) {
    State s = s0;
    hydro::ZoneWork work;
    hydro::CompatibleScratch scratch;
    for (int k = 0; k < steps; ++k)
      compatible_adiabatic_step(s, params, 0.2 / steps, work, scratch);
    return s;
  };
  const State a = run(25), b = run(50), c = run(100);
  double e_ab = 0.0, e_bc = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    e_ab = std::max(e_ab, std::abs(a.gas.u[i] - b.gas.u[i]));
    e_bc = std::max(e_bc, std::abs(b.gas.u[i] - c.gas.u[i]));
  }
  for (std::size_t i = 0; i <= n; ++i) {
    e_ab = std::max(e_ab, std::abs(a.gas.r[i] - b.gas.r[i]));
    e_bc = std::max(e_bc, std::abs(b.gas.r[i] - c.gas.r[i]));
  }
  CAPTURE(e_ab);
  CAPTURE(e_bc);
  CHECK(e_bc > 0.0);
  CHECK(e_ab / e_bc == doctest::Approx(4.0).epsilon(0.1));  // first order would give 2
}
