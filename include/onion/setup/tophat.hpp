#pragma once
#include "onion/core/state.hpp"
#include "onion/setup/options.hpp"

namespace onion::setup {

// The top hat of eq (35) at t_i in an Einstein-de Sitter background, G = 1: the total
// (gas + dark) density is rho_H (1 + delta_i) inside R_i and rho_H outside, with
// rho_H = 1 / (6 pi t_i^2) (eq 26) and H_i = 2 / (3 t_i) (eq 24), so that (4 pi / 3) rho_H
// = H_i^2 / 2 and an unperturbed shell has exactly zero energy.
struct Tophat {
  double delta_i = 0.3;
  double radius = 1.0;  // R_i
  double t_i = 1.0;

  [[nodiscard]] double rho_H() const;
  [[nodiscard]] double hubble() const;  // H_i
  // Total mass inside r, and its inverse.
  [[nodiscard]] double enclosed_mass(double r) const;
  [[nodiscard]] double radius_enclosing(double m) const;
  // deltabar(r) of eq (28): delta_i min(1, (R_i / r)^3).
  [[nodiscard]] double mean_overdensity(double r) const;
  // eq (24), v = H_i r, or the linear growing mode of §4.1, v = H_i r (1 - deltabar / 3).
  [[nodiscard]] double velocity(double r, bool growing_mode) const;
};

// The "tophat" initial profile: [tophat] keys, split between the two components by
// [cosmology] omega_b. Gas: [initial] n_shells zones of equal mass from the inner wall r_min to
// r_outer, with the Omega_b share of the density, edge velocities from the chosen velocity
// field (the wall at r_min stays at rest), u from [tophat] temperature. Dark matter:
// [dark] n_shells shells of equal mass carrying the Omega_d = 1 - Omega_b share between r_c and
// r_outer, each at the midpoint in mass of its slice, so that with the thin-shell convention
// (a shell feels half of itself, gravity/shells.hpp) its interior mass m_int is the dark mass
// inside its radius exactly. The mass inside r_min (gas share) and inside r_c (dark share) is
// the core mass. The run's clock starts at t = t_i (the age of the background), not at 0.
void tophat_profile(const Options& opts, State& state);

}  // namespace onion::setup
