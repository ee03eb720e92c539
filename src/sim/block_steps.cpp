#include "onion/sim/block_steps.hpp"

namespace onion::sim {

bool BlockSteps::wake_neighbours(std::size_t first) {
  const std::size_t zones = zone_level.size();
  bool woken = false;
  refined.assign(ended_zones.begin() + static_cast<std::ptrdiff_t>(first), ended_zones.end());
  while (!refined.empty()) {
    const std::size_t z = refined.back();
    refined.pop_back();
    const int needed = zone_level[z] - 1;
    for (const std::size_t n : {z - 1, z + 1}) {
      if (n >= zones || zone_level[n] >= needed) continue;  // z - 1 wraps at z = 0
      if (gas.zone_end(n) != now) {
        zones_at.remove(n, zone_level[n]);
        gas.shorten_zone(n, now);
        ended_zones.push_back(n);
        for (const std::size_t e : {n, n + 1})
          if (e > 0 && gas.edge_end(e) > now) {
            edges_at.remove(e, edge_level[e]);
            gas.shorten_edge(e, now);
            ended_edges.push_back(e);
          }
        woken = true;
      }
      zone_level[n] = needed;
      refined.push_back(n);
    }
  }
  return woken;
}

}  // namespace onion::sim
