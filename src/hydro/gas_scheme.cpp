#include "onion/hydro/gas_scheme.hpp"

#include <cstddef>

#include "onion/core/constants.hpp"

namespace onion::hydro {

void edge_masses(std::span<const double> dm, std::span<double> dm_edge) {
  const std::size_t n = dm.size();
  dm_edge[0] = 0.5 * dm[0];
  for (std::size_t i = 1; i < n; ++i) dm_edge[i] = 0.5 * (dm[i - 1] + dm[i]);
  dm_edge[n] = 0.5 * dm[n - 1];
}

void equation_of_state(double gamma, std::span<const double> rho, std::span<const double> u,
                       std::span<double> p) {
  for (std::size_t i = 0; i < rho.size(); ++i) p[i] = (gamma - 1.0) * rho[i] * u[i];
}

void edge_acceleration(const GasState& gas, const SchemeParams& params, std::span<double> accel) {
  const std::size_t n = gas.zones();
  const double* r = gas.r.data();
  const double* m = gas.m.data();
  const double* dm_edge = gas.dm_edge.data();
  const double* p = gas.p.data();
  const double* q = gas.q.data();
  const double gravity = params.gravity ? 1.0 : 0.0;
  accel[0] = 0.0;  // the rigid inner wall
  for (std::size_t i = 1; i < n; ++i) {
    const double r2 = r[i] * r[i];
    const double dP = (p[i] + q[i]) - (p[i - 1] + q[i - 1]);
    accel[i] = -4.0 * pi * r2 * dP / dm_edge[i] - gravity * m[i] / r2;  // eq (9)
  }
  const double r2 = r[n] * r[n];
  const double dP = params.p_ext - (p[n - 1] + q[n - 1]);
  accel[n] = -4.0 * pi * r2 * dP / dm_edge[n] - gravity * m[n] / r2;
}

void kick(GasState& gas, double dt_n, double t_relax) {
  double* v = gas.v.data();
  const double* a = gas.accel.data();
  const std::size_t edges = gas.edges();
  if (t_relax > 0.0) {
    // -v/t_relax taken time-centred, (v^{n+1/2} + v^{n-1/2})/2, so the damping is stable for
    // any dt.
    const double h = 0.5 * dt_n / t_relax;
    for (std::size_t i = 1; i < edges; ++i) v[i] = (v[i] * (1.0 - h) + a[i] * dt_n) / (1.0 + h);
  } else {
    for (std::size_t i = 1; i < edges; ++i) v[i] += a[i] * dt_n;  // eq (9)
  }
}

void drift(GasState& gas, double dt_next) {
  double* r = gas.r.data();
  const double* v = gas.v.data();
  for (std::size_t i = 0; i < gas.edges(); ++i) r[i] += v[i] * dt_next;  // eq (10)
}

void update_zones(GasState& gas, const SchemeParams& params) {
  const std::size_t n = gas.zones();
  const double* r = gas.r.data();
  const double* v = gas.v.data();
  const double* dm = gas.dm.data();
  double* rho = gas.rho.data();
  double* u = gas.u.data();
  double* p = gas.p.data();
  double* q = gas.q.data();
  const double gm1 = params.gamma - 1.0;
  const double c_q = params.c_q;
  constexpr double four_thirds_pi = 4.0 * pi / 3.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double volume = four_thirds_pi * (r[i + 1] * r[i + 1] * r[i + 1] - r[i] * r[i] * r[i]);
    const double vol_old = 1.0 / rho[i];   // specific volumes, 1/rho
    const double vol_new = volume / dm[i];  // eq (11)
    const double dv = v[i + 1] - v[i];
    // eq (15): 2 / (1/rho^{n+1} + 1/rho^n) is the harmonic mean density over the step.
    // Departure from the paper: eq (15) switches q on whenever v_{i+1} < v_i, but in spherical
    // geometry a zone with v_{i+1} < v_i can still expand (r^2 v grows outwards), and there q
    // would do negative work in eq (14) and drive u below zero (seen in the outer shells of
    // the 15% polytrope mode). q is therefore also required to act on a shrinking zone only.
    const bool compressing = dv < 0.0 && vol_new < vol_old;
    const double q_new = compressing ? c_q * 2.0 / (vol_new + vol_old) * dv * dv : 0.0;
    // eq (14) with P = p^n + q^{n+1}: the viscous pressure is the one centred on this step
    // (computed from v^{n+1/2}), so that a zone entering a shock is heated on the step it is
    // compressed; the thermal pressure is p^n, as printed (first order in time).
    u[i] -= (p[i] + q_new) * (vol_new - vol_old);
    rho[i] = 1.0 / vol_new;
    q[i] = q_new;
    p[i] = gm1 * rho[i] * u[i];  // eq (4)
  }
}

}  // namespace onion::hydro
