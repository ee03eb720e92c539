// The cost of the dark-matter part of a step, as Simulation::step pays it, on one core:
//
//   1. pure dark matter, N_d = 1e4, 1e5, 1e6: ns per dark-shell step for the whole step
//      (dark_timestep, the dark kick and drift with reflection, the incremental sort, the merge
//      that gives the interior masses and accelerations, the invariant check), and by part;
//   2. a mixed run (N_g = 1e4 gas zones with N_d = 1e4 and 1e5 dark shells): the split of the
//      step's time between the gas (timestep, kick, drift, zones, accelerations, invariants), the
//      dark shells (timestep, kick, drift, invariants) and the interior masses (sort and merge).
//
//   bench_dark_step [seconds_per_repetition [repetitions]]
//
// The dark shells are a relaxed halo, not a cold top hat (whose shells never cross before the
// collapse and cost the sort nothing): radii uniform in [r_c, 1] (density ~ r^-2, the
// isothermal sphere), velocities Gaussian with the local circular speed sqrt(m/r) as dispersion,
// so that with dt of eq (19) many neighbours change places every step, as after a collapse.
// The mixed run puts the gas on the same radii (a cold uniform-mass sphere). Best of the
// repetitions, each from a copy of the same state. Prints JSON on stdout.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <random>
#include <string>

#include "bench_common.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/state.hpp"
#include "onion/gravity/shells.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/io/json.hpp"
#include "onion/problems/problem.hpp"
#include "onion/problems/tophat.hpp"
#include "onion/setup/config.hpp"
#include "onion/sim/invariants.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace onion;

