#include "onion/cooling/rates.hpp"

#include <cmath>

#include "onion/core/constants.hpp"

namespace onion::cooling {

RateCoefficients rate_coefficients(double T) {
  RateCoefficients k;
  k.T = T;
  const double sqrtT = std::sqrt(T);
  const double cen = 1.0 / (1.0 + std::sqrt(T / 1e5));  // Cen (1992) high-T factor
  // (T/1e3)^-0.2 / (1 + (T/1e6)^0.7): the Cen (1992) form of the H+ and He++ recombination.
  const double rec_shape = std::pow(T / 1e3, -0.2) / (1.0 + std::pow(T / 1e6, 0.7));
  const double e_HI = std::exp(-157809.1 / T);    // 13.6 eV / k_B
  const double e_HeI = std::exp(-285335.4 / T);   // 24.6 eV / k_B
  const double e_HeII = std::exp(-631515.0 / T);  // 54.4 eV / k_B
  const double diel =
      std::pow(T, -1.5) * std::exp(-470000.0 / T) * (1.0 + 0.3 * std::exp(-94000.0 / T));

  k.alpha_HII = 8.4e-11 / sqrtT * rec_shape;        // KWH Table 2 (Cen 1992)
  k.alpha_HeII = 1.5e-10 * std::pow(T, -0.6353);    // KWH Table 2 (Black 1981)
  k.alpha_d = 1.9e-3 * diel;                        // KWH Table 2 (Black 1981)
  k.alpha_HeIII = 3.36e-10 / sqrtT * rec_shape;     // KWH Table 2 (Cen 1992)
  k.gamma_eHI = 5.85e-11 * sqrtT * e_HI * cen;      // KWH Table 2 (Black 1981, Cen 1992)
  k.gamma_eHeI = 2.38e-11 * sqrtT * e_HeI * cen;    // KWH Table 2 (Black 1981, Cen 1992)
  k.gamma_eHeII = 5.68e-12 * sqrtT * e_HeII * cen;  // KWH Table 2 (Black 1981, Cen 1992)

  k.ci_HI = 1.27e-21 * sqrtT * e_HI * cen;                                     // KWH Table 2
  k.ci_HeI = 9.38e-22 * sqrtT * e_HeI * cen;                                   // KWH Table 2
  k.ci_HeII = 4.95e-22 * sqrtT * e_HeII * cen;                                 // KWH Table 2
  k.rec_HII = 8.70e-27 * sqrtT * rec_shape;                                    // KWH Table 2
  k.rec_HeII = 1.55e-26 * std::pow(T, 0.3647);                                 // KWH Table 2
  k.rec_HeIII = 3.48e-26 * sqrtT * rec_shape;                                  // KWH Table 2
  k.diel_HeII = 1.24e-13 * diel;                                               // KWH Table 2
  k.ex_HI = 7.50e-19 * std::exp(-118348.0 / T) * cen;                          // KWH Table 2
  k.ex_HeII = 5.54e-17 * std::pow(T, -0.397) * std::exp(-473638.0 / T) * cen;  // KWH Table 2
  const double lg = 5.5 - std::log10(T);
  k.ff = 1.42e-27 * (1.1 + 0.34 * std::exp(-lg * lg / 3.0)) * sqrtT;          // KWH Table 2, g_ff
  k.ex_HeI = 9.10e-27 * std::pow(T, -0.1687) * std::exp(-13179.0 / T) * cen;  // Cen 1992
  return k;
}

double compton_coefficient(double z, double t_cmb0) {
  const double t_cmb = t_cmb0 * (1.0 + z);
  const double t2 = t_cmb * t_cmb;
  return 4.0 * cgs::sigma_T * cgs::a_rad * t2 * t2 * cgs::k_B /
         (cgs::m_e * cgs::c);  // Weymann 1965
}

double compton_cooling_per_electron(double T, double z, double t_cmb0) {
  return compton_coefficient(z, t_cmb0) * (T - t_cmb0 * (1.0 + z));
}

}  // namespace onion::cooling
