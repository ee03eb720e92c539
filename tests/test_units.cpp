#include <cmath>
#include <stdexcept>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"
#include "onion/core/units.hpp"

using namespace onion;

TEST_CASE("time unit follows from G = 1") {
  const Units u = Units::from_cgs(cgs::kpc, 1e10 * cgs::M_sun);
  // G M t^2 / L^3 = 1 by construction.
  CHECK(cgs::G * u.mass_g * u.time_s() * u.time_s() / std::pow(u.length_cm, 3) ==
        doctest::Approx(1.0).epsilon(1e-14));
  // 1 kpc and 1e10 Msun: the time unit is 4.714 Myr (a standard hand value).
  CHECK(u.time_s() / (1e6 * cgs::yr) == doctest::Approx(4.7148).epsilon(2e-4));
  // ... and the velocity unit 207.4 km/s.
  CHECK(u.velocity_cm_s() / cgs::km == doctest::Approx(207.4).epsilon(1e-3));
}

TEST_CASE("derived units are consistent") {
  const Units u = Units::from_cgs(3.0, 5.0);
  CHECK(u.density_g_cm3() == doctest::Approx(5.0 / 27.0));
  CHECK(u.pressure_cgs() == doctest::Approx(u.density_g_cm3() * u.specific_energy_cgs()));
  CHECK(u.energy_erg() == doctest::Approx(u.mass_g * u.velocity_cm_s() * u.velocity_cm_s()));
}

TEST_CASE("non-positive units are rejected") {
  CHECK_THROWS_AS(Units::from_cgs(0.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(Units::from_cgs(1.0, -2.0), std::invalid_argument);
}
