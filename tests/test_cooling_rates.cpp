// The rate coefficients of KWH (1996) Table 2, the Compton term and the photoionization
// cross-sections and rates, against the formulas written out by hand.
#include <cmath>

#include <doctest/doctest.h>

#include "onion/cooling/photoionization.hpp"
#include "onion/cooling/rates.hpp"
#include "onion/core/constants.hpp"

using namespace onion;
using namespace onion::cooling;

namespace {

double rel(double a, double b) {
  return std::abs(a / b - 1.0);
}

}  // namespace

TEST_CASE("KWH Table 2 coefficients at 1e4, 1e5, 1e6 and 1e7 K") {
  for (const double T : {1e4, 1e5, 1e6, 1e7}) {
    INFO("T = ", T);
    const RateCoefficients k = rate_coefficients(T);
    const double s = std::sqrt(T), t3 = T / 1e3, t5 = T / 1e5, t6 = T / 1e6;
    const double cen = 1.0 + std::sqrt(t5);
    const double rec = std::pow(t3, -0.2) / (1.0 + std::pow(t6, 0.7));
    const double diel =
        std::pow(T, -1.5) * std::exp(-4.7e5 / T) * (1.0 + 0.3 * std::exp(-9.4e4 / T));
    CHECK(rel(k.alpha_HII, 8.4e-11 / s * rec) < 1e-14);
    CHECK(rel(k.alpha_HeII, 1.5e-10 * std::pow(T, -0.6353)) < 1e-14);
    CHECK(rel(k.alpha_d, 1.9e-3 * diel) < 1e-14);
    CHECK(rel(k.alpha_HeIII, 3.36e-10 / s * rec) < 1e-14);
    CHECK(rel(k.gamma_eHI, 5.85e-11 * s * std::exp(-157809.1 / T) / cen) < 1e-14);
    CHECK(rel(k.gamma_eHeI, 2.38e-11 * s * std::exp(-285335.4 / T) / cen) < 1e-14);
    CHECK(rel(k.gamma_eHeII, 5.68e-12 * s * std::exp(-631515.0 / T) / cen) < 1e-14);
    CHECK(rel(k.ci_HI, 1.27e-21 * s * std::exp(-157809.1 / T) / cen) < 1e-14);
    CHECK(rel(k.ci_HeI, 9.38e-22 * s * std::exp(-285335.4 / T) / cen) < 1e-14);
    CHECK(rel(k.ci_HeII, 4.95e-22 * s * std::exp(-631515.0 / T) / cen) < 1e-14);
    CHECK(rel(k.rec_HII, 8.70e-27 * s * rec) < 1e-14);
    CHECK(rel(k.rec_HeII, 1.55e-26 * std::pow(T, 0.3647)) < 1e-14);
    CHECK(rel(k.rec_HeIII, 3.48e-26 * s * rec) < 1e-14);
    CHECK(rel(k.diel_HeII, 1.24e-13 * diel) < 1e-14);
    CHECK(rel(k.ex_HI, 7.50e-19 * std::exp(-118348.0 / T) / cen) < 1e-14);
    CHECK(rel(k.ex_HeII, 5.54e-17 * std::pow(T, -0.397) * std::exp(-473638.0 / T) / cen) < 1e-14);
    const double g_ff = 1.1 + 0.34 * std::exp(-std::pow(5.5 - std::log10(T), 2) / 3.0);
    CHECK(rel(k.ff, 1.42e-27 * g_ff * s) < 1e-14);
    CHECK(rel(k.ex_HeI, 9.10e-27 * std::pow(T, -0.1687) * std::exp(-13179.0 / T) / cen) < 1e-14);
  }
  // Spot values at 1e5 K, evaluated independently (Python, double precision).
  const RateCoefficients k = rate_coefficients(1e5);
  CHECK(rel(k.alpha_HII, 8.815958485438456e-14) < 1e-13);
  CHECK(rel(k.ex_HeII, 2.5147572614766924e-21) < 1e-13);
  CHECK(rel(k.ff, 6.344153357097097e-25) < 1e-13);
  CHECK(rel(k.diel_HeII, 3.9844099751020175e-23) < 1e-13);
  CHECK(rel(k.gamma_eHeI, 2.1694570884915856e-10) < 1e-13);
}

