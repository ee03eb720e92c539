// The cost of one adiabatic gas step with self-gravity, as Simulation::run pays it: the
// timestep of eqs (18)-(22), hydro::advance (kick, drift, update_zones, interior masses,
// acceleration) and the invariant check, for N = 1e3 ... 1e6 zones on one core.
//
//   bench_gas_step [seconds_per_repetition [repetitions]]
//
// Each N runs enough steps for about `seconds_per_repetition` (default 0.6 s), `repetitions`
// times (default 5), every repetition from a copy of the same initial state; the best
// repetition is reported, as ns per zone-step, in total (the un-instrumented step loop) and by
// part (a second loop with a clock read around each part; the clock costs ~20 ns a read, so
// the parts are a little pessimistic at small N). Prints JSON on stdout.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

#include "bench_common.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/core/multiversion.hpp"
#include "onion/core/state.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/input/options.hpp"
#include "onion/io/json.hpp"
#include "onion/problems/polytrope.hpp"
#include "onion/problems/problem.hpp"
#include "onion/sim/invariants.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace onion;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// An unrelaxed n = 1.5 polytrope (G = M = R = 1) set in motion by a standing velocity wave of
// two wavelengths across the star, at 1% of sqrt(GM/R): zones are compressed (q > 0) in some
// places and expand in others, as in a collapse. The polytrope's own radial mode
// ([polytrope] mode) would do, but problems::radial_modes takes O(N^2) time and memory.
State make_state(long n_zones, const Options& opts_in) {
  Options opts = opts_in;
  opts.initial.n_shells = n_zones;
  State state = problems::initial_state(opts);
  GasState& gas = state.gas;
  const double r_out = gas.r.back();
  for (std::size_t i = 1; i < gas.edges(); ++i)
    gas.v[i] = 0.01 * std::sin(4.0 * pi * gas.r[i] / r_out);
  return state;
}

// What Simulation::step does before advancing: the timestep and its sanity check.
hydro::Timestep checked_timestep(const State& state, const hydro::TimestepParams& params) {
  const hydro::Timestep dt = hydro::gas_timestep(state.gas, params);
  if (!(dt.dt > 0.0) || !std::isfinite(dt.dt)) throw NumericalError("bench: no finite timestep");
  return dt;
}

// One step as Simulation::run takes it.
void full_step(State& state, const hydro::SchemeParams& scheme, const hydro::TimestepParams& dtp) {
  const hydro::Timestep dt = checked_timestep(state, dtp);
  hydro::advance(state, scheme, dt.dt, gravity::interior_mass_gas_only);
  check_gas_invariants(state);
}

enum Part : std::size_t {
  timestep,
  kick_drift,
  update_zones,
  interior_mass,
  acceleration,
  invariants,
  n_parts
};
constexpr std::array<const char*, n_parts> part_names = {
    "timestep", "kick_drift", "update_zones", "interior_mass", "acceleration", "invariants"};

// The same step as full_step, taken apart as hydro::advance takes it (gas_scheme_inl.hpp),
// with the seconds of each part added to `seconds`.
void timed_step(State& state, const hydro::SchemeParams& scheme, const hydro::TimestepParams& dtp,
                std::array<double, n_parts>& seconds) {
  GasState& gas = state.gas;
  Clock::time_point t0 = Clock::now();
  auto lap = [&](Part part) {
    const Clock::time_point t1 = Clock::now();
    seconds[part] += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };
  const double dt_next = checked_timestep(state, dtp).dt;
  lap(timestep);
  const double dt_n = 0.5 * (state.dt_prev + dt_next);  // eq (12)
  hydro::kick(gas, dt_n, scheme.t_relax);
  hydro::drift(gas, dt_next);
  lap(kick_drift);
  hydro::update_zones(gas, scheme);
  lap(update_zones);
  gravity::interior_mass_gas_only(state);
  lap(interior_mass);
  hydro::edge_acceleration(gas, scheme, gas.accel);
  lap(acceleration);
  state.t += dt_next;
  state.dt_prev = dt_next;
  ++state.step;
  check_gas_invariants(state);
  lap(invariants);
}

nlohmann::ordered_json measure(long n_zones, const Options& opts, double seconds, int repetitions) {
  const hydro::SchemeParams scheme = problems::scheme_params(opts);
  const hydro::TimestepParams dtp = problems::timestep_params(opts);
  const State initial = make_state(n_zones, opts);
  const double zones = static_cast<double>(n_zones);

  // Calibrate the number of steps a repetition takes.
  long steps = 0;
  {
    State state = initial;
    const Clock::time_point t0 = Clock::now();
    while (seconds_since(t0) < 0.1 * seconds) {
      full_step(state, scheme, dtp);
      ++steps;
    }
    steps = std::max(10L, static_cast<long>(std::ceil(10.0 * static_cast<double>(steps))));
  }

  double best_total = std::numeric_limits<double>::infinity();
  std::array<double, n_parts> best_part;
  best_part.fill(std::numeric_limits<double>::infinity());
  double best_parts_sum = std::numeric_limits<double>::infinity();
  State state = initial;  // allocated once: no page faults inside the timed loops
  for (int rep = 0; rep < repetitions; ++rep) {
    state = initial;
    const Clock::time_point t0 = Clock::now();
    for (long k = 0; k < steps; ++k) full_step(state, scheme, dtp);
    best_total = std::min(best_total, seconds_since(t0));

    state = initial;
    std::array<double, n_parts> part{};
    for (long k = 0; k < steps; ++k) timed_step(state, scheme, dtp, part);
    double sum = 0.0;
    for (std::size_t p = 0; p < n_parts; ++p) {
      best_part[p] = std::min(best_part[p], part[p]);
      sum += part[p];
    }
    best_parts_sum = std::min(best_parts_sum, sum);
  }

  const double to_ns = 1e9 / (static_cast<double>(steps) * zones);
  nlohmann::ordered_json parts;
  for (std::size_t p = 0; p < n_parts; ++p) parts[part_names[p]] = best_part[p] * to_ns;
  nlohmann::ordered_json result;
  result["zones"] = n_zones;
  result["steps_per_repetition"] = steps;
  result["ns_per_zone_step"] = best_total * to_ns;
  result["parts_ns_per_zone_step"] = parts;
  result["parts_sum_ns_per_zone_step"] = best_parts_sum * to_ns;
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  const auto budget = onion::bench::parse_budget(
      argc, argv, 0.6, "bench_gas_step [seconds_per_repetition [repetitions]]");
  if (!budget) return 2;
  const auto [seconds, repetitions] = *budget;
  Options opts;  // the defaults: adiabatic gamma = 5/3 gas with self-gravity, a free surface
  opts.problem<problems::PolytropeOptions>().relax_time = 0.0;
  opts.problem<problems::PolytropeOptions>().mode = 0;  // motion comes from make_state instead

  nlohmann::ordered_json results;
  for (const long n : {1000L, 10000L, 100000L, 1000000L})
    results[std::to_string(n)] = measure(n, opts, seconds, repetitions);

  nlohmann::ordered_json out = onion::bench::report_head(
      "gas_step",
      "adiabatic gas step with self-gravity (gas_timestep, hydro::advance with "
      "interior_mass_gas_only, check_gas_invariants), one core, best of repetitions",
      "seconds_per_repetition", *budget);
  out["results"] = results;
  std::cout << json_text(out) << '\n';
  return 0;
}
