#include "onion/analysis/energies.hpp"

#include <cmath>

namespace onion::analysis {

Energies energies(const State& state, bool gravity) {
  const GasState& gas = state.gas;
  Energies e;
  const double half_dt = 0.5 * state.dt_prev;
  for (std::size_t i = 0; i < gas.edges(); ++i) {
    const double v = gas.v[i] + gas.accel[i] * half_dt;
    e.kinetic += 0.5 * gas.dm_edge[i] * v * v;
    if (gravity && gas.r[i] > 0.0) e.potential -= gas.dm_edge[i] * gas.m[i] / gas.r[i];
  }
  for (std::size_t i = 0; i < gas.zones(); ++i) e.thermal += gas.dm[i] * gas.u[i];
  return e;
}

double entropy(const GasState& gas, double gamma) {
  double s = 0.0;
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    if (gas.p[i] > 0.0) s += gas.dm[i] * std::log(gas.p[i] / std::pow(gas.rho[i], gamma));
  }
  return s / (gamma - 1.0);
}

}  // namespace onion::analysis