TEST_CASE("the cooling coefficients are the rates times the energy they carry away") {
  // Collisional ionization cooling = ionization potential x rate; recombination cooling
  // ~ k_B T x rate (KWH's coefficients are rounded to three digits, hence 1%).
  const RateCoefficients k = rate_coefficients(3e4);
  CHECK(rel(k.ci_HI / k.gamma_eHI, 13.6 * cgs::eV) < 0.01);
  CHECK(rel(k.ci_HeI / k.gamma_eHeI, 24.6 * cgs::eV) < 0.01);
  CHECK(rel(k.ci_HeII / k.gamma_eHeII, 54.4 * cgs::eV) < 0.01);
  CHECK(rel(k.rec_HII / k.alpha_HII, 0.75 * cgs::k_B * 3e4) < 0.01);
  CHECK(rel(k.rec_HeIII / k.alpha_HeIII, 0.75 * cgs::k_B * 3e4) < 0.01);
}

TEST_CASE("no collisional processes in cold neutral gas, no NaN anywhere") {
  const RateCoefficients cold = rate_coefficients(100.0);
  CHECK(cold.gamma_eHI == 0.0);
  CHECK(cold.ex_HeII == 0.0);
  CHECK(cold.ex_HI < 1e-300);
  for (double lt = 0.0; lt <= 10.0; lt += 0.05) {
    const RateCoefficients k = rate_coefficients(std::pow(10.0, lt));
    for (const double v :
         {k.alpha_HII, k.alpha_HeII, k.alpha_d, k.alpha_HeIII, k.gamma_eHI, k.gamma_eHeI,
          k.gamma_eHeII, k.ci_HI, k.ci_HeI, k.ci_HeII, k.rec_HII, k.rec_HeII, k.rec_HeIII,
          k.diel_HeII, k.ex_HI, k.ex_HeII, k.ff, k.ex_HeI})
      CHECK((std::isfinite(v) && v >= 0.0));
  }
}

TEST_CASE("Compton cooling: closed form, and KWH's 5.41e-36 for T_CMB = 2.7 K") {
  // 4 sigma_T a T_CMB^4 k_B / (m_e c) at z = 0
  const double t = 2.726;
  const double expected = 4.0 * 6.6524587321e-25 * 7.565733250e-15 * std::pow(t, 4) * 1.380649e-16 /
                          (9.1093837015e-28 * 2.99792458e10);
  CHECK(rel(compton_coefficient(0.0, t), expected) < 1e-14);
  CHECK(rel(compton_coefficient(0.0, 2.7), 5.41e-36) < 2e-3);  // KWH Table 2
  // (1 + z)^4 and the sign below T_CMB
  CHECK(rel(compton_coefficient(9.0, t), 1e4 * expected) < 1e-13);
  CHECK(compton_cooling_per_electron(1e6, 3.0, t) > 0.0);
  CHECK(compton_cooling_per_electron(5.0, 3.0, t) < 0.0);
  CHECK(compton_cooling_per_electron(t * 4.0, 3.0, t) == 0.0);
}

TEST_CASE("cross-sections at threshold and above") {
  // Osterbrock (1989): 6.30e-18 cm^2 at the H threshold, /Z^2 for He+; He: a_T = 7.83e-18.
  CHECK(rel(cross_section(Ion::HI, 13.6, CrossSections::osterbrock), 6.30e-18) < 1e-12);
  CHECK(rel(cross_section(Ion::HeII, 54.42, CrossSections::osterbrock), 6.30e-18 / 4.0) < 1e-12);
  CHECK(rel(cross_section(Ion::HeI, 24.59, CrossSections::osterbrock), 7.83e-18) < 1e-12);
  CHECK(cross_section(Ion::HI, 13.5, CrossSections::osterbrock) == 0.0);
  CHECK(cross_section(Ion::HeI, 20.0, CrossSections::verner) == 0.0);
  // Verner et al. (1996): 6.3e-18 (H), 7.4e-18 (He), 1.6e-18 (He+) at threshold.
  CHECK(rel(cross_section(Ion::HI, 13.6, CrossSections::verner), 6.3e-18) < 0.01);
  CHECK(rel(cross_section(Ion::HeI, 24.59, CrossSections::verner), 7.4e-18) < 0.03);
  CHECK(rel(cross_section(Ion::HeII, 54.42, CrossSections::verner), 1.58e-18) < 0.01);
  // The exact hydrogenic form and Verner's fit agree for H to a few per cent up to 100 Ryd,
  // and both fall off as nu^-3 to nu^-3.5.
  for (const double e : {15.0, 30.0, 100.0, 500.0, 1360.0}) {
    INFO("E = ", e, " eV");
    CHECK(rel(cross_section(Ion::HI, e, CrossSections::verner),
              cross_section(Ion::HI, e, CrossSections::osterbrock)) < 0.04);
  }
  const double slope = std::log(cross_section(Ion::HI, 1360.0, CrossSections::osterbrock) /
                                cross_section(Ion::HI, 680.0, CrossSections::osterbrock)) /
                       std::log(2.0);
  CHECK(slope < -3.3);
  CHECK(slope > -3.6);
}

