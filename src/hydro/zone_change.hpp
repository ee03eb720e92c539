#pragma once
// A zone's change over a step, shared by the global scheme's loops (gas_scheme.cpp) and the
// block steps' predictions (block_scheme.cpp).
#include <cstddef>

#include "onion/core/constants.hpp"

namespace onion::hydro {

// eqs (11) and (15) for zone i: its specific volume before and after the drift and its
// viscous pressure q^{n+1}, shared by the fused adiabatic loop and the one that leaves the
// energy to an integrator.
struct ZoneChange {
  double vol_old, vol_new, q;
};

[[gnu::always_inline]] inline ZoneChange zone_change(const double* __restrict r,
                                                     const double* __restrict v,
                                                     const double* __restrict dm,
                                                     const double* __restrict rho, std::size_t i,
                                                     double c_q) {
  constexpr double four_thirds_pi = 4.0 * pi / 3.0;
  const double volume = four_thirds_pi * (r[i + 1] * r[i + 1] * r[i + 1] - r[i] * r[i] * r[i]);
  const double vol_old = 1.0 / rho[i];    // specific volumes, 1/rho
  const double vol_new = volume / dm[i];  // eq (11)
  const double dv = v[i + 1] - v[i];
  // eq (15): 2 / (1/rho^{n+1} + 1/rho^n) is the harmonic mean density over the step.
  // Departure from the paper: eq (15) switches q on whenever v_{i+1} < v_i, but in spherical
  // geometry a zone with v_{i+1} < v_i can still expand (r^2 v grows outwards), and there q
  // would do negative work in eq (14) and drive u below zero (seen in the outer shells of
  // the 15% polytrope mode). q is therefore also required to act on a shrinking zone only.
  // q is written as C dv_q^2, dv_q = dv where q acts and 0 elsewhere, so that the loop has no
  // branch and vectorises: with `acts ? C dv^2 : 0` gcc moves the division into the branch and
  // then, a division being able to trap, cannot make the branch a select (nor can it for
  // `&&`, whose second comparison is conditional). C = 2 c_q / (1/rho^{n+1} + 1/rho^n) is
  // finite and >= 0 wherever the state is valid (c_q >= 0, rho > 0, shells not crossed), so
  // the result is the same bits: C 0 0 = +0.
  const bool compressing = (dv < 0.0) & (vol_new < vol_old);
  const double dv_q = compressing ? dv : 0.0;
  return {vol_old, vol_new, c_q * 2.0 / (vol_new + vol_old) * dv_q * dv_q};
}

}  // namespace onion::hydro
