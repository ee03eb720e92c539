#include "onion/hydro/timestep.hpp"

#include <cmath>
#include <cstring>

#include "onion/core/constants.hpp"
#include "onion/core/multiversion.hpp"

// The vector helpers below return GCC vectors by value, which GCC warns about (-Wpsabi)
// because a 32-byte vector is returned differently with and without AVX. They are always
// inlined, so no such call exists.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace onion::hydro {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The criteria of eqs (19), (20) and (22), squared so that the loop needs no sqrt: the
// smallest squared value is found and one sqrt taken at the end. Each is written once, for a
// double and for a vector of doubles. always_inline (here and below): a helper that takes or
// returns a vector must never be called out of line, since the AVX2 variant of the scan and a
// baseline copy of the helper would pass 32-byte vectors differently (-Wpsabi, above).

// eq (19); meaningful only where m > 0.
template <class T>
[[gnu::always_inline]] inline T dynamical_t2(const T& r, const T& m) {
  return pi * pi * r * r * r / (4.0 * m);
}
// eq (20), g = gamma (gamma - 1); cold gas gives infinity.
template <class T>
[[gnu::always_inline]] inline T courant_t2(const T& dr, const T& u, double g) {
  return dr * dr / (g * u);
}
// eq (22).
template <class T>
[[gnu::always_inline]] inline T velocity_t2(const T& dr, const T& dv) {
  return dr * dr / (dv * dv);
}
// acceleration_timestep: da = a_{k+1} - a_k; only a closing zone (da < 0) can be crushed, any
// other offers infinity (dr / -da is negative or NaN there).
template <class T>
[[gnu::always_inline]] inline T acceleration_t2(const T& dr, const T& da) {
  return da < 0.0 ? dr / -da : T{} + inf;
}

// The smallest squared candidate and the first index that attains it: a scan that replaces
// the best only when `t2 < best`, so that NaN never wins and of equal values the first stays.
struct Squared {
  double t2 = inf;
  std::size_t at = 0;
};
void keep(Squared& best, double t2, std::size_t i) {
  if (t2 < best.t2) best = {t2, i};
}

struct SquaredCriteria {
  Squared dynamical;     // over edges 1..zones: the wall at edge 0 is no shell that moves
  Squared courant;       // over zones
  Squared velocity;      // over zones
  Squared acceleration;  // over zones
};

// The same scan in W interleaved lanes, lane l seeing the elements l, l + W, ...: gcc does not
// vectorise a minimum-with-index reduction by itself (not without -ffast-math), and one element
// at a time the scan waits on its divisions. The lanes are GCC vectors of W doubles: W = 2
// fills an SSE2 register, W = 4 an AVX2 one (4-wide vectors on SSE2 spill and fall apart into
// scalar instructions, which is why this is not a target_clones function).
template <std::size_t W>
struct Lanes {
  typedef double vec __attribute__((vector_size(W * sizeof(double))));
  vec t2;
  vec at;  // indices as doubles (exact below 2^53), so that one mask selects both
};

template <class V>
[[gnu::always_inline]] inline V load(const double* p) {
  V x;
  std::memcpy(&x, p, sizeof x);  // an unaligned load
  return x;
}

template <std::size_t W>
[[gnu::always_inline]] inline void keep(Lanes<W>& best, const typename Lanes<W>::vec& t2,
                                        const typename Lanes<W>::vec& at) {
  const auto less = t2 < best.t2;
  best.t2 = less ? t2 : best.t2;
  best.at = less ? at : best.at;
}

// What one scan over all the lanes' elements, in index order, would have kept: the smallest
// value and, of equal values, the smallest index.
template <std::size_t W>
[[gnu::always_inline]] inline Squared merge(const Lanes<W>& lanes) {
  Squared best;
  for (std::size_t l = 0; l < W; ++l) {
    const double t2 = lanes.t2[l];
    const auto at = static_cast<std::size_t>(lanes.at[l]);
    if (t2 < best.t2 || (t2 == best.t2 && at < best.at)) best = {t2, at};
  }
  return best;
}

