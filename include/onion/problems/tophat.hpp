#pragma once
#include "onion/problems/initial_velocity.hpp"

// The problem "tophat": the top hat of eq (35) in an Einstein-de Sitter background at t_i
// (G = 1): density rho_H (1 + delta_i) inside R_i and rho_H outside, rho_H = 1 / (6 pi t_i^2)
// (eq 26), out to r_outer; split between gas and dark shells by [cosmology] omega_b.
namespace onion::problems {

// [tophat]
struct TophatOptions {
  double delta_i = 0.3;  // delta_i, eq (35)
  double radius = 1.0;   // R_i, code length
  double r_outer = 5.0;  // outer radius of the sphere simulated, code length
  double t_i = 1.0;      // initial time, code time; H_i = 2 / (3 t_i) (eq 24)
  InitialVelocity velocity = InitialVelocity::hubble;
  double temperature = 0.0;  // initial gas temperature, K; 0: cold
};

}  // namespace onion::problems