constexpr double r_c = 0.01;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A halo of n_dark shells of total mass 1 and, if n_gas > 0, a cold gas sphere of mass 0.15
// in n_gas equal-mass zones from r_c to 1 on top of it.
State make_state(std::size_t n_dark, std::size_t n_gas) {
  State s;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> radius(r_c, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  s.dark.resize(n_dark);
  for (std::size_t j = 0; j < n_dark; ++j) {
    s.dark.r[j] = radius(rng);
    s.dark.m[j] = 1.0 / static_cast<double>(n_dark);
  }
  // Sorted once here (random radii would cost the insertion sort O(N^2) once); the steps then
  // keep the order incrementally.
  std::sort(s.dark.r.begin(), s.dark.r.end());
  s.gas.resize(n_gas);
  if (n_gas > 0) {
    const double dm = 0.15 / static_cast<double>(n_gas);
    for (std::size_t i = 0; i <= n_gas; ++i)
      s.gas.r[i] = r_c + (1.0 - r_c) * static_cast<double>(i) / static_cast<double>(n_gas);
    for (std::size_t i = 0; i < n_gas; ++i) {
      s.gas.dm[i] = dm;
      s.gas.rho[i] =
          dm / (4.0 * pi / 3.0 * (std::pow(s.gas.r[i + 1], 3) - std::pow(s.gas.r[i], 3)));
    }
    hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
  }
  gravity::interior_masses(s);
  for (std::size_t j = 0; j < n_dark; ++j)
    s.dark.v[j] = std::sqrt(s.dark.m_int[j] / s.dark.r[j]) * gauss(rng);
  hydro::edge_acceleration(s.gas, hydro::SchemeParams{}, s.gas.accel);
  return s;
}

// Inversions of r (pairs out of order), by merge sort: O(N log N), for the report only.
std::size_t inversions(std::vector<double> r) {
  std::vector<double> tmp(r.size());
  std::size_t count = 0;
  for (std::size_t width = 1; width < r.size(); width *= 2) {
    for (std::size_t lo = 0; lo < r.size(); lo += 2 * width) {
      const std::size_t mid = std::min(lo + width, r.size()),
                        hi = std::min(lo + 2 * width, r.size());
      std::size_t a = lo, b = mid, out = lo;
      while (a < mid && b < hi) {
        if (r[b] < r[a]) {
          count += mid - a;
          tmp[out++] = r[b++];
        } else {
          tmp[out++] = r[a++];
        }
      }
      while (a < mid) tmp[out++] = r[a++];
      while (b < hi) tmp[out++] = r[b++];
    }
    r.swap(tmp);
  }
  return count;
}

enum Part : std::size_t {
  gas_timestep,
  dark_timestep,
  gas_kick_drift_zones,
  dark_kick_drift,
  sort,
  merge,
  gas_acceleration,
  invariants_gas,
  invariants_dark,
  n_parts
};
constexpr std::array<const char*, n_parts> part_names = {
    "gas_timestep",          "dark_timestep",    "gas_kick_drift_zones", "dark_kick_drift", "sort",
    "merge_interior_masses", "gas_acceleration", "gas_invariants",       "dark_invariants"};

const hydro::SchemeParams scheme{};
const hydro::TimestepParams dt_params{};
const gravity::DarkCentre centre{r_c, false};

// One step as Simulation::step takes it.
void full_step(State& s) {
  hydro::Timestep dt = hydro::gas_timestep(s.gas, dt_params);
  dt = hydro::min(dt, hydro::dark_timestep(s.dark, dt_params.c_dyn));
  hydro::advance(s, scheme, dt.dt, [&](State& st) {
    gravity::dark_step(st, 0.5 * (st.dt_prev + dt.dt), dt.dt, centre);
  });
  check_gas_invariants(s);
  check_dark_invariants(s);
}

// The same step taken apart. interior_masses sorts first; called after sort_by_radius it
// finds the order sorted and passes over it once, which is counted in `merge`.
void timed_step(State& s, std::array<double, n_parts>& seconds) {
  Clock::time_point t0 = Clock::now();
  auto lap = [&](Part part) {
    const Clock::time_point t1 = Clock::now();
    seconds[part] += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };
  const hydro::Timestep dt_gas = hydro::gas_timestep(s.gas, dt_params);
  lap(gas_timestep);
  const double dt_next = hydro::min(dt_gas, hydro::dark_timestep(s.dark, dt_params.c_dyn)).dt;
  lap(dark_timestep);
  const double dt_n = 0.5 * (s.dt_prev + dt_next);
  hydro::kick(s.gas, dt_n, 0.0);
  hydro::drift(s.gas, dt_next);
  hydro::update_zones(s.gas, scheme);
  lap(gas_kick_drift_zones);
  gravity::dark_kick_drift(s.dark, dt_n, dt_next, r_c);
  lap(dark_kick_drift);
  gravity::sort_by_radius(s.dark);
  lap(sort);
  gravity::interior_masses(s);
  lap(merge);
  hydro::edge_acceleration(s.gas, scheme, s.gas.accel);
  lap(gas_acceleration);
  s.t += dt_next;
  s.dt_prev = dt_next;
  ++s.step;
  check_gas_invariants(s);
  lap(invariants_gas);
  check_dark_invariants(s);
  lap(invariants_dark);
}

// The cold top hat of §3.3 (delta_i = 0.3, R_i = 1, out to 4, Hubble flow at t_i = 1) in
// n_dark shells: no shell crosses another before the collapse, the physical opposite of the
// halo above.
State make_tophat(std::size_t n_dark) {
  Options o;
  o.initial.profile = "tophat";
  o.initial.n_shells = 0;
  o.dark.n_shells = static_cast<long>(n_dark);
  o.dark.r_c = 0.5;
  o.cosmology.omega_b = 0.0;
  o.problem<problems::TophatOptions>().r_outer = 4.0;
  o.output.progress = false;
  validate_options(o);
  return problems::initial_state(o);
}

nlohmann::ordered_json measure(const State& initial, double seconds, int repetitions) {
  const std::size_t n_dark = initial.dark.size(), n_gas = initial.gas.zones();
  long steps = 0;
  {
    State s = initial;
    const Clock::time_point t0 = Clock::now();
    while (seconds_since(t0) < 0.1 * seconds) {
      full_step(s);
      ++steps;
    }
    steps = std::max(10L, 10 * steps);
  }
  double best_total = std::numeric_limits<double>::infinity();
  std::array<double, n_parts> best_part;
  best_part.fill(std::numeric_limits<double>::infinity());
  State s = initial;
  for (int rep = 0; rep < repetitions; ++rep) {
    s = initial;
    const Clock::time_point t0 = Clock::now();
    for (long k = 0; k < steps; ++k) full_step(s);
    best_total = std::min(best_total, seconds_since(t0));
    s = initial;
    std::array<double, n_parts> part{};
    for (long k = 0; k < steps; ++k) timed_step(s, part);
    for (std::size_t p = 0; p < n_parts; ++p) best_part[p] = std::min(best_part[p], part[p]);
  }
  const double per_step = 1e9 / static_cast<double>(steps);
  // How much the shells cross: the inversions one kick and drift make, after the steps above
  // (which the sort has to undo on the next), per shell.
  {
    const double dt = hydro::dark_timestep(s.dark, dt_params.c_dyn).dt;
    gravity::dark_kick_drift(s.dark, dt, dt, r_c);
  }
  const double crossings = static_cast<double>(inversions(s.dark.r)) / static_cast<double>(n_dark);
  const double shells = static_cast<double>(n_dark);
  nlohmann::ordered_json result;
  result["dark_shells"] = static_cast<long>(n_dark);
  result["gas_zones"] = static_cast<long>(n_gas);
  result["steps_per_repetition"] = steps;
  result["ns_per_step"] = best_total * per_step;
  result["inversions_per_shell_step"] = crossings;
  if (n_gas == 0) {
    result["ns_per_dark_shell_step"] = best_total * per_step / shells;
    nlohmann::ordered_json parts;
    for (const Part p : {dark_timestep, dark_kick_drift, sort, merge, invariants_dark})
      parts[part_names[p]] = best_part[p] * per_step / shells;
    result["parts_ns_per_dark_shell_step"] = parts;
  } else {
    const double gas = best_part[gas_timestep] + best_part[gas_kick_drift_zones] +
                       best_part[gas_acceleration] + best_part[invariants_gas];
    const double dark =
        best_part[dark_timestep] + best_part[dark_kick_drift] + best_part[invariants_dark];
    const double interior = best_part[sort] + best_part[merge];
    const double sum = gas + dark + interior;
    nlohmann::ordered_json split;
    split["gas"] = gas / sum;
    split["dark"] = dark / sum;
    split["interior_mass"] = interior / sum;
    result["fraction_of_step"] = split;
    nlohmann::ordered_json parts;
    for (std::size_t p = 0; p < n_parts; ++p) parts[part_names[p]] = best_part[p] * per_step;
    result["parts_ns_per_step"] = parts;
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  const auto budget = onion::bench::parse_budget(
      argc, argv, 0.6, "bench_dark_step [seconds_per_repetition [repetitions]]");
  if (!budget) return 2;
  const auto [seconds, repetitions] = *budget;
  nlohmann::ordered_json dark;
  nlohmann::ordered_json cold;
  for (const std::size_t n : {10000UL, 100000UL, 1000000UL}) {
    dark[std::to_string(n)] = measure(make_state(n, 0), seconds, repetitions);
    cold[std::to_string(n)] = measure(make_tophat(n), seconds, repetitions);
  }
  nlohmann::ordered_json mixed;
  for (const std::size_t n : {10000UL, 100000UL})
    mixed["N_g=10000,N_d=" + std::to_string(n)] =
        measure(make_state(n, 10000), seconds, repetitions);
  nlohmann::ordered_json out = onion::bench::report_head(
      "dark_step",
      "pure dark step (dark_timestep, kick-drift with reflection, incremental sort, merged "
      "interior masses, invariants) per dark shell, on a relaxed halo with crossing; and "
      "the split of a mixed step between gas, dark shells and interior masses; one core, "
      "best of repetitions",
      "seconds_per_repetition", *budget);
  out["pure_dark"] = dark;
  out["cold_tophat"] = cold;
  out["mixed"] = mixed;
  std::cout << json_text(out) << '\n';
  return 0;
}
