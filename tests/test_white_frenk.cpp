#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <doctest/doctest.h>

#include "onion/analysis/white_frenk.hpp"
#include "onion/core/constants.hpp"
#include "onion/input/options.hpp"

using namespace onion;
using namespace onion::analysis;

namespace {

std::unique_ptr<cooling::CoolingModel> cie_cooling(CoolingMethod method) {
  CoolingOptions o;
  o.method = method;
  return cooling::make_cooling_model(o, 5.0 / 3.0);
}

}  // namespace

TEST_CASE("white_frenk: the virial radius and velocity of an 18 pi^2 halo in Einstein-de Sitter") {
  auto cooling = cie_cooling(CoolingMethod::direct);
  WhiteFrenkHalo halo;
  halo.total_mass_msun = 1e12;
  const WhiteFrenkEstimate e = white_frenk(halo, *cooling);
  // By hand: H0 = 50 km/s/Mpc, rho_crit = 3 H0^2 / (8 pi G), r = (3 M / (4 pi 178 rho_crit))^(1/3).
  const double h0 = 50.0 * 1e5 / 3.0856775814913673e24;
  const double rho = 3.0 * h0 * h0 / (8.0 * pi * 6.67430e-8);
  const double r = std::cbrt(3.0 * 1e12 * 1.98847e33 / (4.0 * pi * 178.0 * rho));
  CHECK(e.r_vir_cm == doctest::Approx(r).epsilon(1e-12));
  CHECK(e.v_c_cm_s ==
        doctest::Approx(std::sqrt(6.67430e-8 * 1e12 * 1.98847e33 / r)).epsilon(1e-12));
  CHECK(e.t_available_s == doctest::Approx(2.0 / (3.0 * h0)).epsilon(1e-12));
}

TEST_CASE("white_frenk: T_vir = mu m_p V_c^2 / (2 k) with mu of the gas at T_vir") {
  auto cooling = cie_cooling(CoolingMethod::direct);
  for (double m : {1e9, 1e12, 1e15}) {
    WhiteFrenkHalo halo;
    halo.total_mass_msun = m;
    const WhiteFrenkEstimate e = white_frenk(halo, *cooling);
    CHECK(e.temperature ==
          doctest::Approx(e.mu * cgs::m_p * e.v_c_cm_s * e.v_c_cm_s / (2.0 * cgs::k_B))
              .epsilon(1e-12));
    const double u = 1.5 * cgs::k_B * e.temperature / (e.mu * cgs::m_p);
    CHECK(cooling->temperature(1e-27, u) == doctest::Approx(e.temperature).epsilon(1e-9));
  }
  WhiteFrenkHalo hot;
  hot.total_mass_msun = 1e15;  // fully ionized: mu = 1 / (2 X + 3 (1 - X) / 4)
  CHECK(white_frenk(hot, *cooling).mu ==
        doctest::Approx(1.0 / (2 * 0.76 + 0.75 * 0.24)).epsilon(1e-6));
}

TEST_CASE("white_frenk: the gas at r_cool cools in exactly the time available") {
  // An independent route to the same number: the isothermal sphere's density at r_cool and the
  // cooling model's own t_cool there.
  auto cooling = cie_cooling(CoolingMethod::table);
  for (double m : {1e13, 1e14, 1e16}) {
    WhiteFrenkHalo halo;
    halo.total_mass_msun = m;
    halo.gas_fraction = 0.1;
    const WhiteFrenkEstimate e = white_frenk(halo, *cooling);
    REQUIRE(e.r_cool_over_r_vir < 1.0);
    const double r = e.r_cool_over_r_vir * e.r_vir_cm;
    const double rho = halo.gas_fraction * e.v_c_cm_s * e.v_c_cm_s / (4.0 * pi * cgs::G * r * r);
    const double u = 1.5 * cgs::k_B * e.temperature / (e.mu * cgs::m_p);
    CHECK(cooling->cooling_time(rho, u) == doctest::Approx(e.t_available_s).epsilon(1e-9));
    CHECK(e.cooled_gas_msun == doctest::Approx(0.1 * m * e.r_cool_over_r_vir).epsilon(1e-12));
  }
}

TEST_CASE("white_frenk: no cooled gas below 1e4 K, all of it where r_cool > r_vir") {
  auto cooling = cie_cooling(CoolingMethod::table);
  WhiteFrenkHalo small;
  small.total_mass_msun = 1e7;  // T_vir ~ 600 K
  CHECK(white_frenk(small, *cooling).temperature < 1e4);
  CHECK(white_frenk(small, *cooling).cooled_gas_msun < 1e-6 * small.total_mass_msun);
  WhiteFrenkHalo mid;
  mid.total_mass_msun = 1e10;
  const WhiteFrenkEstimate e = white_frenk(mid, *cooling);
  CHECK(e.r_cool_over_r_vir > 1.0);
  CHECK(e.cooled_gas_msun == doctest::Approx(1e10).epsilon(1e-12));
}

TEST_CASE("white_frenk: bad halo parameters are refused") {
  auto cooling = cie_cooling(CoolingMethod::table);
  WhiteFrenkHalo halo;
  halo.total_mass_msun = -1.0;
  CHECK_THROWS_AS((void)white_frenk(halo, *cooling), std::invalid_argument);
  halo.total_mass_msun = 1e12;
  halo.gas_fraction = 0.0;
  CHECK_THROWS_AS((void)white_frenk(halo, *cooling), std::invalid_argument);
}
