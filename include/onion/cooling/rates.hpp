#pragma once

// The atomic rate coefficients of primordial (H + He) gas as functions of temperature: the set
// of Katz, Weinberg & Hernquist (1996, ApJS 105, 19; "KWH", their Table 2), which collects
// Black (1981) with the high-temperature factors (1 + sqrt(T / 1e5 K))^-1 of Cen (1992). The
// paper's §2.2 uses exactly this set. Each coefficient multiplies the number densities named
// beside it (cgs throughout: T in K, n in cm^-3).
namespace onion::cooling {

// Primordial composition by mass: hydrogen X, helium 1 - X, with m_He = 4 m_H as in KWH.
struct Composition {
  double hydrogen_fraction = 0.76;  // X

  // n_He / n_H = (1 - X) / (4 X)  (KWH eq 33-38 use y = Y / (4 - 4Y)).
  [[nodiscard]] double helium_per_hydrogen() const {
    return (1.0 - hydrogen_fraction) / (4.0 * hydrogen_fraction);
  }
};

// All coefficients at one temperature. Computing them together shares the square root, the
// powers and the exponentials.
struct RateCoefficients {
  double T = 0.0;  // K

  // Recombination and collisional ionization (cm^3 s^-1), KWH Table 2.
  double alpha_HII = 0.0;    // radiative recombination H+ -> H, times n_e n_H+
  double alpha_HeII = 0.0;   // radiative recombination He+ -> He, times n_e n_He+
  double alpha_d = 0.0;      // dielectronic recombination He+ -> He, times n_e n_He+
  double alpha_HeIII = 0.0;  // radiative recombination He++ -> He+, times n_e n_He++
  double gamma_eHI = 0.0;    // collisional ionization of H by electrons, times n_e n_H0
  double gamma_eHeI = 0.0;   // collisional ionization of He, times n_e n_He0
  double gamma_eHeII = 0.0;  // collisional ionization of He+, times n_e n_He+

  // Cooling coefficients (erg cm^3 s^-1), KWH Table 2.
  double ci_HI = 0.0;      // collisional ionization cooling, times n_e n_H0
  double ci_HeI = 0.0;     // times n_e n_He0
  double ci_HeII = 0.0;    // times n_e n_He+
  double rec_HII = 0.0;    // recombination cooling, times n_e n_H+
  double rec_HeII = 0.0;   // times n_e n_He+
  double rec_HeIII = 0.0;  // times n_e n_He++
  double diel_HeII = 0.0;  // dielectronic recombination cooling, times n_e n_He+
  double ex_HI = 0.0;      // collisional excitation cooling, times n_e n_H0
  double ex_HeII = 0.0;    // times n_e n_He+
  double ff = 0.0;  // bremsstrahlung with its Gaunt factor, times n_e (n_H+ + n_He+ + 4 n_He++)

  // Collisional excitation of He (2^3S, n = 2, 3, 4 triplets), erg cm^6 s^-1, times
  // n_e^2 n_He+: Cen (1992), absent from KWH's Table 2 (it is in Fig 1 of the paper).
  double ex_HeI = 0.0;
};

// The coefficients at temperature T > 0 (K). Below a few hundred K the exponentials underflow
// to 0, which is the right limit: no collisional ionization or excitation.
RateCoefficients rate_coefficients(double T);

// Compton cooling off the cosmic microwave background, erg s^-1 per electron:
// Lambda_C / n_e = 4 sigma_T a T_CMB^4 k_B (T - T_CMB) / (m_e c) (Weymann 1965; KWH Table 2
// write it 5.41e-36 n_e T (1 + z)^4 erg cm^-3 s^-1 for T >> T_CMB), with
// T_CMB = t_cmb0 (1 + z). Negative (heating) below T_CMB.
double compton_cooling_per_electron(double T, double z, double t_cmb0 = 2.726);
// The factor 4 sigma_T a T_CMB^4 k_B / (m_e c) of (T - T_CMB) above, erg s^-1 K^-1.
double compton_coefficient(double z, double t_cmb0 = 2.726);

}  // namespace onion::cooling
