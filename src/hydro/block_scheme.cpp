#include "onion/hydro/block_scheme.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "onion/core/constants.hpp"
#include "zone_change.hpp"

namespace onion::hydro {

void BlockGas::begin(const GasState& gas) {
  const std::size_t edges = gas.edges(), zones = gas.zones();
  edge_start_.assign(edges, 0);
  edge_ticks_.assign(edges, 0);
  zone_start_.assign(zones, 0);
  zone_ticks_.assign(zones, 0);
  r_end_.assign(gas.r.begin(), gas.r.end());
  v_end_.assign(gas.v.begin(), gas.v.end());
  a_end_.assign(gas.accel.begin(), gas.accel.end());
  work_.assign(zones, 0.0);
  pressure_.assign(zones, Pressure{0.0, 0.0});
  viscous_work_.assign(zones, 0.0);
}

void BlockGas::start_zone(GasState& gas, const SchemeParams& params, const BlockClock& clock,
                          std::size_t z, Tick at, Tick level_ticks) {
  zone_start_[z] = at;
  zone_ticks_[z] = to_next_multiple(at, level_ticks);
  pressure_[z] = predicted_pressure(gas, params, clock, z, 2 * at + zone_ticks_[z]);
  gas.q[z] = pressure_[z].q;
}

void BlockGas::deepen(int levels) {
  for (std::vector<Tick>* ticks : {&edge_start_, &edge_ticks_, &zone_start_, &zone_ticks_})
    for (Tick& t : *ticks) t <<= levels;
}

void BlockGas::start_edge(std::size_t e, Tick at, Tick level_ticks) {
  edge_start_[e] = at;
  edge_ticks_[e] = to_next_multiple(at, level_ticks);
}

BlockGas::Pressure BlockGas::predicted_pressure(const GasState& gas, const SchemeParams& params,
                                                const BlockClock& clock, std::size_t z,
                                                Tick half_ticks) const {
  // compatible_predict's zone loop on the edges predicted with their last acceleration, where
  // the global step drifts by v^n and takes q from it (docs/block-timesteps.md: which lag
  // matters on long steps, and what was measured).
  double r[2], v[2];
  for (std::size_t k = 0; k < 2; ++k) {
    const std::size_t e = z + k;
    const double tau = clock.half_duration(half_ticks - 2 * edge_start_[e]);
    r[k] = gas.r[e] + (gas.v[e] + 0.5 * gas.accel[e] * tau) * tau;  // eq (10)
    v[k] = gas.v[e] + gas.accel[e] * tau;
  }
  const ZoneChange c = zone_change(r, v, &gas.dm[z], &gas.rho[z], 0, params.c_q);
  const double w = -((gas.p[z] + c.q) * (c.vol_new - c.vol_old));              // eq (14)
  const double p = (params.gamma - 1.0) * (1.0 / c.vol_new) * (gas.u[z] + w);  // eq (4)
  return {p + c.q, c.q};
}

void BlockGas::step_edge(GasState& gas, const SchemeParams& params, const BlockClock& clock,
                         std::size_t e, const CrossedMass* crossed) {
  const Tick ticks = edge_ticks_[e];
  const std::size_t zones = gas.zones();
  const Pressure inner = pressure_[e - 1];
  const Pressure outer = e < zones ? pressure_[e] : Pressure{params.p_ext, 0.0};
  const double dt = clock.duration(ticks);
  const double r0 = gas.r[e], v0 = gas.v[e];
  const double r_half = r0 + v0 * (0.5 * dt);
  const double r2 = r_half * r_half;
  const double pressure = -4.0 * pi * r2 * (outer.total - inner.total) / gas.dm_edge[e];  // eq (9)
  const double m_fixed = params.gravity ? gas.m[e] : 0.0;
  const bool crossing = crossed != nullptr && params.gravity;
  const CrossedMass::OverPath path = crossing ? crossed->over_path(r0, r0 + v0 * dt)
                                              : CrossedMass::OverPath{r0, m_fixed, 0.0, 0.0};
  auto mass = [&](double r1) { return path.at(r1); };
  const double h = params.t_relax > 0.0 ? 0.5 * dt / params.t_relax : 0.0;
  auto kick = [&](double a) {
    return params.t_relax > 0.0 ? (v0 * (1.0 - h) + a * dt) / (1.0 + h) : v0 + a * dt;
  };
  // Gravity as the difference quotient of the potential -m/r between the step's ends,
  // -m / (r^n r^{n+1}), so that the kinetic energy it gives is the potential energy lost to
  // round-off (gravity/shells.cpp's potential_energy; crossing dark shells too, through the
  // mass over the step, core/crossed_mass.hpp): a fixed point in r^{n+1}, a contraction by
  // about (dt / t_dyn)^2 per pass, from the midpoint's -m / r^2. The global compatible step
  // keeps the midpoint's, second order.
  // The cosmological constant's potential -lambda r^2 / 2 the same way: lambda (r^n + r^{n+1}) / 2.
  const double lambda = params.lambda;
  double a = pressure - mass(r0 + v0 * dt) / r2;
  if (lambda != 0.0) a += lambda * r_half;
  double v1 = kick(a);
  const bool pulled = crossing || m_fixed != 0.0 || lambda != 0.0;
  for (int pass = 0; pulled && pass < 8; ++pass) {
    const double r1 = r0 + 0.5 * (v0 + v1) * dt;
    double next = pressure - mass(r1) / (r0 * r1);
    if (lambda != 0.0) next += lambda * (0.5 * (r0 + r1));
    const bool converged =
        std::abs(next - a) <= 4.0 * std::numeric_limits<double>::epsilon() * std::abs(next);
    a = next;
    v1 = kick(a);
    if (converged) break;
  }
  const double v_bar = 0.5 * (v0 + v1);
  a_end_[e] = a;
  v_end_[e] = v1;
  r_end_[e] = r0 + v_bar * dt;
  // The work of each zone's pressure over this edge's displacement, as compatible_correct
  // books it: the edge is the inner zone's outer edge and the outer zone's inner one.
  const double dv = 4.0 * pi * r2 * v_bar * dt;
  work_[e - 1] -= inner.total * (dv / gas.dm[e - 1]);
  viscous_work_[e - 1] -= inner.q * (dv / gas.dm[e - 1]);
  if (e < zones) {
    work_[e] += outer.total * (dv / gas.dm[e]);
    viscous_work_[e] += outer.q * (dv / gas.dm[e]);
  }
}

void BlockGas::commit_edge(GasState& gas, std::size_t e) {
  gas.r[e] = r_end_[e];
  gas.v[e] = v_end_[e];
  gas.accel[e] = a_end_[e];
  edge_start_[e] += edge_ticks_[e];
  edge_ticks_[e] = 0;
}

void BlockGas::finish_zone(GasState& gas, std::size_t z, ZoneWork& work) {
  constexpr double four_thirds_pi = 4.0 * pi / 3.0;
  const double r0 = gas.r[z], r1 = gas.r[z + 1];
  work.rho_old[z] = gas.rho[z];
  gas.rho[z] = gas.dm[z] / (four_thirds_pi * (r1 * r1 * r1 - r0 * r0 * r0));  // eq (11)
  work.work[z] = work_[z];
  work.viscous_work[z] = viscous_work_[z];
  work_[z] = 0.0;
  viscous_work_[z] = 0.0;
}

}  // namespace onion::hydro
