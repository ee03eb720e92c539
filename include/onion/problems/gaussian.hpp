#pragma once
#include "onion/problems/initial_velocity.hpp"

// The problem "gaussian": the perturbation of eq (23), delta_i(r) = delta_0 exp(-r^2/R_i^2), in
// the same Einstein-de Sitter background as the top hat: the seed of Bertschinger's
// self-similar collapse (§3.2).
namespace onion::problems {

// [gaussian]
struct GaussianOptions {
  double delta_0 = 0.2;  // delta_i(r = 0), eq (23)
  double radius = 1.0;   // R_i, code length
  double r_outer = 4.5;  // outer radius of the sphere simulated, code length
  double t_i = 1.0;      // initial time, code time
  InitialVelocity velocity = InitialVelocity::hubble;
  double temperature = 0.0;  // initial gas temperature, K; 0: cold
};

}  // namespace onion::problems
