// Ionization equilibrium (KWH eqs 33-38): its limits, its balance equations to machine
// precision, and that it never fails over 1e3-1e9 K and 1e-8-1e6 cm^-3.
#include <algorithm>
#include <cmath>
#include <limits>

#include <doctest/doctest.h>

#include "onion/cooling/equilibrium.hpp"
#include "onion/cooling/photoionization.hpp"
#include "onion/cooling/rates.hpp"

using namespace onion::cooling;

namespace {

const Composition composition{};
const double y_he = composition.helium_per_hydrogen();
constexpr double eps = std::numeric_limits<double>::epsilon();

// The relative residuals of each balance, at the electron fraction the solution reports:
// H:    x_HI (Gamma_e n_e + Gamma_g) = alpha_HII n_e x_HII
// He:   x_HeI (Gamma_eHeI n_e + Gamma_gHeI) = (alpha_HeII + alpha_d) n_e x_HeII
//       x_HeII (Gamma_eHeII n_e + Gamma_gHeII) = alpha_HeIII n_e x_HeIII
// and the electrons: x_e = x_HII + x_HeII + 2 x_HeIII, conservation of H and He.
double worst_residual(const Abundances& x, const RateCoefficients& k, const PhotoRates& p,
                      double n_H) {
  const double ne = x.e * n_H;
  const auto balance = [](double out, double in) {
    const double scale = std::max(std::abs(out), std::abs(in));
    return scale > 0.0 ? std::abs(out - in) / scale : 0.0;
  };
  double r = 0.0;
  r = std::max(r, balance(x.HI * (k.gamma_eHI * ne + p.gamma_HI), k.alpha_HII * ne * x.HII));
  r = std::max(r, balance(x.HeI * (k.gamma_eHeI * ne + p.gamma_HeI),
                          (k.alpha_HeII + k.alpha_d) * ne * x.HeII));
  r = std::max(r,
               balance(x.HeII * (k.gamma_eHeII * ne + p.gamma_HeII), k.alpha_HeIII * ne * x.HeIII));
  r = std::max(r, std::abs(x.HI + x.HII - 1.0));
  r = std::max(r, std::abs((x.HeI + x.HeII + x.HeIII) / y_he - 1.0));
  return r;
}

}  // namespace

TEST_CASE("collisional equilibrium: neutral when cold, ionized when hot, n_e cancels") {
  const PhotoRates none;
  const Abundances cold = ionization_equilibrium(1.0, rate_coefficients(1e3), none, composition);
  CHECK(cold.HI == 1.0);
  CHECK(cold.e < 1e-60);  // exp(-157809 / 1000): some 1e-66
  CHECK(cold.HeI == doctest::Approx(y_he).epsilon(1e-15));
  const Abundances hot = ionization_equilibrium(1.0, rate_coefficients(1e9), none, composition);
  CHECK(hot.HII == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(hot.HeIII == doctest::Approx(y_he).epsilon(1e-6));
  CHECK(hot.e == doctest::Approx(1.0 + 2.0 * y_he).epsilon(1e-6));
  // The two-level balance of hydrogen holds exactly: x_HII / x_HI = Gamma_eHI / alpha_HII.
  for (const double T : {1.2e4, 1.5e4, 2e4, 3e4, 1e5}) {
    const RateCoefficients k = rate_coefficients(T);
    const Abundances a = ionization_equilibrium(1.0, k, none, composition);
    const Abundances b = ionization_equilibrium(1e-6, k, none, composition);
    CHECK(a.HII / a.HI == doctest::Approx(k.gamma_eHI / k.alpha_HII).epsilon(1e-14));
    CHECK(a.e == b.e);  // independent of density
  }
}

TEST_CASE("mean molecular weight: 1.2195 neutral, 0.5882 ionized for X = 0.76") {
  Abundances neutral;
  neutral.HeI = y_he;
  CHECK(mean_molecular_weight(neutral, composition) == doctest::Approx(1.0 / 0.82).epsilon(1e-14));
  Abundances ionized{0.0, 1.0, 0.0, 0.0, y_he, 1.0 + 2.0 * y_he};
  CHECK(mean_molecular_weight(ionized, composition) == doctest::Approx(1.0 / 1.70).epsilon(1e-14));
}

TEST_CASE("photoionization equilibrium converges to machine precision everywhere") {
  int worst_iterations = 0;
  double worst = 0.0;
  for (const double j21 : {1e-8, 1e-3, 1.0, 1e3}) {
    const PhotoRates p = power_law_photo_rates(j21, 1.0, CrossSections::osterbrock);
    for (double lt = 3.0; lt <= 9.0 + 1e-9; lt += 0.02) {
      const RateCoefficients k = rate_coefficients(std::pow(10.0, lt));
      for (double ln = -8.0; ln <= 6.0 + 1e-9; ln += 0.25) {
        const double n_H = std::pow(10.0, ln);
        int iterations = 0;
        const Abundances x = ionization_equilibrium(n_H, k, p, composition, &iterations);
        REQUIRE(std::isfinite(x.e));
        REQUIRE(x.e > 0.0);
        worst_iterations = std::max(worst_iterations, iterations);
        worst = std::max(worst, worst_residual(x, k, p, n_H));
      }
    }
  }
  MESSAGE("largest relative residual ", worst, ", most Newton steps ", worst_iterations);
  CHECK(worst < 64.0 * eps);
  CHECK(worst_iterations <= 12);
}

TEST_CASE("photoionization equilibrium at low density: x_HI = n_e alpha / Gamma_HI") {
  const PhotoRates p = power_law_photo_rates(1.0, 1.0, CrossSections::osterbrock);
  for (const double T : {1e4, 2e4, 5e4}) {
    const RateCoefficients k = rate_coefficients(T);
    for (const double n_H : {1e-8, 1e-6, 1e-4}) {
      const Abundances x = ionization_equilibrium(n_H, k, p, composition);
      const double approx = x.e * n_H * k.alpha_HII / p.gamma_HI;
      // Exact: x_HI = alpha n_e / ((alpha + Gamma_e) n_e + Gamma), so the approximation is off by
      // (alpha + Gamma_e) n_e / Gamma and by the collisional ionization Gamma_e n_e / Gamma.
      const double expected_error = (k.alpha_HII + 2.0 * k.gamma_eHI) * x.e * n_H / p.gamma_HI;
      CHECK(std::abs(x.HI / approx - 1.0) <= 1.01 * expected_error + 1e-14);
      // Where those terms are small (all but 5e4 K at 1e-4 cm^-3, where collisional
      // ionization adds 1%), the approximation holds to 1e-3.
      if (expected_error < 1e-4) CHECK(std::abs(x.HI / approx - 1.0) < 1e-3);
    }
  }
}

TEST_CASE("a weak background changes nothing at high density; a strong one ionizes") {
  const RateCoefficients k = rate_coefficients(1.5e4);
  const Abundances coll = ionization_equilibrium(1e6, k, PhotoRates{}, composition);
  const Abundances weak = ionization_equilibrium(
      1e6, k, power_law_photo_rates(1e-6, 1.0, CrossSections::osterbrock), composition);
  CHECK(weak.e == doctest::Approx(coll.e).epsilon(1e-6));
  const Abundances strong = ionization_equilibrium(
      1e-8, rate_coefficients(1e3), power_law_photo_rates(1.0, 1.0, CrossSections::osterbrock),
      composition);
  CHECK(strong.HII > 0.999);
  CHECK(strong.HeIII > 0.9 * y_he);
}
