// Dark shells on block timesteps (gravity/block_shells.hpp): their levels and steps, and the
// order of every gas edge and dark shell by radius, from which each one's gravity over its step
// comes.
#include <algorithm>
#include <limits>

#include "onion/gravity/block_shells.hpp"
#include "onion/gravity/shells.hpp"
#include "onion/sim/block_steps.hpp"
#include "onion/sim/simulation.hpp"

namespace onion {

namespace {
// Where paths fold back: at the hard sphere r_c, nowhere for an absorbing centre.
double fold_radius(const gravity::DarkCentre& centre) {
  return centre.absorbing ? -std::numeric_limits<double>::infinity() : centre.r_c;
}
}  // namespace

// At the block's start: each dark shell's level from eq (19), its first step, and the order.
void Simulation::start_dark_block() {
  sim::BlockSteps& b = *block_;
  const DarkShells& dark = state_.dark;
  const std::size_t n = dark.size();
  b.dark_start.assign(n, 0);
  b.dark_ticks.assign(n, 0);
  b.dark_level.resize(n);
  for (std::size_t j = 0; j < n; ++j) b.dark_level[j] = level_of(b.dark_limits[j], -1);
  b.dark_at.clear();
  for (std::size_t j = 0; j < n; ++j) {
    b.dark_ticks[j] = b.clock.ticks(b.dark_level[j]);
    b.dark_at.add(j, b.dark_level[j]);
  }
  b.dark_absorbed.assign(n, 0);
  b.order.begin(state_, b.clock.duration(1), fold_radius(centre_));
}

// The dark shells whose steps end now move to their places, booking what they passed, before
// any step of this tick is taken: a pair is booked to both before either takes its step. (Edges
// woken by the neighbour limiter arrive later, but they pass only dark shells, which step
// after every edge.)
void Simulation::arrive_dark_shells() {
  sim::BlockSteps& b = *block_;
  const std::size_t edges = state_.gas.edges();
  for (const std::size_t j : b.ended_dark) b.order.arrive(edges + j, static_cast<double>(b.now));
}

// The dark shells whose steps end now take them, each with the mass it felt over its step (what
// passed it on the way to its place now); then every edge and dark shell whose step ended now
// takes its place from its end.
void Simulation::step_dark_shells() {
  sim::BlockSteps& b = *block_;
  DarkShells& dark = state_.dark;
  const GasState& gas = state_.gas;
  const std::size_t edges = gas.edges();
  const auto now = static_cast<double>(b.now);
  for (const std::size_t j : b.ended_dark) {
    const CrossedMass mass = b.order.step_mass(edges + j, static_cast<double>(b.dark_start[j]),
                                               static_cast<double>(b.dark_ticks[j]));
    const gravity::DarkStepEnd end =
        gravity::dark_block_step(dark.r[j], dark.v[j], b.clock.duration(b.dark_ticks[j]), mass,
                                 fold_radius(centre_), scheme_.gravity, scheme_.lambda);
    dark.r[j] = end.r;
    dark.v[j] = end.v;
    dark.accel[j] = end.a;
    if (centre_.absorbing && end.r < centre_.r_c) {
      // Absorbed (§3.3): it waits at the centre, still, until the block's end adds its mass to
      // the core (gravity::absorb_inside), and everything it passed on the way there counts it
      // inside from now on, as it will count the core.
      dark.r[j] = dark.v[j] = dark.accel[j] = 0.0;
      b.dark_absorbed[j] = 1;
    }
    b.dark_start[j] = b.now;
    b.dark_ticks[j] = 0;
    ++summary_.level(b.dark_level[j]).dark_updates;
    b.count_step(b.dark_level[j]);
  }
  summary_.dark_updates += static_cast<long>(b.ended_dark.size());
  for (const std::size_t e : b.ended_edges)
    b.order.end_step(e, now, gas.r[e], gas.v[e], gas.accel[e]);
  for (const std::size_t j : b.ended_dark)
    b.order.end_step(edges + j, now, dark.r[j], dark.v[j], dark.accel[j]);
}

// The edges and dark shells that ended now start their steps from their interior masses now
// (an edge's is also its eq (19) limit's); the dark shells on their next levels.
void Simulation::start_dark_steps() {
  sim::BlockSteps& b = *block_;
  DarkShells& dark = state_.dark;
  const std::size_t edges = state_.gas.edges();
  for (const std::size_t e : b.ended_edges) state_.gas.m[e] = b.order.start_step(e);
  for (const std::size_t j : b.ended_dark) {
    dark.m_int[j] = b.order.start_step(edges + j);
    if (b.dark_absorbed[j] != 0) continue;
    const int wanted = level_of(hydro::dark_limit(dark, dt_params_, j), b.dark_level[j]);
    b.dark_level[j] = hydro::next_level(b.dark_level[j], wanted, b.now, b.clock);
    b.dark_ticks[j] = hydro::to_next_multiple(b.now, b.clock.ticks(b.dark_level[j]));
    b.dark_at.add(j, b.dark_level[j]);
  }
}

// At the block's end, everything in step: the interior masses of all from one merge, as the
// global step leaves them, and the dark shells in order of radius again.
void Simulation::end_dark_block() {
  if (centre_.absorbing) gravity::absorb_inside(state_, centre_.r_c);
  gravity::interior_masses(state_);
  if (!scheme_.gravity) std::fill(state_.dark.accel.begin(), state_.dark.accel.end(), 0.0);
}

}  // namespace onion
