#include "onion/hydro/gas_scheme.hpp"

#include <algorithm>
#include <cstddef>

#include "onion/core/constants.hpp"
#include "onion/core/multiversion.hpp"
#include "zone_change.hpp"

namespace onion::hydro {

void edge_masses(std::span<const double> dm, std::span<double> dm_edge) {
  const std::size_t n = dm.size();
  if (n == 0) return;  // no gas
  dm_edge[0] = 0.5 * dm[0];
  for (std::size_t i = 1; i < n; ++i) dm_edge[i] = 0.5 * (dm[i - 1] + dm[i]);
  dm_edge[n] = 0.5 * dm[n - 1];
}

void equation_of_state(double gamma, std::span<const double> rho, std::span<const double> u,
                       std::span<double> p) {
  for (std::size_t i = 0; i < rho.size(); ++i) p[i] = (gamma - 1.0) * rho[i] * u[i];
}

// The loops of a step take their arrays as __restrict pointers (the vectors of a GasState never
// overlap): without that promise gcc either tests every pair of arrays for overlap before each
// loop or, with as many arrays as update_zones has, does not vectorise at all. They are
// compiled for SSE2 and AVX2 (core/multiversion.hpp).
namespace {

// Edges [begin, end) of the n + 1 edges of n zones.
ONION_MULTIVERSION
void edge_acceleration_loop(const double* __restrict r, const double* __restrict m,
                            const double* __restrict dm_edge, const double* __restrict p,
                            const double* __restrict q, double* __restrict accel, std::size_t n,
                            double gravity, double p_ext, std::size_t begin, std::size_t end) {
  if (begin == 0 && end > 0) accel[begin++] = 0.0;  // the rigid inner wall
  const std::size_t interior_end = std::min(end, n);
  for (std::size_t i = begin; i < interior_end; ++i) {
    const double r2 = r[i] * r[i];
    const double dP = (p[i] + q[i]) - (p[i - 1] + q[i - 1]);
    accel[i] = -4.0 * pi * r2 * dP / dm_edge[i] - gravity * m[i] / r2;  // eq (9)
  }
  if (end <= n) return;
  const double r2 = r[n] * r[n];
  const double dP = p_ext - (p[n - 1] + q[n - 1]);
  accel[n] = -4.0 * pi * r2 * dP / dm_edge[n] - gravity * m[n] / r2;
}

ONION_MULTIVERSION
void kick_loop(double* __restrict v, const double* __restrict a, std::size_t begin, std::size_t end,
               double dt_n, double t_relax) {
  begin = std::max<std::size_t>(begin, 1);  // the wall, edge 0, stays at rest
  if (t_relax > 0.0) {
    // -v/t_relax taken time-centred, (v^{n+1/2} + v^{n-1/2})/2, so the damping is stable for
    // any dt.
    const double h = 0.5 * dt_n / t_relax;
    for (std::size_t i = begin; i < end; ++i) v[i] = (v[i] * (1.0 - h) + a[i] * dt_n) / (1.0 + h);
  } else {
    for (std::size_t i = begin; i < end; ++i) v[i] += a[i] * dt_n;  // eq (9)
  }
}

ONION_MULTIVERSION
void drift_loop(double* __restrict r, const double* __restrict v, std::size_t begin,
                std::size_t end, double dt_next) {
  for (std::size_t i = begin; i < end; ++i) r[i] += v[i] * dt_next;  // eq (10)
}

ONION_MULTIVERSION
void update_zones_loop(const double* __restrict r, const double* __restrict v,
                       const double* __restrict dm, double* __restrict rho, double* __restrict u,
                       double* __restrict p, double* __restrict q, std::size_t n, double gm1,
                       double c_q) {
  for (std::size_t i = 0; i < n; ++i) {
    const ZoneChange z = zone_change(r, v, dm, rho, i, c_q);
    // eq (14) with P = p^n + q^{n+1}: the viscous pressure is the one centred on this step
    // (computed from v^{n+1/2}), so that a zone entering a shock is heated on the step it is
    // compressed; the thermal pressure is p^n, as printed (first order in time).
    u[i] -= (p[i] + z.q) * (z.vol_new - z.vol_old);
    rho[i] = 1.0 / z.vol_new;
    q[i] = z.q;
    p[i] = gm1 * rho[i] * u[i];  // eq (4)
  }
}

// The same without the energy: the work of eq (14), negated as written so that u + w is the
// fused loop's u - (p + q) dV to the bit.
ONION_MULTIVERSION
void zone_work_loop(const double* __restrict r, const double* __restrict v,
                    const double* __restrict dm, double* __restrict rho, const double* __restrict p,
                    double* __restrict q, double* __restrict rho_old, double* __restrict work,
                    double* __restrict viscous_work, std::size_t n, double c_q) {
  for (std::size_t i = 0; i < n; ++i) {
    const ZoneChange z = zone_change(r, v, dm, rho, i, c_q);
    work[i] = -((p[i] + z.q) * (z.vol_new - z.vol_old));
    rho_old[i] = rho[i];
    rho[i] = 1.0 / z.vol_new;
    q[i] = z.q;
    // From rho^{n+1} as stored, as the shell events read the zone (1/rho^n is vol_old).
    viscous_work[i] = -(z.q * (1.0 / rho[i] - z.vol_old));
  }
}

// The cosmological constant's lambda r on the edges [begin, end) but the wall.
void add_lambda(const double* r, double* accel, double lambda, std::size_t begin, std::size_t end) {
  for (std::size_t i = std::max<std::size_t>(begin, 1); i < end; ++i) accel[i] += lambda * r[i];
}

}  // namespace

// `accel` must not overlap the arrays read (the loop's __restrict): every caller passes gas.accel.
void edge_acceleration(const GasState& gas, const SchemeParams& params, std::span<double> accel,
                       Range edges) {
  if (gas.edges() == 0) return;  // no gas
  const Range e = edges.clamped(gas.edges());
  edge_acceleration_loop(gas.r.data(), gas.m.data(), gas.dm_edge.data(), gas.p.data(), gas.q.data(),
                         accel.data(), gas.zones(), params.gravity ? 1.0 : 0.0, params.p_ext,
                         e.begin, e.end);
  if (params.lambda != 0.0) add_lambda(gas.r.data(), accel.data(), params.lambda, e.begin, e.end);
}

void kick(GasState& gas, double dt_n, double t_relax, Range edges) {
  const Range e = edges.clamped(gas.edges());
  kick_loop(gas.v.data(), gas.accel.data(), e.begin, e.end, dt_n, t_relax);
}

void drift(GasState& gas, double dt_next, Range edges) {
  const Range e = edges.clamped(gas.edges());
  drift_loop(gas.r.data(), gas.v.data(), e.begin, e.end, dt_next);
}

void undo_kick_drift(GasState& gas, double dt_n, double dt_next, double t_relax) {
  const double h = t_relax > 0.0 ? 0.5 * dt_n / t_relax : 0.0;
  for (std::size_t i = 0; i < gas.edges(); ++i) {
    gas.r[i] -= gas.v[i] * dt_next;
    if (i == 0) continue;
    if (h == 0.0)
      gas.v[i] -= gas.accel[i] * dt_n;
    else if (h != 1.0)  // at h = 1 the damped kick kept nothing of v^{n-1/2}
      gas.v[i] = (gas.v[i] * (1.0 + h) - gas.accel[i] * dt_n) / (1.0 - h);
  }
}

namespace {

// The predictor's zone loop: eqs (11) and (15) at r^{n+1/2} and p^{n+1/2} from u^n and the work
// of eq (14) over the half step, leaving rho (rho^n, also kept in rho_old) and u as they are.
ONION_MULTIVERSION
void predict_zones_loop(const double* __restrict r_half, const double* __restrict v,
                        const double* __restrict dm, const double* __restrict rho,
                        const double* __restrict p, const double* __restrict u,
                        double* __restrict q, double* __restrict p_half, double* __restrict rho_old,
                        std::size_t n, double gm1, double c_q) {
  for (std::size_t i = 0; i < n; ++i) {
    const ZoneChange z = zone_change(r_half, v, dm, rho, i, c_q);
    const double w = -((p[i] + z.q) * (z.vol_new - z.vol_old));
    rho_old[i] = rho[i];
    q[i] = z.q;
    p_half[i] = gm1 * (1.0 / z.vol_new) * (u[i] + w);  // eq (4)
  }
}

// The corrector's edge loop: v^{n+1} = v^n + a^{n+1/2} dt (damped as kick_loop damps it),
// vbar and r^{n+1} = r^n + vbar dt. The wall, edge 0, stays at rest.
ONION_MULTIVERSION
void kick_average_drift_loop(const double* __restrict a, const double* __restrict r0,
                             double* __restrict v, double* __restrict v_bar, double* __restrict r,
                             std::size_t edges, double dt, double t_relax) {
  v_bar[0] = v[0];
  r[0] = r0[0];
  const double h = t_relax > 0.0 ? 0.5 * dt / t_relax : 0.0;
  for (std::size_t i = 1; i < edges; ++i) {
    const double v0 = v[i];
    const double v1 = t_relax > 0.0 ? (v0 * (1.0 - h) + a[i] * dt) / (1.0 + h) : v0 + a[i] * dt;
    v[i] = v1;
    v_bar[i] = 0.5 * (v0 + v1);
    r[i] = r0[i] + v_bar[i] * dt;
  }
}

// The corrector's zone loop: the work of zone i from P^{n+1/2} on its edges' areas at t^{n+1/2}
// (as edge_acceleration_loop has them) times the edges' displacements, and rho^{n+1} (eq 11).
ONION_MULTIVERSION
void correct_zones_loop(const double* __restrict r_half, const double* __restrict r,
                        const double* __restrict v_bar, const double* __restrict dm,
                        const double* __restrict p_half, const double* __restrict q_half,
                        double* __restrict work, double* __restrict viscous_work,
                        double* __restrict rho, std::size_t n, double dt) {
  constexpr double four_thirds_pi = 4.0 * pi / 3.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double area_in = 4.0 * pi * (r_half[i] * r_half[i]);
    const double area_out = 4.0 * pi * (r_half[i + 1] * r_half[i + 1]);
    const double dv = (area_out * v_bar[i + 1] - area_in * v_bar[i]) * dt / dm[i];
    work[i] = -((p_half[i] + q_half[i]) * dv);
    viscous_work[i] = -(q_half[i] * dv);
    rho[i] = dm[i] / (four_thirds_pi * (r[i + 1] * r[i + 1] * r[i + 1] - r[i] * r[i] * r[i]));
  }
}

}  // namespace

