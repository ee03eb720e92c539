#pragma once
// Implementation of the template onion::hydro::advance (included by gas_scheme.hpp).

namespace onion::hydro {

template <class InteriorMass>
void advance(State& state, const SchemeParams& params, double dt_next,
             InteriorMass&& interior_mass) {
  GasState& gas = state.gas;
  const double dt_n = 0.5 * (state.dt_prev + dt_next);  // eq (12)
  kick(gas, dt_n, params.t_relax);
  drift(gas, dt_next);
  update_zones(gas, params);
  interior_mass(state);
  edge_acceleration(gas, params, gas.accel);
  state.advance_clock(dt_next);
}

}  // namespace onion::hydro
