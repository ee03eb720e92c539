#include "onion/analysis/energies.hpp"

#include <cmath>

#include "onion/core/constants.hpp"
#include "onion/gravity/shells.hpp"

namespace onion::analysis {

Energies energies(const State& state, bool gravity, double p_ext, bool synchronous, double lambda) {
  const GasState& gas = state.gas;
  const DarkShells& dark = state.dark;
  Energies e;
  const double half_dt = synchronous ? 0.0 : 0.5 * state.dt_prev;
  for (std::size_t i = 0; i < gas.edges(); ++i) {
    const double v = gas.v[i] + gas.accel[i] * half_dt;
    e.kinetic += 0.5 * gas.dm_edge[i] * v * v;
  }
  for (std::size_t j = 0; j < dark.size(); ++j) {
    const double v = dark.v[j] + dark.accel[j] * half_dt;
    e.kinetic += 0.5 * dark.m[j] * v * v;
  }
  for (std::size_t i = 0; i < gas.zones(); ++i) e.thermal += gas.dm[i] * gas.u[i];
  if (gravity) e.potential = gravity::potential_energy(state, lambda);
  if (p_ext != 0.0 && gas.edges() > 0) {
    const double r = gas.r.back();
    e.external = p_ext * 4.0 * pi / 3.0 * r * r * r;
  }
  return e;
}

Energies energies(const State& state, const hydro::SchemeParams& scheme) {
  return energies(state, scheme.gravity, scheme.p_ext, scheme.compatible, scheme.lambda);
}

double entropy(const GasState& gas, double gamma) {
  double s = 0.0;
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    if (gas.p[i] > 0.0) s += gas.dm[i] * std::log(gas.p[i] / std::pow(gas.rho[i], gamma));
  }
  return s / (gamma - 1.0);
}

}  // namespace onion::analysis
