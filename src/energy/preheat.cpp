#include "onion/energy/preheat.hpp"

#include <cmath>

namespace onion::energy {

double hold_unshocked(GasState& gas, double u_hold, const std::vector<double>& t_shock,
                      const std::vector<std::size_t>& ids) {
  double added = 0.0;
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    if (!std::isnan(t_shock[ids[i]])) continue;
    added += gas.dm[i] * (u_hold - gas.u[i]);
    gas.u[i] = u_hold;
  }
  return added;
}

}  // namespace onion::energy
