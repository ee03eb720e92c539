#include <cmath>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/setup/polytrope.hpp"

using namespace onion;

TEST_CASE("Lane-Emden constants") {
  // Chandrasekhar (1939), Table 4: n = 1.5: xi_1 = 3.65375, -xi^2 theta' = 2.71406;
  // n = 1 has the closed form theta = sin(xi)/xi, xi_1 = pi, mass coefficient pi.
  const setup::LaneEmden n15(1.5);
  CHECK(n15.xi1() == doctest::Approx(3.65375374).epsilon(1e-8));
  CHECK(n15.mass_coefficient() == doctest::Approx(2.71405512).epsilon(1e-8));
  const setup::LaneEmden n1(1.0);
  CHECK(n1.xi1() == doctest::Approx(pi).epsilon(1e-10));
  CHECK(n1.mass_coefficient() == doctest::Approx(pi).epsilon(1e-10));
  std::vector<double> theta, mass;
  n1.evaluate({0.5, 1.0, 2.0}, theta, mass);
  CHECK(theta[1] == doctest::Approx(std::sin(1.0)).epsilon(1e-11));
  CHECK(mass[2] == doctest::Approx(std::sin(2.0) - 2.0 * std::cos(2.0)).epsilon(1e-11));
}

TEST_CASE("sampled polytrope has the right mass and is near hydrostatic equilibrium") {
  const setup::LaneEmden le(1.5);
  State s;
  setup::sample_polytrope(le, 1.0, 1.0, 500, s.gas);
  hydro::SchemeParams params;
  hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
  gravity::interior_mass_gas_only(s);
  hydro::equation_of_state(params.gamma, s.gas.rho, s.gas.u, s.gas.p);
  hydro::edge_acceleration(s.gas, params, s.gas.accel);
  CHECK(s.gas.m.back() == doctest::Approx(1.0).epsilon(1e-12));
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < s.gas.edges(); ++i)
    worst = std::max(worst, std::abs(s.gas.accel[i]) * s.gas.r[i] * s.gas.r[i] / s.gas.m[i]);
  MESSAGE("largest |a| r^2 / m of the sampled polytrope: " << worst);
  CHECK(worst < 1e-2);
}

TEST_CASE("radial modes of the n = 1.5 polytrope") {
  const setup::LaneEmden le(1.5);
  State s;
  setup::sample_polytrope(le, 1.0, 1.0, 500, s.gas);
  hydro::SchemeParams params;
  hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
  gravity::interior_mass_gas_only(s);
  hydro::equation_of_state(params.gamma, s.gas.rho, s.gas.u, s.gas.p);
  const auto modes = setup::radial_modes(s.gas, params, 3);
  MESSAGE("omega_1 = " << modes[0].omega << ", omega_2 = " << modes[1].omega << ", omega_3 = " << modes[2].omega);
  CHECK(modes[0].omega == doctest::Approx(1.645).epsilon(1e-3));
  CHECK(modes[1].omega == doctest::Approx(3.547).epsilon(1e-3));
}
