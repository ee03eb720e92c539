#include "onion/sim/invariants.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "onion/core/error.hpp"

namespace onion {

void check_gas_invariants(const State& state) {
  const GasState& gas = state.gas;
  auto fail = [&](const std::string& what) {
    throw NumericalError(fmt::format("step {}, t = {:.10g}: {}", state.step, state.t, what));
  };
  for (std::size_t i = 0; i < gas.edges(); ++i) {
    if (!std::isfinite(gas.r[i]) || !std::isfinite(gas.v[i]))
      fail(fmt::format("edge {}: r = {}, v = {} (must be finite)", i, gas.r[i], gas.v[i]));
  }
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    if (!(gas.r[i + 1] > gas.r[i]))
      fail(fmt::format("gas shells {} and {} crossed: r = {:.10g} and {:.10g}", i, i + 1, gas.r[i],
                       gas.r[i + 1]));
    if (!(gas.rho[i] > 0.0) || !std::isfinite(gas.rho[i]))
      fail(fmt::format("zone {}: rho = {} (must be positive and finite)", i, gas.rho[i]));
    if (!(gas.u[i] >= 0.0) || !std::isfinite(gas.u[i]))
      fail(fmt::format("zone {}: u = {} (must be non-negative and finite)", i, gas.u[i]));
  }
}

}  // namespace onion