// All four criteria in one pass over r, v, m, u and a.
template <std::size_t W>
[[gnu::always_inline]] inline SquaredCriteria scan(
    const double* __restrict r, const double* __restrict v, const double* __restrict m,
    const double* __restrict u, const double* __restrict a, std::size_t zones, double g) {
  using vec = typename Lanes<W>::vec;
  const vec none = vec{} + inf;
  Lanes<W> dyn{none, vec{}}, cou{none, vec{}}, vel{none, vec{}}, acc{none, vec{}};
  vec at;
  for (std::size_t l = 0; l < W; ++l) at[l] = static_cast<double>(l);
  std::size_t i = 0;
  for (; i + W <= zones; i += W, at += static_cast<double>(W)) {
    const vec r0 = load<vec>(r + i);
    const vec dr = load<vec>(r + i + 1) - r0;
    const vec mi = load<vec>(m + i);
    // An edge with nothing inside feels no gravity, and the wall (edge 0) never moves: such a
    // lane offers infinity, which never replaces a best value (the scalar scan skips it).
    keep(dyn, (mi > 0.0) & (at > 0.0) ? dynamical_t2(r0, mi) : none, at);
    keep(cou, courant_t2(dr, load<vec>(u + i), g), at);
    keep(vel, velocity_t2(dr, load<vec>(v + i + 1) - load<vec>(v + i)), at);
    keep(acc, acceleration_t2(dr, load<vec>(a + i + 1) - load<vec>(a + i)), at);
  }
  // The remaining elements have larger indices than any the lanes saw, so they continue the
  // merged scan.
  SquaredCriteria best{merge(dyn), merge(cou), merge(vel), merge(acc)};
  for (; i < zones; ++i) {
    const double dr = r[i + 1] - r[i];
    if (i > 0 && m[i] > 0.0) keep(best.dynamical, dynamical_t2(r[i], m[i]), i);
    keep(best.courant, courant_t2(dr, u[i], g), i);
    keep(best.velocity, velocity_t2(dr, v[i + 1] - v[i]), i);
    keep(best.acceleration, acceleration_t2(dr, a[i + 1] - a[i]), i);
  }
  if (m[zones] > 0.0) keep(best.dynamical, dynamical_t2(r[zones], m[zones]), zones);
  return best;
}

// Both widths find the same minimum and the same index, so the choice is invisible in results.
#if defined(ONION_MULTIVERSION_X86)
ONION_TARGET_AVX2
SquaredCriteria scan_avx2(const double* r, const double* v, const double* m, const double* u,
                          const double* a, std::size_t zones, double g) {
  return scan<4>(r, v, m, u, a, zones, g);
}
SquaredCriteria scan_baseline(const double* r, const double* v, const double* m, const double* u,
                              const double* a, std::size_t zones, double g) {
  return scan<2>(r, v, m, u, a, zones, g);
}
SquaredCriteria squared_criteria(const double* r, const double* v, const double* m, const double* u,
                                 const double* a, std::size_t zones, double g) {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2 ? scan_avx2(r, v, m, u, a, zones, g) : scan_baseline(r, v, m, u, a, zones, g);
}
#else
SquaredCriteria squared_criteria(const double* r, const double* v, const double* m, const double* u,
                                 const double* a, std::size_t zones, double g) {
  return scan<2>(r, v, m, u, a, zones, g);
}
#endif

// g = gamma (gamma - 1) enters the Courant criterion only.
SquaredCriteria squared_criteria(const GasState& gas, double g) {
  if (gas.edges() == 0) return {};
  return squared_criteria(gas.r.data(), gas.v.data(), gas.m.data(), gas.u.data(), gas.accel.data(),
                          gas.zones(), g);
}

Timestep from_squared(const Squared& best, double c, Limiter limiter) {
  return {c * std::sqrt(best.t2), limiter, best.at};
}

}  // namespace

// Each criterion alone costs one pass computing all three: they are not on the hot path, which
// is gas_timestep.
Timestep dynamical_timestep(const GasState& gas, double c_dyn) {
  return from_squared(squared_criteria(gas, 1.0).dynamical, c_dyn, Limiter::dynamical);
}

