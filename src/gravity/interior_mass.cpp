#include "onion/gravity/interior_mass.hpp"

namespace onion::gravity {

void interior_mass_gas_only(State& state) {
  GasState& gas = state.gas;
  double m = state.core_mass;
  gas.m[0] = m;
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    m += gas.dm[i];
    gas.m[i + 1] = m;
  }
}

}  // namespace onion::gravity
