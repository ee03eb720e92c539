#include "onion/core/state.hpp"

namespace onion {

void GasState::resize(std::size_t n_zones) {
  for (auto* edge : {&r, &v, &m, &dm_edge, &accel}) edge->assign(n_zones + 1, 0.0);
  for (auto* zone : {&dm, &rho, &u, &p, &q}) zone->assign(n_zones, 0.0);
}

}  // namespace onion