TEST_CASE("power-law photoionization rates") {
  const double alpha = 1.0;
  const PhotoRates r = power_law_photo_rates(1.0, alpha, CrossSections::osterbrock);
  const double j0 = 1e-21;
  // He with Osterbrock's fit: the integrals are analytic,
  //   Gamma = 4 pi J(nu_T) a_T / h [beta / (alpha + s) + (1 - beta) / (alpha + s + 1)]
  //   eps = 4 pi J(nu_T) a_T nu_T [beta / (alpha + s - 1) + (1 - 2 beta) / (alpha + s)
  //                                 - (1 - beta) / (alpha + s + 1)]
  const double a_t = 7.83e-18, beta = 1.66, s = 2.05;
  const double nu_t = 24.59 * cgs::eV / cgs::h_planck;
  const double j_t = j0 * std::pow(24.59 / 13.6, -alpha);
  const double gamma_he = 4.0 * pi * j_t * a_t / cgs::h_planck *
                          (beta / (alpha + s) + (1.0 - beta) / (alpha + s + 1.0));
  const double heat_he = 4.0 * pi * j_t * a_t * nu_t *
                         (beta / (alpha + s - 1.0) + (1.0 - 2.0 * beta) / (alpha + s) -
                          (1.0 - beta) / (alpha + s + 1.0));
  CHECK(rel(r.gamma_HeI, gamma_he) < 1e-9);
  CHECK(rel(r.heat_HeI, heat_he) < 1e-9);
  // H and He+ share the hydrogenic shape: Gamma scales as (nu_HeII / nu_HI)^-alpha / Z^2 and
  // the heating as (nu_HeII / nu_HI)^(1 - alpha) / Z^2.
  const double ratio = 54.42 / 13.6;
  CHECK(rel(r.gamma_HeII, r.gamma_HI * std::pow(ratio, -alpha) / 4.0) < 1e-9);
  CHECK(rel(r.heat_HeII, r.heat_HI * std::pow(ratio, 1.0 - alpha) / 4.0) < 1e-9);
  // Against sigma = sigma_0 (nu / nu_1)^-3, which gives Gamma = 4 pi J sigma_0 / (h (alpha + 3))
  // and a mean photoelectron energy h nu_1 / (alpha + 2): the hydrogenic cross-section falls
  // more slowly just above threshold, so both come out a little higher (7% and 6%).
  const double gamma_cubic = 4.0 * pi * j0 * 6.30e-18 / (cgs::h_planck * (alpha + 3.0));
  CHECK(r.gamma_HI / gamma_cubic > 1.0);
  CHECK(r.gamma_HI / gamma_cubic < 1.1);
  const double mean_ev = r.heat_HI / r.gamma_HI / cgs::eV;
  CHECK(mean_ev > 13.6 / (alpha + 2.0));
  CHECK(mean_ev < 1.1 * 13.6 / (alpha + 2.0));
  // The two cross-section sets agree for H and He+ to 1%.
  const PhotoRates v = power_law_photo_rates(1.0, alpha, CrossSections::verner);
  CHECK(rel(v.gamma_HI, r.gamma_HI) < 0.01);
  CHECK(rel(v.gamma_HeII, r.gamma_HeII) < 0.01);
  CHECK(rel(v.heat_HI, r.heat_HI) < 0.01);
  // Linear in J21, zero at J21 = 0.
  const PhotoRates r10 = power_law_photo_rates(10.0, alpha, CrossSections::osterbrock);
  CHECK(rel(r10.gamma_HI, 10.0 * r.gamma_HI) < 1e-12);
  CHECK_FALSE(power_law_photo_rates(0.0, alpha, CrossSections::osterbrock).any());
  CHECK_THROWS(power_law_photo_rates(-1.0, alpha, CrossSections::osterbrock));
  CHECK_THROWS(power_law_photo_rates(1.0, -1.5, CrossSections::osterbrock));
}