Timestep courant_timestep(const GasState& gas, double c_courant, double gamma) {
  return from_squared(squared_criteria(gas, gamma * (gamma - 1.0)).courant, c_courant,
                      Limiter::courant);
}

Timestep velocity_timestep(const GasState& gas, double c_vel) {
  return from_squared(squared_criteria(gas, 1.0).velocity, c_vel, Limiter::velocity);
}

Timestep acceleration_timestep(const GasState& gas, double c_acc) {
  return from_squared(squared_criteria(gas, 1.0).acceleration, c_acc, Limiter::acceleration);
}

Timestep cooling_timestep(const GasState& gas, std::span<const double> net_heating,
                          std::span<const std::size_t> zones, double c_cool) {
  Timestep best{inf, Limiter::cooling, 0};
  for (const std::size_t i : zones) {
    const double t = zone_cooling_limit(gas, net_heating, i, c_cool);
    if (t < best.dt) best = {t, Limiter::cooling, i};
  }
  return best;
}

Timestep dark_timestep(const DarkShells& dark, double c_dyn) {
  Squared best;
  for (std::size_t j = 0; j < dark.size(); ++j)
    keep(best, dynamical_t2(dark.r[j], dark.m_int[j]), j);  // eq (19)
  Timestep dt = from_squared(best, c_dyn, Limiter::dark_dynamical);
  // The shell by its id: its place in the arrays changes as the shells cross.
  if (dark.size() > 0) dt.index = dark.id[dt.index];
  return dt;
}

Timestep gas_timestep(const GasState& gas, const TimestepParams& params) {
  const SquaredCriteria s = squared_criteria(gas, params.gamma * (params.gamma - 1.0));
  Timestep dt{params.dt_max, Limiter::maximum, 0};
  if (params.gravity) dt = min(dt, from_squared(s.dynamical, params.c_dyn, Limiter::dynamical));
  dt = min(dt, from_squared(s.courant, params.c_courant, Limiter::courant));
  dt = min(dt, from_squared(s.velocity, params.c_vel, Limiter::velocity));
  dt = min(dt, from_squared(s.acceleration, params.c_acc, Limiter::acceleration));
  return dt;
}

namespace {
// The smaller, as the scans keep it: NaN never replaces a limit.
void bound(double& limit, double c, double t2) {
  if (const double t = c * std::sqrt(t2); t < limit) limit = t;
}
}  // namespace

double edge_limit(const GasState& gas, const TimestepParams& params, std::size_t k) {
  double limit = params.dt_max;
  if (params.gravity && gas.m[k] > 0.0)
    bound(limit, params.c_dyn, dynamical_t2(gas.r[k], gas.m[k]));
  return limit;
}

double dark_limit(const DarkShells& dark, const TimestepParams& params, std::size_t j) {
  double limit = params.dt_max;
  if (params.gravity) bound(limit, params.c_dyn, dynamical_t2(dark.r[j], dark.m_int[j]));
  return limit;
}

double zone_limit(const GasState& gas, const TimestepParams& params, std::size_t i) {
  const double g = params.gamma * (params.gamma - 1.0);
  const double dr = gas.r[i + 1] - gas.r[i];
  double limit = params.dt_max;
  bound(limit, params.c_courant, courant_t2(dr, gas.u[i], g));
  bound(limit, params.c_vel, velocity_t2(dr, gas.v[i + 1] - gas.v[i]));
  bound(limit, params.c_acc, acceleration_t2(dr, gas.accel[i + 1] - gas.accel[i]));
  return limit;
}

void timestep_limits(const GasState& gas, const TimestepParams& params, TimestepLimits& limits) {
  limits.edge.assign(gas.edges(), params.dt_max);
  limits.zone.resize(gas.zones());
  for (std::size_t k = 1; k < gas.edges(); ++k) limits.edge[k] = edge_limit(gas, params, k);
  for (std::size_t i = 0; i < gas.zones(); ++i) limits.zone[i] = zone_limit(gas, params, i);
}

}  // namespace onion::hydro
