#pragma once
#include "onion/core/state.hpp"

namespace onion {

// The checks run after every step of the loop: every edge's r and v finite, gas edges strictly
// increasing in radius (no crossed shells), rho > 0 and u >= 0 (both finite) in every zone.
// Throws NumericalError naming the step, the time, the first offending shell and its values.
// A free function, not a member of Simulation, so that benchmarks and tests can run it.
void check_gas_invariants(const State& state);

// Every dark shell's r and v finite and r >= 0 (a shell may sit anywhere outside the centre and
// cross any other). Throws NumericalError naming the step, the time, the shell and its values.
void check_dark_invariants(const State& state);

}  // namespace onion
