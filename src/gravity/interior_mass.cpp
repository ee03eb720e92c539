#include "onion/gravity/interior_mass.hpp"

#include "onion/core/multiversion.hpp"

namespace onion::gravity {

namespace {

// Whether m already holds the running sum of dm from m0, to the last bit (a zero's sign aside).
// It does on every step of a gas-only run, where neither dm (Lagrangian zones) nor the core
// mass change; checking that is one pass without a loop-carried dependency, which vectorises,
// whereas each add of the sum itself waits for the one before. If m[i] is the sum up to i and
// m[i] + dm[i] == m[i + 1], so is m[i + 1]: the check is exact, not approximate.
ONION_MULTIVERSION
bool is_running_sum(const double* __restrict m, const double* __restrict dm, std::size_t zones,
                    double m0) {
  // A flag in a double, set by a select: the reduction gcc vectorises (see sim/invariants.cpp).
  // It starts from a constant, or gcc falls back to a slow form of the reduction.
  double mismatch = 0.0;
  for (std::size_t i = 0; i < zones; ++i) mismatch = m[i] + dm[i] == m[i + 1] ? mismatch : 1.0;
  return mismatch == 0.0 && m[0] == m0;
}

}  // namespace

void interior_mass_gas_only(State& state) {
  GasState& gas = state.gas;
  if (gas.edges() == 0) return;  // no gas
  if (is_running_sum(gas.m.data(), gas.dm.data(), gas.zones(), state.core_mass)) return;
  double m = state.core_mass;
  gas.m[0] = m;
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    m += gas.dm[i];
    gas.m[i + 1] = m;
  }
}

}  // namespace onion::gravity
