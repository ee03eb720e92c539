#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "onion/core/state.hpp"
#include "onion/gravity/block_shells.hpp"
#include "onion/hydro/block_scheme.hpp"
#include "onion/hydro/levels.hpp"
#include "onion/hydro/timestep.hpp"

// What Simulation::block_step keeps between its blocks (scratch: nothing here outlives a
// block, so a checkpoint at a block's end needs none of it).
namespace onion::sim {

// The elements (zones or edges) of each level: those of the levels whose ticks divide a tick
// are the ones whose steps end there, so a tick visits only them.
class LevelLists {
 public:
  void clear() {
    for (std::vector<std::size_t>& l : at_) l.clear();
  }
  // Each list is kept ascending, so that the zones that end at a tick are ascending runs and
  // the integrators, which take them ascending, seldom need a sort.
  void add(std::size_t i, int level) {
    const auto k = static_cast<std::size_t>(level);
    if (at_.size() <= k) at_.resize(k + 1);
    std::vector<std::size_t>& l = at_[k];
    if (l.empty() || l.back() < i)
      l.push_back(i);
    else
      l.insert(std::upper_bound(l.begin(), l.end(), i), i);
  }
  void remove(std::size_t i, int level) {
    std::vector<std::size_t>& l = at_[static_cast<std::size_t>(level)];
    l.erase(std::find(l.begin(), l.end(), i));
  }
  // Moves the elements of the levels from `first` on to the end of `out`.
  void take_from(int first, std::vector<std::size_t>& out) {
    for (std::size_t k = static_cast<std::size_t>(first); k < at_.size(); ++k) {
      out.insert(out.end(), at_[k].begin(), at_[k].end());
      at_[k].clear();
    }
  }
  // The finest level with an element; -1 if none.
  [[nodiscard]] int finest() const {
    for (std::size_t k = at_.size(); k-- > 0;)
      if (!at_[k].empty()) return static_cast<int>(k);
    return -1;
  }

 private:
  std::vector<std::vector<std::size_t>> at_;
};

struct BlockSteps {
  hydro::BlockGas gas;
  hydro::BlockClock clock;
  hydro::Tick now = 0;
  double energy_seconds = 0.0;  // of the energy solves in this block
  hydro::TimestepLimits limits;
  std::vector<int> zone_level, edge_level;
  LevelLists zones_at, edges_at;
  std::vector<std::size_t> ended_edges, ended_zones, group, refined;
  // Dark shells, in their order at the block's start, which the block keeps: levels from eq (19)
  // alone (collisionless: no neighbour limiter), steps from their start tick for their ticks.
  std::vector<int> dark_level;
  std::vector<double> dark_limits;  // eq (19) per shell at the block's start
  std::vector<hydro::Tick> dark_start, dark_ticks;
  LevelLists dark_at;
  std::vector<std::size_t> ended_dark;
  std::vector<char> dark_absorbed;  // by an absorbing centre within the block
  // With dark shells: every gas edge and dark shell by radius, for their interior masses.
  gravity::ShellOrder order;
  // The block's clock gains `levels` finer levels: every tick count scales by 2^levels.
  void deepen(int levels) {
    gas.deepen(levels);
    for (std::vector<hydro::Tick>* ticks : {&dark_start, &dark_ticks})
      for (hydro::Tick& t : *ticks) t <<= levels;
    order.deepen(levels);
  }
  // The finest level with an edge or a dark shell: the ticks' spacing.
  [[nodiscard]] int finest() const { return std::max(edges_at.finest(), dark_at.finest()); }
  std::vector<long> level_steps;  // per level, the steps that ended at this tick
  void count_step(int level) {
    const auto k = static_cast<std::size_t>(level);
    if (level_steps.size() <= k) level_steps.resize(k + 1, 0);
    ++level_steps[k];
  }
  std::vector<hydro::Tick> lengths;  // the step lengths of the zones that end at a tick
  std::vector<double> cool_limit;    // eq (21) per zone, explicit integrator
  GasState start;                    // the gas at the block's start, for a failed block
  DarkShells start_dark;             // and the dark shells

  // The neighbour limiter once the zones that ended now have their levels (ended_zones from
  // `first` on): a zone more than one level coarser than a neighbour is refined, and if it is
  // within a step, woken: that step and its edges' end now (Saitoh & Makino 2009), and they
  // join the ended lists. Refining one zone may call for its other neighbour, and so on
  // outwards. Whether any zone was woken.
  bool wake_neighbours(std::size_t first);
};

}  // namespace onion::sim
