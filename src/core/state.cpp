#include "onion/core/state.hpp"

namespace onion {

void GasState::resize(std::size_t n_zones) {
  // No zones, no edges either: a pure dark-matter run has no gas wall at all, and every gas
  // routine is then a loop over nothing.
  const std::size_t n_edges = n_zones > 0 ? n_zones + 1 : 0;
  for (auto* edge : {&r, &v, &m, &dm_edge, &accel}) edge->assign(n_edges, 0.0);
  for (auto* zone : {&dm, &rho, &u, &p, &q}) zone->assign(n_zones, 0.0);
}

}  // namespace onion
