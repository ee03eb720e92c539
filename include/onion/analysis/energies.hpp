#pragma once
#include "onion/core/state.hpp"
#include "onion/hydro/gas_scheme.hpp"

namespace onion::analysis {

struct Energies {
  double kinetic = 0.0;  // gas edges and dark shells
  double thermal = 0.0;
  double potential = 0.0;  // the whole shell system, gas and dark (gravity/shells.hpp)
  double external =
      0.0;  // p_ext V: the work the outer pressure has done on the gas, less a constant
  [[nodiscard]] double total() const { return kinetic + thermal + potential + external; }
};

// The energies at t^n. Between steps the edge velocities sit at t^{n-1/2} and gas.accel holds
// a^n, so v^n = v^{n-1/2} + a^n dt^{n-1/2}/2 (the first half of the next kick); the same for
// the dark shells with dark.accel. The potential energy is gravity::potential_energy, the one
// whose gradient is the gravity the scheme applies (eq 9 with the edge masses of eq 13 and the
// interior masses m_i; eq 16 with the thin-shell convention), so that the sum is what the
// scheme conserves. With an outer pressure p_ext the gas is not isolated: the pressure does
// the work -p_ext dV on it, so K + U + W + p_ext V (V inside the outermost gas edge) is what
// is conserved, and `external` holds p_ext V (zero for a free surface, p_ext = 0).
// With `synchronous` the velocities of gas and dark shells are already at t^n (the compatible
// update, hydro::compatible_predict).
Energies energies(const State& state, bool gravity, double p_ext = 0.0, bool synchronous = false,
                  double lambda = 0.0);
// The same for a run of these parameters.
Energies energies(const State& state, const hydro::SchemeParams& scheme);

// Total entropy sum dm ln(p / rho^gamma) / (gamma - 1): in units of k_B / (mu m_H) times mass,
// so a change divided by the gas mass is the mean change of specific entropy. Cold zones
// (p = 0) have no entropy and are left out.
double entropy(const GasState& gas, double gamma);

}  // namespace onion::analysis
