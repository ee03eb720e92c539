#pragma once
#include "onion/cooling/photoionization.hpp"
#include "onion/cooling/rates.hpp"

// Ionization equilibrium of H, H+, He, He+, He++ and electrons (§2.2; KWH eqs 33-38): each
// species is depopulated by photoionization, collisional ionization or recombination as fast
// as it is populated.
namespace onion::cooling {

// Number densities per hydrogen nucleus, n_X / n_H; HeI + HeII + HeIII = n_He / n_H.
struct Abundances {
  double HI = 1.0, HII = 0.0;
  double HeI = 0.0, HeII = 0.0, HeIII = 0.0;
  double e = 0.0;  // electrons
};

// The equilibrium at hydrogen density n_H (cm^-3) and the temperature of `k`, for the
// photoionization rates `photo` (per ion, s^-1). With no photoionization the abundances depend
// on T alone (n_e cancels) and follow in closed form; otherwise n_e / n_H is the root of
//   f(y) = y - [x_HII(y) + x_HeII(y) + 2 x_HeIII(y)] = 0,
// where the bracket is increasing with slope >= 1 (more electrons, more recombination), so a
// bracketed Newton iteration converges to machine precision from any start. `iterations`, if
// given, receives the number of Newton steps (0 in closed form).
Abundances ionization_equilibrium(double n_H, const RateCoefficients& k, const PhotoRates& photo,
                                  const Composition& composition, int* iterations = nullptr);

// Mean molecular weight rho / (m_p n), n counting nuclei and electrons: 1 / (X (1 + y + x_e))
// with y = n_He / n_H.
double mean_molecular_weight(const Abundances& x, const Composition& composition);

}  // namespace onion::cooling
