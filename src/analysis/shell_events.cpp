#include "onion/analysis/shell_events.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "onion/core/constants.hpp"
#include "onion/core/multiversion.hpp"

namespace onion::analysis {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// A zone's stage, as a double so that the zone registry moves it with the sums.
constexpr double kInfall = 0.0, kShocked = 1.0, kCooled = 2.0;
}  // namespace

double mean_interior_density(const GasState& gas, std::size_t edge) {
  const double r = gas.r[edge];
  return gas.m[edge] / (4.0 * pi / 3.0 * r * r * r);
}

ShellEvents::ShellEvents(std::size_t zones)
    : t_shock_(zones, nan),
      t_cool_(zones, nan),
      t_frozen_(zones, nan),
      rho_mean_shock_(zones, nan),
      heat_q_(zones, 0.0),
      kin_max_(zones, 0.0),
      radiated_(zones, 0.0),
      stage_(zones, kInfall) {}

void ShellEvents::register_zone_arrays(ZoneRegistry& zones) {
  for_each_sum_array([&zones](const char*, std::vector<double>& a) { zones.add(a); });
}

void ShellEvents::sums_from_ids(std::span<const std::size_t> ids, std::span<const double> heat_q,
                                std::span<const double> kin_max, std::span<const double> radiated) {
  const std::size_t n = ids.size();
  heat_q_.resize(n);
  kin_max_.resize(n);
  radiated_.resize(n);
  stage_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t z = ids[i];
    heat_q_[i] = heat_q[z];
    kin_max_[i] = kin_max[z];
    radiated_[i] = radiated[z];
    stage_[i] = !std::isnan(t_cool_[z]) ? kCooled : !std::isnan(t_shock_[z]) ? kShocked : kInfall;
  }
}

namespace {

// The sums of every zone over the step: k_max where it falls in, e_q where q acts. Written as
// selects of what is added, on conditions evaluated in full (`&`, not `&&`), so that gcc
// vectorises it under -ftrapping-math, which forbids it to speculate a conditional sum or
// comparison; the same bits, as k_max >= 0 and e_q is never -0. A zone that has cooled is
// updated too, and nothing reads it again.
ONION_MULTIVERSION void add_step_sums(const double* __restrict v, const double* __restrict q,
                                      const double* __restrict viscous_work,
                                      double* __restrict kin_max, double* __restrict heat_q,
                                      std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const double v_mean = 0.5 * (v[i] + v[i + 1]);
    const double kin = 0.5 * v_mean * v_mean, heat = viscous_work[i];
    kin_max[i] = std::max(kin_max[i], (v_mean < 0.0) & (kin > 0.0) ? kin : 0.0);
    heat_q[i] += q[i] != 0.0 ? heat : 0.0;
  }
}

// Whether a zone still falling in meets the shock criterion after this step's sums: one
// vectorised pass, so that a step in which no zone shocks (most of them) and none radiates
// costs no pass with a branch per zone.
ONION_MULTIVERSION bool any_shock(const double* __restrict stage, const double* __restrict kin_max,
                                  const double* __restrict heat_q, std::size_t n) {
  std::uint64_t count = 0;
  for (std::size_t i = 0; i < n; ++i)
    count += (stage[i] == kInfall) & (kin_max[i] > 0.0) & (heat_q[i] >= kShockFraction * kin_max[i])
                 ? 1
                 : 0;
  return count > 0;
}

}  // namespace

void ShellEvents::update(const GasState& gas, std::span<const double> viscous_work,
                         const std::function<double(std::size_t)>& T,
                         std::span<const double> radiated, double t,
                         std::span<const std::size_t> ids) {
  const std::size_t n = gas.zones();
  add_step_sums(gas.v.data(), gas.q.data(), viscous_work.data(), kin_max_.data(), heat_q_.data(),
                n);
  if (radiated.empty() && !any_shock(stage_.data(), kin_max_.data(), heat_q_.data(), n)) return;
  for (std::size_t i = 0; i < n; ++i) zone_events(gas, i, T, radiated, t, ids);
}

void ShellEvents::update_zones(const GasState& gas, std::span<const std::size_t> zones,
                               std::span<const double> viscous_work,
                               const std::function<double(std::size_t)>& T,
                               std::span<const double> radiated, double t,
                               std::span<const std::size_t> ids) {
  for (const std::size_t i : zones) {
    const double v_mean = 0.5 * (gas.v[i] + gas.v[i + 1]);
    const double kin = 0.5 * v_mean * v_mean;
    if (v_mean < 0.0 && kin > kin_max_[i]) kin_max_[i] = kin;
    heat_q_[i] += viscous_work[i];  // booked only where q acted
    zone_events(gas, i, T, radiated, t, ids);
  }
}

void ShellEvents::zone_events(const GasState& gas, std::size_t i,
                              const std::function<double(std::size_t)>& T,
                              std::span<const double> radiated, double t,
                              std::span<const std::size_t> ids) {
  if (stage_[i] == kCooled) return;  // its events are all recorded
  if (stage_[i] == kInfall) {
    if (!(kin_max_[i] > 0.0 && heat_q_[i] >= kShockFraction * kin_max_[i])) return;
    t_shock_[ids[i]] = t;
    rho_mean_shock_[ids[i]] = mean_interior_density(gas, i + 1);
    stage_[i] = kShocked;
  }
  if (radiated.empty()) return;
  radiated_[i] += radiated[i];
  if (radiated_[i] > 0.0 && radiated_[i] >= kCooledFraction * heat_q_[i] &&
      T(i) < kCooledTemperature) {
    t_cool_[ids[i]] = t;
    stage_[i] = kCooled;
  }
}

void ShellEvents::freeze(std::size_t position, std::size_t zone, double t, double rho_mean) {
  t_frozen_[zone] = t;
  if (std::isnan(t_shock_[zone])) {
    t_shock_[zone] = t;
    rho_mean_shock_[zone] = rho_mean;
  }
  if (std::isnan(t_cool_[zone])) t_cool_[zone] = t;
  stage_[position] = kCooled;
}

double ShellEvents::dynamical_deadline(std::size_t zone) const {
  return t_shock_[zone] + std::sqrt(3.0 * pi / (16.0 * rho_mean_shock_[zone]));
}

namespace {
template <class Pred>
double mass_where(std::span<const double> dm0, std::size_t n, Pred&& pred) {
  double m = 0.0;
  for (std::size_t z = 0; z < n; ++z)
    if (pred(z)) m += dm0[z];
  return m;
}
}  // namespace

double ShellEvents::shocked_mass(std::span<const double> dm0) const {
  return mass_where(dm0, t_shock_.size(), [&](std::size_t z) { return !std::isnan(t_shock_[z]); });
}

// A frozen zone counts as cooled: §2.4 freezes gas whose cooling time is far below its
// dynamical time, which is gas that has cooled (and freeze records its shock if need be).
double ShellEvents::cooled_mass(std::span<const double> dm0) const {
  return mass_where(dm0, t_cool_.size(), [&](std::size_t z) { return !std::isnan(t_cool_[z]); });
}

double ShellEvents::frozen_mass(std::span<const double> dm0) const {
  return mass_where(dm0, t_frozen_.size(),
                    [&](std::size_t z) { return !std::isnan(t_frozen_[z]); });
}

double ShellEvents::cooled_mass_within_dynamical_time(std::span<const double> dm0) const {
  return mass_where(dm0, t_cool_.size(), [&](std::size_t z) {
    return !std::isnan(t_cool_[z]) && !std::isnan(t_shock_[z]) &&
           t_cool_[z] <= dynamical_deadline(z);
  });
}

}  // namespace onion::analysis
