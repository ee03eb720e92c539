#pragma once
#include "onion/input/options.hpp"
#include "onion/problems/initial_velocity.hpp"
#include "onion/problems/peak_profile.hpp"

// The problem "peak": the mean profile of a peak of a Gaussian random field (eqs 36-38) with
// P(k) = A k^n exp(-k^2 R_f^2), set by a filter mass and a collapse redshift (eqs 39-41) in the
// [cosmology] background; physical inputs, converted to code units by the run. Its clock is
// the background's age, so code time maps to a redshift, and it sets its own inner wall (§4.2).
namespace onion::problems {

// [peak]
struct PeakOptions {
  double n = -2.0;            // spectral index
  double nu = 2.0;            // peak height in units of sigma
  double filter_mass = 1e12;  // M_f, solar masses: the mass inside 2 R_f (eq 39)
  double z_c = 2.0;           // collapse redshift of the 2 R_f shell without pressure
  double delta_p = 0.2;       // initial central contrast, which fixes z_i (eq 41)
  double mass = 32.0;         // total mass simulated, in units of M_f
  double wall = 0.99;  // r_min = wall x the initial outer radius of the innermost shell (§4.2)
  InitialVelocity velocity = InitialVelocity::growing;
  double temperature = 0.0;  // initial gas temperature, K; 0: cold
};

// eqs (39)-(41) for the [peak] keys, code units of the run.
[[nodiscard]] PeakCollapse peak_parameters(const Options& opts);

}  // namespace onion::problems
