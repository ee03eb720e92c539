#pragma once
#include <cstddef>
#include <vector>

#include "onion/core/crossed_mass.hpp"
#include "onion/core/state.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/levels.hpp"

// The compatible update (gas_scheme.hpp) on block timesteps: each gas edge and zone on a step
// of its own, each starting on a tick of the block (levels.hpp), edges at least as finely as
// their zones.
//
// A zone's pressure is constant over its step, as every zone's is over the global step: p + q
// predicted at the step's midpoint when the step starts, from the zone's start state and its
// edges', each edge moved by r + v tau + a tau^2/2 with its last acceleration and q taken from
// v + a tau (eqs 10, 11, 15 and eq 14 over the half step; the global step's predictor, which
// drifts by v alone and takes q from v^n, is this with a = 0). An edge's step is taken when it
// ends, from its start: accelerated by its zones' pressures (eq 9 at the midpoint) and moved by
// the mean of its velocities, it books each zone the work of that zone's pressure over its
// displacement. The kinetic energy the edge gains is what its two zones are booked to lose, so
// that the work between levels balances as the global step's does: without gravity, cooling
// and p_ext the total energy is conserved to round-off. A zone's step ends with its edges' (they
// are as fine): it takes its booked work, -P times the volume its edges swept, and its density
// from where they now are (eq 11); one pressure per step keeps u^n + w >= 0 wherever the
// global step keeps it. Taking an edge's step at its end lets a step end early, which the
// neighbour limiter's wake-ups need.
namespace onion::hydro {

class BlockGas {
 public:
  // A block starts: every element at the start of a step at tick 0, nothing booked.
  void begin(const GasState& gas);

  // Zone z or edge e starts a step at tick `at` on a level of `level_ticks`: to the level's next
  // tick, a whole step if `at` is one of its ticks and a shorter one after a wake-up. Its state
  // in `gas` is its start. So every element's steps end on its level's ticks, and a zone's
  // end on those of its edges, which are as fine. A zone starts with its edges (they ended
  // with it), after they have committed: its pressure over the step is predicted at the
  // step's midpoint then (q into gas.q).
  void start_zone(GasState& gas, const SchemeParams& params, const BlockClock& clock, std::size_t z,
                  Tick at, Tick level_ticks);
  void start_edge(std::size_t e, Tick at, Tick level_ticks);
  // The block's clock gains `levels` finer levels (BlockClock::depth): every tick count
  // scales by 2^levels.
  void deepen(int levels);
  // Ends a step sooner, at tick `end` (not before the current tick).
  void shorten_zone(std::size_t z, Tick end) { zone_ticks_[z] = end - zone_start_[z]; }
  void shorten_edge(std::size_t e, Tick end) { edge_ticks_[e] = end - edge_start_[e]; }

  // Edge e >= 1 takes its step, which ends at tick `now`, from its state in `gas`: its end is
  // kept apart until commit_edge (the other edges that end now predict from its start, with its
  // last acceleration), and its work is booked to its zones. Its gravity is that of gas.m[e],
  // or, where dark shells cross it, of `crossed` (core/crossed_mass.hpp).
  void step_edge(GasState& gas, const SchemeParams& params, const BlockClock& clock, std::size_t e,
                 const CrossedMass* crossed = nullptr);
  // Edge e's step ends: its end state and the acceleration of the step into gas, from which
  // predictions now start.
  void commit_edge(GasState& gas, std::size_t e);
  // Zone z's step ends (after its edges'): rho^n into work.rho_old[z], rho at its edges' new
  // positions into gas.rho (eq 11), the booked work and its viscous part into work.work[z] and
  // work.viscous_work[z]; u and p stay at the start of the step. work must be sized to the
  // zones.
  void finish_zone(GasState& gas, std::size_t z, ZoneWork& work);

  [[nodiscard]] Tick edge_start(std::size_t e) const { return edge_start_[e]; }
  [[nodiscard]] Tick edge_ticks(std::size_t e) const { return edge_ticks_[e]; }
  [[nodiscard]] Tick edge_end(std::size_t e) const { return edge_start_[e] + edge_ticks_[e]; }
  [[nodiscard]] Tick zone_end(std::size_t z) const { return zone_start_[z] + zone_ticks_[z]; }
  [[nodiscard]] Tick zone_ticks(std::size_t z) const { return zone_ticks_[z]; }

  // The pressure p + q of zone z predicted at `half_ticks` half ticks into the block, with its
  // viscous part q.
  struct Pressure {
    double total, q;
  };
  [[nodiscard]] Pressure predicted_pressure(const GasState& gas, const SchemeParams& params,
                                            const BlockClock& clock, std::size_t z,
                                            Tick half_ticks) const;

 private:
  std::vector<Tick> edge_start_, edge_ticks_, zone_start_, zone_ticks_;
  std::vector<double> r_end_, v_end_, a_end_;
  std::vector<Pressure> pressure_;           // each zone's over its step
  std::vector<double> work_, viscous_work_;  // booked since the zone's step started, specific
};

}  // namespace onion::hydro
