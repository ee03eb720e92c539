#include <cmath>
#include <limits>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"
#include "onion/hydro/timestep.hpp"

using namespace onion;

namespace {

// Three zones; values chosen so that each criterion can be worked out by hand.
GasState three_zones() {
  GasState g;
  g.resize(3);
  g.r = {1.0, 2.0, 2.5, 4.0};
  g.v = {0.0, -1.0, 1.0, 1.5};
  g.m = {1.0, 2.0, 3.0, 4.0};
  g.u = {0.9, 0.0, 10.0};
  g.rho = {1.0, 1.0, 1.0};
  return g;
}

}  // namespace

TEST_CASE("each criterion of eqs (19)-(22) by hand") {
  const GasState g = three_zones();
  // eq (19): c_d sqrt(pi^2 r^3 / (4 m)) over the edges that move (not the wall, edge 0, where
  // it would be pi/2); smallest at edge 1: sqrt(pi^2 8 / 8) = pi.
  const hydro::Timestep dyn = hydro::dynamical_timestep(g, 0.01);
  CHECK(dyn.dt == doctest::Approx(0.01 * pi));
  CHECK(dyn.index == 1);
  CHECK(dyn.limiter == hydro::Limiter::dynamical);
  // eq (20): c_C dr / sqrt(gamma (gamma-1) u); zone 1 is cold (no limit); zone 0: 1/sqrt(1) = 1,
  // zone 2: 1.5 / sqrt(10 * 10/9) = 0.45.
  const hydro::Timestep cour = hydro::courant_timestep(g, 0.2, 5.0 / 3.0);
  CHECK(cour.dt == doctest::Approx(0.2 * 0.45));
  CHECK(cour.index == 2);
  // eq (22): c_v |dr / dv|: zone 0: 1/1, zone 1: 0.5/2 = 0.25, zone 2: 1.5/0.5 = 3.
  const hydro::Timestep vel = hydro::velocity_timestep(g, 0.05);
  CHECK(vel.dt == doctest::Approx(0.05 * 0.25));
  CHECK(vel.index == 1);
  // eq (21): c_c |u rho / (Gamma - Lambda)|: zone 0: 0.1 * 1, zone 2: 0.1 * 10 / 100.
  const std::vector<double> net = {-0.9, 0.0, 100.0};
  const std::vector<std::size_t> zones = {0, 1, 2}, first = {0};
  const hydro::Timestep cool = hydro::cooling_timestep(g, net, zones, 0.1);
  CHECK(cool.dt == doctest::Approx(0.1 * 0.1));
  CHECK(cool.index == 2);
  CHECK(hydro::cooling_timestep(g, net, first, 0.1).index == 0);  // only the zones listed
}

TEST_CASE("the acceleration criterion: only zones that the accelerations close") {
  GasState g = three_zones();
  // c_acc (dr / -(a_{k+1} - a_k))^(1/2): zone 0 opens (da = +3), zone 1: (0.5 / 2)^(1/2) = 0.5,
  // zone 2: (1.5 / 6)^(1/2) = 0.5, the first of the two is reported.
  g.accel = {0.0, 3.0, 1.0, -5.0};
  const hydro::Timestep acc = hydro::acceleration_timestep(g, 0.2);
  CHECK(acc.dt == doctest::Approx(0.2 * 0.5));
  CHECK(acc.index == 1);
  CHECK(acc.limiter == hydro::Limiter::acceleration);
  g.accel = {0.0, 0.0, 1.0, 2.0};  // nothing closes: no limit
  CHECK(std::isinf(hydro::acceleration_timestep(g, 0.2).dt));
  // A hot zone at rest next to a cold thin one (the wall's cushion after a sheet sank through
  // it): eq (22) sees no relative motion, eq (20) only the thin zone's own sound speed.
  hydro::TimestepParams p;
  p.gravity = false;
  g.v = {0.0, 0.0, 0.0, 0.0};
  g.u = {1e4, 1e-6, 1e-6};
  g.r = {1.0, 1.001, 1.001001, 2.0};
  g.accel = {0.0, 1e6, 0.0, 0.0};
  const hydro::Timestep dt = hydro::gas_timestep(g, p);
  CHECK(dt.limiter == hydro::Limiter::acceleration);
  CHECK(dt.index == 1);
  CHECK(dt.dt == doctest::Approx(0.2 * std::sqrt(1e-6 / 1e6)));
}

TEST_CASE("eq (18): the smallest criterion binds and is recorded") {
  const GasState g = three_zones();
  hydro::TimestepParams p;
  const hydro::Timestep dt = hydro::gas_timestep(g, p);
  CHECK(dt.limiter == hydro::Limiter::velocity);  // 0.0125 < 0.0314 (dyn) < 0.09 (Courant)
  CHECK(dt.dt == doctest::Approx(0.0125));
  p.dt_max = 0.001;
  CHECK(hydro::gas_timestep(g, p).limiter == hydro::Limiter::maximum);
  p.dt_max = std::numeric_limits<double>::infinity();
  p.c_vel = 1.0;
  CHECK(hydro::gas_timestep(g, p).limiter == hydro::Limiter::dynamical);
  p.gravity = false;  // without gravity eq (19) does not apply
  CHECK(hydro::gas_timestep(g, p).limiter == hydro::Limiter::courant);
}
