#pragma once
#include <iosfwd>
#include "onion/cooling/cooling_model.hpp"

// White & Frenk (1991, ApJ 379, 52, §2) estimate of the gas that cools in a halo, which TW95
// Fig 12 compares with its pure-fluid collapses: the halo is a singular isothermal sphere of
// total mass M inside its virial radius, the gas (a fraction f_g of the mass) follows the dark
// matter, rho_g = f_g V_c^2 / (4 pi G r^2), at the virial temperature T = mu m_p V_c^2 / (2 k),
// and the gas inside the cooling radius, where the cooling time equals the time available,
// cools. With the equilibrium cooling of primordial gas (no UV background) Lambda ~ rho^2 at
// fixed T, so t_cool ~ r^2 and r_cool = r_vir (t / t_cool(r_vir))^(1/2): the cooled gas mass
// is f_g M min(1, r_cool / r_vir), and zero where the gas does not cool at T.
namespace onion::analysis {

struct WhiteFrenkHalo {
  double total_mass_msun = 1e12;  // M: gas and dark matter inside r_vir
  double gas_fraction = 1.0;      // f_g = Omega_b / Omega
  double z = 0.0;                 // redshift at which the halo is seen
  double hubble0_km_s_Mpc = 50.0;
  // Mean density inside r_vir over the background's: 18 pi^2, the top hat's virial
  // overdensity in an Einstein-de Sitter universe.
  double overdensity = 178.0;
};

struct WhiteFrenkEstimate {
  double r_vir_cm = 0.0, v_c_cm_s = 0.0, temperature = 0.0, mu = 0.0;
  double t_available_s = 0.0;  // the age of the (Einstein-de Sitter) universe at z
  double t_cool_vir_s = 0.0;   // at r_vir; infinite where the gas does not cool
  double r_cool_over_r_vir = 0.0;
  double cooled_gas_msun = 0.0;
};

// `cooling` must be a model without a UV background (t_cool ~ r^2 holds only then); its
// redshift is set to z. Throws std::invalid_argument for a non-positive mass or fraction.
WhiteFrenkEstimate white_frenk(const WhiteFrenkHalo& halo, cooling::CoolingModel& cooling);

// CSV rows over total masses 10^log10_from ... 10^log10_to in steps of `step` dex.
void write_white_frenk(std::ostream& out, WhiteFrenkHalo halo, cooling::CoolingModel& cooling,
                       double log10_from, double log10_to, double step);

}  // namespace onion::analysis
