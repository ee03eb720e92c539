// [scheme] timesteps = "block": the step loop's step as a block of individual steps
// (hydro/block_scheme.hpp for the gas, hydro/levels.hpp for the levels).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "onion/core/error.hpp"
#include "onion/energy/preheat.hpp"
#include "onion/sim/block_steps.hpp"
#include "onion/sim/phase_clock.hpp"
#include "onion/sim/simulation.hpp"

namespace onion {

namespace {

double seconds_since(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

void Simulation::zone_cooling_limits(std::span<const std::size_t> zones, double redshift) {
  sim::BlockSteps& b = *block_;
  b.cool_limit.resize(state_.gas.zones());
  if (!integrator_ || !integrator_->needs_cooling_timestep()) return;
  const GasState& gas = state_.gas;
  b.group.clear();
  for (const std::size_t z : zones)
    if (gas.u[z] > 0.0) b.group.push_back(z);
  if (cooling_->redshift() != redshift) cooling_->set_redshift(redshift);
  const std::span<const double> rates = integrator_->net_rates(gas.rho, gas.u, b.group);
  for (const std::size_t z : zones) b.cool_limit[z] = std::numeric_limits<double>::infinity();
  for (const std::size_t z : b.group)
    b.cool_limit[z] = hydro::zone_cooling_limit(gas, rates, z, dt_params_.c_cool);
}

double Simulation::zone_step_limit(std::size_t z) const {
  const double limit = hydro::zone_limit(state_.gas, dt_params_, z);
  return integrator_ && integrator_->needs_cooling_timestep()
             ? std::min(limit, block_->cool_limit[z])
             : limit;
}

// The level of a step limit (times [scheme] block_safety), searched from `hint` (the
// element's level so far; -1: none), the block's clock gaining finer levels if it needs them.
int Simulation::level_of(double limit, int hint) {
  sim::BlockSteps& b = *block_;
  const double scaled = opts_.scheme.block_safety * limit;
  const int level = hint < 0 ? hydro::level_for(scaled, b.clock.delta, hydro::kMaxDepth)
                             : hydro::level_near(scaled, b.clock.delta, hydro::kMaxDepth, hint);
  // 2^-60 of a block's length: a limit that has fallen to 0 (a crushed zone) or not a number,
  // which the global step reports as a broken state too.
  if (level == hydro::kMaxDepth)
    throw NumericalError(fmt::format(
        "step {}, t = {:.10g}: a step limit of eqs (19)-(22) fell to {} within a block of "
        "length {}: the state there is broken",
        state_.step + 1, b.clock.time(b.now), limit, b.clock.delta));
  if (level > b.clock.depth()) {
    const int more = level - b.clock.depth();
    b.deepen(more);
    b.now <<= more;
    b.clock.set_depth(level);
  }
  return level;
}

// The levels at the block's start from the limits in b.limits: each element's own criteria,
// the neighbour limiter, and edges at least as fine as their zones.
void Simulation::start_levels() {
  sim::BlockSteps& b = *block_;
  const GasState& gas = state_.gas;
  const std::size_t zones = gas.zones();
  b.zone_level.resize(zones);
  b.edge_level.assign(gas.edges(), 0);
  for (std::size_t z = 0; z < zones; ++z) b.zone_level[z] = level_of(b.limits.zone[z], -1);
  hydro::limit_neighbours(b.zone_level);
  for (std::size_t e = 1; e < gas.edges(); ++e)
    b.edge_level[e] = hydro::edge_level(level_of(b.limits.edge[e], -1), b.zone_level, e);
  b.zones_at.clear();
  b.edges_at.clear();
  for (std::size_t z = 0; z < zones; ++z) b.zones_at.add(z, b.zone_level[z]);
  for (std::size_t e = 1; e < gas.edges(); ++e) b.edges_at.add(e, b.edge_level[e]);
}

// The levels of the zones whose steps ended now (ended_zones from `first` on): their criteria,
// falling at once, rising by one where the coarser step can start, and at most one level
// coarser than a neighbour.
void Simulation::next_zone_levels(std::size_t first) {
  sim::BlockSteps& b = *block_;
  const std::size_t zones = state_.gas.zones();
  const std::span<const std::size_t> ended = std::span(b.ended_zones).subspan(first);
  zone_cooling_limits(ended, cooling_redshift(b.clock.time(b.now)));
  for (const std::size_t z : ended) {
    int wanted = level_of(zone_step_limit(z), b.zone_level[z]);
    if (z > 0) wanted = std::max(wanted, b.zone_level[z - 1] - 1);
    if (z + 1 < zones) wanted = std::max(wanted, b.zone_level[z + 1] - 1);
    b.zone_level[z] = hydro::next_level(b.zone_level[z], wanted, b.now, b.clock);
  }
}

// The levels of the edges whose steps ended now: as for the zones, and at least as fine as
// either zone.
void Simulation::next_edge_levels() {
  sim::BlockSteps& b = *block_;
  for (const std::size_t e : b.ended_edges) {
    const int own = level_of(hydro::edge_limit(state_.gas, dt_params_, e), b.edge_level[e]);
    b.edge_level[e] =
        hydro::next_level(b.edge_level[e], hydro::edge_level(own, b.zone_level, e), b.now, b.clock);
  }
}

// The zones of `ended` end their steps now: density (eq 11), energy (eq 14, or an integrator
// with cooling over each zone's own step: one solve per step length), pressure (eq 4) and
// shell events.
void Simulation::finish_zones(std::span<const std::size_t> ended) {
  sim::BlockSteps& b = *block_;
  GasState& gas = state_.gas;
  const hydro::BlockClock& c = b.clock;
  for (const std::size_t z : ended) {
    b.gas.finish_zone(gas, z, work_);
    RunSummary::Level& level = summary_.level(b.zone_level[z]);
    b.count_step(b.zone_level[z]);
    ++level.zone_updates;
    level.zone_time += c.duration(b.gas.zone_ticks(z));
  }
  summary_.zone_updates += static_cast<long>(ended.size());
  {
    if (!integrator_) {
      for (const std::size_t z : ended) gas.u[z] += work_.work[z];  // eq (14)
    } else {
      const auto since = std::chrono::steady_clock::now();
      zone_radiated_.resize(gas.zones());
      b.lengths.clear();
      for (const std::size_t z : ended)  // a few distinct lengths among many zones
        if (std::find(b.lengths.begin(), b.lengths.end(), b.gas.zone_ticks(z)) == b.lengths.end())
          b.lengths.push_back(b.gas.zone_ticks(z));
      std::sort(b.lengths.begin(), b.lengths.end());
      for (const hydro::Tick ticks : b.lengths) {
        b.group.clear();
        for (const std::size_t z : ended)
          if (b.gas.zone_ticks(z) == ticks) b.group.push_back(z);
        if (!std::is_sorted(b.group.begin(), b.group.end()))  // the integrators take them so
          std::sort(b.group.begin(), b.group.end());
        const double t = c.time(b.now - ticks), dt = c.duration(ticks);
        for (const std::size_t z : b.group) u_before_[z] = gas.u[z];
        const energy::EnergyStep step{.t = t,
                                      .dt = dt,
                                      .redshift = cooling_redshift(t + 0.5 * dt),
                                      .u = gas.u,
                                      .rho_old = work_.rho_old,
                                      .rho_new = gas.rho,
                                      .work = work_.work,
                                      .dm = gas.dm,
                                      .active = {},
                                      .dt_zone = {},
                                      .zones = b.group};
        radiated_ += integrator_->advance(step);
        for (const std::size_t z : b.group)
          zone_radiated_[z] = (u_before_[z] + work_.work[z]) - gas.u[z];
      }
      b.energy_seconds += seconds_since(since);
    }
  }
  for (const std::size_t z : ended)
    gas.p[z] = (scheme_.gamma - 1.0) * gas.rho[z] * gas.u[z];  // eq (4)
  events_.update_zones(
      gas, ended, work_.viscous_work, [this](std::size_t i) { return temperature_of(i); },
      integrator_ ? std::span<const double>(zone_radiated_) : std::span<const double>(),
      c.time(b.now), wall_->ids());
}

// One tick of the block: the elements whose steps end now, and those the neighbour limiter
// wakes, end their steps; then each starts its next.
void Simulation::block_tick() {
  sim::BlockSteps& b = *block_;
  GasState& gas = state_.gas;
  const auto since = std::chrono::steady_clock::now();
  const hydro::Tick finest = b.clock.ticks(b.finest());
  b.now = (b.now / finest + 1) * finest;
  const int aligned = hydro::aligned_level(b.now, b.clock);
  for (int level = aligned; level <= b.finest(); ++level) ++summary_.level(level).steps;
  b.ended_edges.clear();
  b.ended_zones.clear();
  b.ended_dark.clear();
  b.edges_at.take_from(aligned, b.ended_edges);
  b.zones_at.take_from(aligned, b.ended_zones);
  b.dark_at.take_from(aligned, b.ended_dark);
  const bool last = b.now == b.clock.end();
  if (has_dark_) arrive_dark_shells();
  std::size_t edges_done = 0, zones_done = 0;
  do {
    const std::span<const std::size_t> edges = std::span(b.ended_edges).subspan(edges_done);
    if (has_dark_)  // all that pass them are booked before any takes its step
      for (const std::size_t e : edges) b.order.arrive(e, static_cast<double>(b.now));
    for (const std::size_t e : edges) {
      if (!has_dark_) {
        b.gas.step_edge(gas, scheme_, b.clock, e);
        continue;
      }
      const CrossedMass crossed = b.order.step_mass(e, static_cast<double>(b.gas.edge_start(e)),
                                                    static_cast<double>(b.gas.edge_ticks(e)));
      b.gas.step_edge(gas, scheme_, b.clock, e, &crossed);
    }
    for (const std::size_t e : edges) {
      b.gas.commit_edge(gas, e);
      ++summary_.level(b.edge_level[e]).edge_updates;
      b.count_step(b.edge_level[e]);
    }
    summary_.edge_updates += static_cast<long>(edges.size());
    edges_done = b.ended_edges.size();
    finish_zones(std::span(b.ended_zones).subspan(zones_done));
    if (last) break;
    next_zone_levels(zones_done);
    const std::size_t first = zones_done;
    zones_done = b.ended_zones.size();
    if (!b.wake_neighbours(first)) break;
  } while (true);
  if (has_dark_) step_dark_shells();
  if (!last) start_next_steps();
  book_tick_time(seconds_since(since));
}

// Each step's share of a tick's wall seconds, to the step's level.
void Simulation::book_tick_time(double seconds) {
  sim::BlockSteps& b = *block_;
  long steps = 0;
  for (const long n : b.level_steps) steps += n;
  const double share = seconds / static_cast<double>(steps);
  for (std::size_t k = 0; k < b.level_steps.size(); ++k) {
    if (b.level_steps[k] != 0)
      summary_.level(static_cast<int>(k)).wall_seconds +=
          share * static_cast<double>(b.level_steps[k]);
    b.level_steps[k] = 0;
  }
}

// The elements that ended now start their next steps, edges as fine as their zones.
void Simulation::start_next_steps() {
  sim::BlockSteps& b = *block_;
  GasState& gas = state_.gas;
  if (has_dark_) start_dark_steps();  // before the edges' levels: their eq (19) needs gas.m
  next_edge_levels();
  const hydro::BlockClock& c = b.clock;
  for (const std::size_t z : b.ended_zones) {
    b.gas.start_zone(gas, scheme_, c, z, b.now, c.ticks(b.zone_level[z]));
    b.zones_at.add(z, b.zone_level[z]);
  }
  for (const std::size_t e : b.ended_edges) {
    b.gas.start_edge(e, b.now, c.ticks(b.edge_level[e]));
    b.edges_at.add(e, b.edge_level[e]);
  }
}

// One block: every element from the block's start to its end on steps of its own level.
hydro::Timestep Simulation::block_step() {
  RunSummary::Parts& parts = summary_.wall_parts;
  sim::PhaseClock phase(parts.timestep);
  const hydro::Timestep dt = choose_timestep();  // the shortest step, and its limiter
  sim::BlockSteps& b = *block_;
  GasState& gas = state_.gas;
  const std::size_t zones = gas.zones(), edges = gas.edges();
  hydro::timestep_limits(gas, dt_params_, b.limits);
  b.ended_zones.resize(zones);
  std::iota(b.ended_zones.begin(), b.ended_zones.end(), std::size_t{0});
  zone_cooling_limits(b.ended_zones, cooling_redshift(state_.t));
  if (integrator_ && integrator_->needs_cooling_timestep())  // zone_step_limit, for all zones
    for (std::size_t z = 0; z < zones; ++z)
      b.limits.zone[z] = std::min(b.limits.zone[z], b.cool_limit[z]);
  double longest = 0.0;
  for (std::size_t z = 0; z < zones; ++z) longest = std::max(longest, b.limits.zone[z]);
  for (std::size_t e = 1; e < edges; ++e) longest = std::max(longest, b.limits.edge[e]);
  b.dark_limits.resize(state_.dark.size());
  for (std::size_t j = 0; j < state_.dark.size(); ++j) {
    b.dark_limits[j] = hydro::dark_limit(state_.dark, dt_params_, j);
    longest = std::max(longest, b.dark_limits[j]);
  }
  int span = 0;
  while (span < opts_.scheme.block_levels && std::ldexp(dt.dt, span + 1) <= longest) ++span;
  // A block ends at the next snapshot, so that snapshots show the state where they are due.
  double delta =
      std::min(std::ldexp(opts_.scheme.block_safety * dt.dt, span), opts_.run.t_end - state_.t);
  if (next_snapshot_ > state_.t) delta = std::min(delta, next_snapshot_ - state_.t);
  // And at the collapse time, where the summary records the virial sphere.
  if (t_collapse_ && *t_collapse_ > state_.t) delta = std::min(delta, *t_collapse_ - state_.t);
  b.clock = hydro::BlockClock(state_.t, delta, 0);
  b.now = 0;
  b.energy_seconds = 0.0;
  b.gas.begin(gas);
  start_levels();
  if (has_dark_) start_dark_block();
  b.start = gas;  // what a failed block shows
  if (has_dark_) b.start_dark = state_.dark;
  work_.rho_old.resize(zones);
  work_.work.resize(zones);
  work_.viscous_work.resize(zones);
  u_before_.resize(zones);
  for (std::size_t z = 0; z < zones; ++z)
    b.gas.start_zone(gas, scheme_, b.clock, z, 0, b.clock.ticks(b.zone_level[z]));
  for (std::size_t e = 1; e < edges; ++e) b.gas.start_edge(e, 0, b.clock.ticks(b.edge_level[e]));
  phase.enter(parts.dynamics);
  try {
    while (b.now < b.clock.end()) block_tick();
  } catch (const NumericalError& e) {
    gas = b.start;  // the last snapshot shows the block's start, which the message names
    if (has_dark_) state_.dark = b.start_dark;
    throw NumericalError(fmt::format("step {}: {}", state_.step + 1, e.what()));
  }
  if (has_dark_) end_dark_block();
  state_.advance_clock(delta);
  phase.enter(parts.shells);
  parts.dynamics -= b.energy_seconds;  // the energy solves within the block's dynamics
  parts.energy += b.energy_seconds;
  temperatures_.forget(zones);
  if (opts_.gas.preheat_temperature > 0.0) {
    radiated_ -= energy::hold_unshocked(gas, preheat_energy(), events_.t_shock(), wall_->ids());
    hydro::equation_of_state(scheme_.gamma, gas.rho, gas.u, gas.p);  // eq (4)
  }
  apply_inner_wall();
  ++summary_.limiter_steps[static_cast<std::size_t>(dt.limiter)];
  return {delta, dt.limiter, dt.index};
}

}  // namespace onion
