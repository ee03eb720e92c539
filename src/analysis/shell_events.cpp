#include "onion/analysis/shell_events.hpp"

#include <cmath>
#include <limits>

#include "onion/core/constants.hpp"

namespace onion::analysis {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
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
      radiated_(zones, 0.0) {}

void ShellEvents::update(const GasState& gas, std::span<const double> rho_old,
                         const std::function<double(std::size_t)>& T,
                         std::span<const double> radiated, double t,
                         std::span<const std::size_t> ids) {
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    const std::size_t z = ids[i];
    if (!std::isnan(t_cool_[z])) continue;  // its events are all recorded
    const double v = 0.5 * (gas.v[i] + gas.v[i + 1]);
    if (v < 0.0) kin_max_[z] = std::max(kin_max_[z], 0.5 * v * v);
    // Outside compressions q is 0 and adds nothing: the two divisions are most of the loop.
    if (gas.q[i] != 0.0) heat_q_[z] -= gas.q[i] * (1.0 / gas.rho[i] - 1.0 / rho_old[i]);
    if (std::isnan(t_shock_[z]) && kin_max_[z] > 0.0 && heat_q_[z] >= kShockFraction * kin_max_[z]) {
      t_shock_[z] = t;
      rho_mean_shock_[z] = mean_interior_density(gas, i + 1);
    }
    if (std::isnan(t_shock_[z])) continue;
    if (!radiated.empty()) radiated_[z] += radiated[i];
    if (radiated_[z] > 0.0 && radiated_[z] >= kCooledFraction * heat_q_[z] && T(i) < kCooledTemperature)
      t_cool_[z] = t;
  }
}

void ShellEvents::freeze(std::size_t zone, double t, double rho_mean) {
  t_frozen_[zone] = t;
  if (std::isnan(t_shock_[zone])) {
    t_shock_[zone] = t;
    rho_mean_shock_[zone] = rho_mean;
  }
  if (std::isnan(t_cool_[zone])) t_cool_[zone] = t;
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
  return mass_where(dm0, t_frozen_.size(), [&](std::size_t z) { return !std::isnan(t_frozen_[z]); });
}

double ShellEvents::cooled_mass_within_dynamical_time(std::span<const double> dm0) const {
  return mass_where(dm0, t_cool_.size(), [&](std::size_t z) {
    return !std::isnan(t_cool_[z]) && !std::isnan(t_shock_[z]) && t_cool_[z] <= dynamical_deadline(z);
  });
}

}  // namespace onion::analysis
