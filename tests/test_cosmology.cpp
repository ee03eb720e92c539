#include <cmath>
#include <memory>
#include <stdexcept>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"
#include "onion/core/cosmology.hpp"
#include "onion/core/units.hpp"

using namespace onion;

namespace {
const Units kUnits = Units::from_cgs(cgs::kpc, 1e10 * cgs::M_sun);
}

TEST_CASE("H0 conversion: 50 km/s/Mpc gives t0 = 13.04 Gyr in EdS") {
  const double h0 = hubble_to_code(50.0, kUnits);
  CHECK(h0 / kUnits.time_s() == doctest::Approx(50.0 * cgs::km / cgs::Mpc).epsilon(1e-14));
  const EinsteinDeSitter eds(h0);
  // t0 = 2/(3 H0) = (2/3) 977.8 Gyr / 50 = 13.04 Gyr (the hand value for h = 0.5).
  const double t0_gyr = eds.age() * kUnits.time_s() / (1e9 * cgs::yr);
  CHECK(t0_gyr == doctest::Approx(13.036).epsilon(2e-4));
}

TEST_CASE("EdS relations: H = 2/(3t), t(z) and z(t), rho_H = 1/(6 pi t^2) = 3H^2/(8 pi)") {
  const EinsteinDeSitter eds(hubble_to_code(kDefaultHubble0_km_s_Mpc, kUnits));
  const double t0 = eds.age();
  CHECK(t0 == doctest::Approx(2.0 / (3.0 * eds.hubble0())).epsilon(1e-15));
  CHECK(eds.hubble(t0) == doctest::Approx(eds.hubble0()).epsilon(1e-15));
  CHECK(eds.time_of_redshift(0.0) == doctest::Approx(t0).epsilon(1e-15));
  CHECK(eds.time_of_redshift(3.0) == doctest::Approx(t0 / 8.0).epsilon(1e-15));
  for (double z : {0.0, 0.5, 1.0, 2.0, 24.0, 36.0, 1000.0}) {
    const double t = eds.time_of_redshift(z);
    CHECK(eds.redshift_of_time(t) == doctest::Approx(z).epsilon(1e-12));
    CHECK(eds.hubble(t) == doctest::Approx(2.0 / (3.0 * t)).epsilon(1e-15));
    const double h = eds.hubble(t);
    CHECK(eds.background_density(t) == doctest::Approx(1.0 / (6.0 * pi * t * t)).epsilon(1e-15));
    CHECK(eds.background_density(t) == doctest::Approx(3.0 * h * h / (8.0 * pi)).epsilon(1e-14));
    CHECK(eds.scale_factor(t) == doctest::Approx(1.0 / (1.0 + z)).epsilon(1e-12));
    CHECK(eds.growth_factor(z) == doctest::Approx(1.0 / (1.0 + z)).epsilon(1e-15));
    CHECK(eds.redshift_of_growth(eds.growth_factor(z)) == doctest::Approx(z).epsilon(1e-12));
  }
  // H = a'/a with a = (t/t0)^(2/3): a centred difference of ln a.
  const double t = 0.3 * t0;
  const double dt = 1e-5 * t;
  const double dlna = std::log(eds.scale_factor(t + dt)) - std::log(eds.scale_factor(t - dt));
  CHECK(dlna / (2.0 * dt) == doctest::Approx(eds.hubble(t)).epsilon(1e-8));
}

TEST_CASE("factory: EdS by name, unknown names and unsupported parameters rejected") {
  const auto c = make_cosmology(CosmologyParams{}, kUnits);
  REQUIRE(c != nullptr);
  CHECK(c->name() == "einstein-de-sitter");
  CHECK(c->hubble0() == doctest::Approx(hubble_to_code(50.0, kUnits)).epsilon(1e-15));
  CosmologyParams p;
  p.model = "einstein-de-sitter";
  p.h0_km_s_Mpc = 70.0;
  CHECK(make_cosmology(p, kUnits)->hubble0() ==
        doctest::Approx(hubble_to_code(70.0, kUnits)).epsilon(1e-15));
  p.model = "lambda";
  CHECK_THROWS_AS((void)make_cosmology(p, kUnits), std::invalid_argument);
  p.model = "eds";
  p.omega_m = 0.3;
  CHECK_THROWS_AS((void)make_cosmology(p, kUnits), std::invalid_argument);
  p.omega_m = 1.0;
  p.h0_km_s_Mpc = 0.0;
  CHECK_THROWS_AS((void)make_cosmology(p, kUnits), std::invalid_argument);
  const EinsteinDeSitter eds(1.0);
  CHECK_THROWS_AS((void)eds.time_of_redshift(-1.0), std::invalid_argument);
  CHECK_THROWS_AS((void)eds.hubble(0.0), std::invalid_argument);
}

