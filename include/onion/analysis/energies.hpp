#pragma once
#include "onion/core/state.hpp"

namespace onion::analysis {

struct Energies {
  double kinetic = 0.0;
  double thermal = 0.0;
  double potential = 0.0;
  [[nodiscard]] double total() const { return kinetic + thermal + potential; }
};

// The energies at t^n. Between steps the edge velocities sit at t^{n-1/2} and gas.accel holds
// a^n, so v^n = v^{n-1/2} + a^n dt^{n-1/2}/2 (the first half of the next kick). The potential
// energy -sum dm_i m_i / r_i is the one whose gradient is the gravity of eq (9) (edge masses of
// eq 13, interior masses m_i), so kinetic + thermal + potential is what the scheme conserves.
Energies energies(const State& state, bool gravity);

// Total entropy sum dm ln(p / rho^gamma) / (gamma - 1): in units of k_B / (mu m_H) times mass,
// so a change divided by the gas mass is the mean change of specific entropy. Cold zones
// (p = 0) have no entropy and are left out.
double entropy(const GasState& gas, double gamma);

}  // namespace onion::analysis