void compatible_predict(GasState& gas, const SchemeParams& params, double dt, ZoneWork& work,
                        CompatibleScratch& s) {
  const std::size_t n = gas.zones();
  if (n == 0) return;
  s.r0.assign(gas.r.begin(), gas.r.end());
  s.v0.assign(gas.v.begin(), gas.v.end());
  drift(gas, 0.5 * dt);
  work.rho_old.resize(n);
  work.work.resize(n);
  work.viscous_work.resize(n);
  s.p_half.resize(n);
  predict_zones_loop(gas.r.data(), gas.v.data(), gas.dm.data(), gas.rho.data(), gas.p.data(),
                     gas.u.data(), gas.q.data(), s.p_half.data(), work.rho_old.data(), n,
                     params.gamma - 1.0, params.c_q);
}

void compatible_correct(GasState& gas, const SchemeParams& params, double dt, ZoneWork& work,
                        CompatibleScratch& s) {
  const std::size_t n = gas.zones();
  if (n == 0) return;
  edge_acceleration_loop(gas.r.data(), gas.m.data(), gas.dm_edge.data(), s.p_half.data(),
                         gas.q.data(), gas.accel.data(), n, params.gravity ? 1.0 : 0.0,
                         params.p_ext, 0, gas.edges());  // eq (9) at t^{n+1/2}
  if (params.lambda != 0.0)
    add_lambda(gas.r.data(), gas.accel.data(), params.lambda, 0, gas.edges());
  s.r_half.assign(gas.r.begin(), gas.r.end());
  s.v_bar.resize(gas.edges());
  kick_average_drift_loop(gas.accel.data(), s.r0.data(), gas.v.data(), s.v_bar.data(), gas.r.data(),
                          gas.edges(), dt, params.t_relax);
  correct_zones_loop(s.r_half.data(), gas.r.data(), s.v_bar.data(), gas.dm.data(), s.p_half.data(),
                     gas.q.data(), work.work.data(), work.viscous_work.data(), gas.rho.data(), n,
                     dt);
}

void undo_compatible_step(GasState& gas, const CompatibleScratch& s) {
  std::copy(s.r0.begin(), s.r0.end(), gas.r.begin());
  std::copy(s.v0.begin(), s.v0.end(), gas.v.begin());
}

void update_zones(GasState& gas, const SchemeParams& params) {
  update_zones_loop(gas.r.data(), gas.v.data(), gas.dm.data(), gas.rho.data(), gas.u.data(),
                    gas.p.data(), gas.q.data(), gas.zones(), params.gamma - 1.0, params.c_q);
}

void update_zones_work(GasState& gas, const SchemeParams& params, ZoneWork& work, Range zones) {
  work.rho_old.resize(gas.zones());
  work.work.resize(gas.zones());
  work.viscous_work.resize(gas.zones());
  const Range z = zones.clamped(gas.zones());
  const std::size_t b = z.begin;
  zone_work_loop(gas.r.data() + b, gas.v.data() + b, gas.dm.data() + b, gas.rho.data() + b,
                 gas.p.data() + b, gas.q.data() + b, work.rho_old.data() + b, work.work.data() + b,
                 work.viscous_work.data() + b, z.end - b, params.c_q);
}

}  // namespace onion::hydro