TEST_CASE("flat Lambda-CDM: the closed-form age, H, D = a early, f, and Delta_vir") {
  const Friedmann lcdm("lcdm", hubble_to_code(67.66, kUnits), 0.3111, 1.0 - 0.3111);
  const double h0 = lcdm.hubble0(), ol = 1.0 - 0.3111, om = 0.3111;
  // t(a) = 2 / (3 H0 sqrt(Omega_L)) asinh(sqrt(Omega_L / Omega_m) a^(3/2))
  for (const double z : {0.0, 0.5, 2.0, 10.0, 300.0}) {
    const double a = 1.0 / (1.0 + z);
    const double t =
        2.0 / (3.0 * h0 * std::sqrt(ol)) * std::asinh(std::sqrt(ol / om) * std::pow(a, 1.5));
    CHECK(lcdm.time_of_redshift(z) == doctest::Approx(t).epsilon(1e-13));
    CHECK(lcdm.redshift_of_time(t) == doctest::Approx(z).epsilon(1e-12));
    CHECK(lcdm.hubble(t) == doctest::Approx(h0 * std::sqrt(om / (a * a * a) + ol)).epsilon(1e-12));
    CHECK(lcdm.redshift_of_growth(lcdm.growth_factor(z)) == doctest::Approx(z).epsilon(1e-10));
  }
  CHECK(lcdm.age() == doctest::Approx(lcdm.time_of_redshift(0.0)).epsilon(1e-15));
  CHECK(lcdm.growth_factor(0.0) == doctest::Approx(1.0).epsilon(1e-15));
  // Deep in matter domination D grows as a, f -> 1 and Delta_vir -> 18 pi^2.
  const double ratio = lcdm.growth_factor(999.0) / lcdm.growth_factor(1999.0);
  CHECK(ratio == doctest::Approx(2000.0 / 1000.0).epsilon(1e-6));
  CHECK(lcdm.growth_rate(1000.0) == doctest::Approx(1.0).epsilon(1e-7));
  CHECK(lcdm.virial_overdensity(1000.0) == doctest::Approx(18.0 * pi * pi).epsilon(1e-6));
  // Today: f ~ Omega_m^0.55 (Linder 2005) to 0.5%, Bryan & Norman's 82 x - 39 x^2.
  CHECK(lcdm.growth_rate(0.0) == doctest::Approx(std::pow(om, 0.55)).epsilon(5e-3));
  const double x = om - 1.0;
  CHECK(lcdm.virial_overdensity(0.0) ==
        doctest::Approx(18.0 * pi * pi + 82.0 * x - 39.0 * x * x).epsilon(1e-14));
  CHECK(lcdm.background_density(lcdm.age()) ==
        doctest::Approx(om * lcdm.critical_density(lcdm.age())).epsilon(1e-12));
}

TEST_CASE("the factory's models and their refusals") {
  CosmologyParams p;
  p.model = "lcdm";
  p.omega_m = 0.3;
  p.omega_lambda = 0.7;
  CHECK(make_cosmology(p, kUnits)->name() == "lcdm");
  p.omega_lambda = 0.6;  // not flat
  CHECK_THROWS_AS((void)make_cosmology(p, kUnits), std::invalid_argument);
  p.model = "open";
  p.omega_lambda = 0.0;
  CHECK(make_cosmology(p, kUnits)->name() == "open");
  p.omega_lambda = 0.1;
  CHECK_THROWS_AS((void)make_cosmology(p, kUnits), std::invalid_argument);
  p.omega_lambda = 0.0;
  p.omega_m = 1.0;  // not open
  CHECK_THROWS_AS((void)make_cosmology(p, kUnits), std::invalid_argument);
  CHECK(cosmology_defaults("lcdm").h0_km_s_Mpc == 67.66);
  CHECK_THROWS_AS((void)cosmology_defaults("lambda"), std::invalid_argument);
  CHECK_THROWS_AS(Friedmann("x", 1.0, 0.0, 0.5), std::invalid_argument);
}
