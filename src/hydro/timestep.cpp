#include "onion/hydro/timestep.hpp"

#include <cmath>

#include "onion/core/constants.hpp"

namespace onion::hydro {

namespace {
// The loops below keep the smallest squared candidate and take one sqrt at the end.
Timestep from_squared(double dt2, double c, Limiter limiter, std::size_t index) {
  return {c * std::sqrt(dt2), limiter, index};
}
constexpr double inf = std::numeric_limits<double>::infinity();
}  // namespace

Timestep dynamical_timestep(const GasState& gas, double c_dyn) {
  double best = inf;
  std::size_t at = 0;
  for (std::size_t i = 0; i < gas.edges(); ++i) {
    if (!(gas.m[i] > 0.0)) continue;  // an edge with nothing inside feels no gravity
    const double r = gas.r[i];
    const double t2 = pi * pi * r * r * r / (4.0 * gas.m[i]);  // eq (19), squared
    if (t2 < best) {
      best = t2;
      at = i;
    }
  }
  return from_squared(best, c_dyn, Limiter::dynamical, at);
}

Timestep courant_timestep(const GasState& gas, double c_courant, double gamma) {
  double best = inf;
  std::size_t at = 0;
  const double g = gamma * (gamma - 1.0);
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    const double dr = gas.r[i + 1] - gas.r[i];
    const double t2 = dr * dr / (g * gas.u[i]);  // eq (20), squared; cold gas gives infinity
    if (t2 < best) {
      best = t2;
      at = i;
    }
  }
  return from_squared(best, c_courant, Limiter::courant, at);
}

Timestep velocity_timestep(const GasState& gas, double c_vel) {
  double best = inf;
  std::size_t at = 0;
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    const double dr = gas.r[i + 1] - gas.r[i];
    const double dv = gas.v[i + 1] - gas.v[i];
    const double t2 = dr * dr / (dv * dv);  // eq (22), squared
    if (t2 < best) {
      best = t2;
      at = i;
    }
  }
  return from_squared(best, c_vel, Limiter::velocity, at);
}

Timestep cooling_timestep(const GasState& gas, std::span<const double> net_heating, double c_cool) {
  Timestep best{inf, Limiter::cooling, 0};
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    const double t = c_cool * std::abs(gas.u[i] * gas.rho[i] / net_heating[i]);  // eq (21)
    if (t < best.dt) best = {t, Limiter::cooling, i};
  }
  return best;
}

Timestep gas_timestep(const GasState& gas, const TimestepParams& params) {
  Timestep dt{params.dt_max, Limiter::maximum, 0};
  if (params.gravity) dt = min(dt, dynamical_timestep(gas, params.c_dyn));
  dt = min(dt, courant_timestep(gas, params.c_courant, params.gamma));
  dt = min(dt, velocity_timestep(gas, params.c_vel));
  return dt;
}

}  // namespace onion::hydro
