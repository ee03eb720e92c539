// The vectorised loops of one step (bench/bench_gas_step.cpp) against plain scalar loops of
// the same equations: they must give the same bits, the same limiter and shell, and the same
// error messages, for any number of zones (vector lanes and the scalar remainder), ties,
// zeros, infinities and NaN.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/sim/invariants.hpp"

using namespace onion;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Eqs (18)-(22) one criterion and one element at a time: the scan the lanes must reproduce.
hydro::Timestep reference_timestep(const GasState& gas, const hydro::TimestepParams& params) {
  struct Best {
    double t2 = inf;
    std::size_t at = 0;
  } dyn, cou, vel, acc;
  for (std::size_t i = 1; i < gas.edges(); ++i) {  // not the wall, which never moves
    if (!(gas.m[i] > 0.0)) continue;
    const double t2 = pi * pi * gas.r[i] * gas.r[i] * gas.r[i] / (4.0 * gas.m[i]);
    if (t2 < dyn.t2) dyn = {t2, i};
  }
  const double g = params.gamma * (params.gamma - 1.0);
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    const double dr = gas.r[i + 1] - gas.r[i];
    const double tc = dr * dr / (g * gas.u[i]);
    if (tc < cou.t2) cou = {tc, i};
    const double dv = gas.v[i + 1] - gas.v[i];
    const double tv = dr * dr / (dv * dv);
    if (tv < vel.t2) vel = {tv, i};
    const double da = gas.accel[i + 1] - gas.accel[i];
    if (da < 0.0 && dr / -da < acc.t2) acc = {dr / -da, i};
  }
  hydro::Timestep dt{params.dt_max, hydro::Limiter::maximum, 0};
  if (params.gravity)
    dt = hydro::min(dt, {params.c_dyn * std::sqrt(dyn.t2), hydro::Limiter::dynamical, dyn.at});
  dt = hydro::min(dt, {params.c_courant * std::sqrt(cou.t2), hydro::Limiter::courant, cou.at});
  dt = hydro::min(dt, {params.c_vel * std::sqrt(vel.t2), hydro::Limiter::velocity, vel.at});
  dt = hydro::min(dt, {params.c_acc * std::sqrt(acc.t2), hydro::Limiter::acceleration, acc.at});
  return dt;
}

// A gas state of n zones with values drawn from a few levels, so that equal candidates (ties)
// are common, and with zero masses, cold zones, equal velocities and, if asked, NaN.
GasState random_gas(std::size_t n, std::mt19937_64& rng, bool with_nan) {
  std::uniform_int_distribution<int> level(0, 7);
  GasState g;
  g.resize(n);
  double r = 0.0;
  for (std::size_t i = 0; i < g.edges(); ++i) {  // none for n = 0
    r += 0.5 + 0.25 * level(rng);
    g.r[i] = r;
    g.v[i] = 0.1 * (level(rng) - 3);
    g.accel[i] = level(rng) - 3.0;
    g.m[i] = level(rng) == 0 ? 0.0 : 0.5 * level(rng) * r * r * r;
  }
  for (std::size_t i = 0; i < n; ++i) {
    g.u[i] = level(rng) == 0 ? 0.0 : 0.25 * level(rng);
    g.rho[i] = 1.0 + level(rng);
    g.dm[i] = 1.0 + level(rng);
  }
  if (with_nan && n > 0) {
    std::uniform_int_distribution<std::size_t> at(0, n - 1);
    g.u[at(rng)] = not_a_number;
    g.v[at(rng) + 1] = not_a_number;
    g.m[at(rng)] = not_a_number;
    g.accel[at(rng)] = not_a_number;
  }
  return g;
}

}  // namespace

TEST_CASE("gas_timestep: the lane scan finds the value, limiter and shell of the scalar scan") {
  std::mt19937_64 rng(12345);
  hydro::TimestepParams params;
  for (const bool with_nan : {false, true}) {
    for (std::size_t n = 0; n < 40; ++n) {
      for (int trial = 0; trial < 20; ++trial) {
        const GasState g = random_gas(n, rng, with_nan);
        for (const bool gravity : {true, false}) {
          params.gravity = gravity;
          const hydro::Timestep got = hydro::gas_timestep(g, params);
          const hydro::Timestep want = reference_timestep(g, params);
          CAPTURE(n);
          CAPTURE(trial);
          CHECK(same_bits(got.dt, want.dt));
          CHECK(got.limiter == want.limiter);
          CHECK(got.index == want.index);
        }
      }
    }
  }
  // Every criterion binds in turn, on long arrays (the lanes do most of the work).
  for (const std::size_t n : {1000, 1001, 1002, 1003}) {
    const GasState g = random_gas(n, rng, false);
    for (const double c : {1e-4, 1.0, 1e4}) {
      params = {};
      params.c_dyn = c;
      params.c_acc = 1.0 / c;
      const hydro::Timestep got = hydro::gas_timestep(g, params);
      const hydro::Timestep want = reference_timestep(g, params);
      CHECK(same_bits(got.dt, want.dt));
      CHECK(got.limiter == want.limiter);
      CHECK(got.index == want.index);
    }
  }
}

TEST_CASE("timestep_limits: each place's own limit, the smallest of them gas_timestep's dt") {
  std::mt19937_64 rng(2468);
  hydro::TimestepParams params;
  hydro::TimestepLimits limits;
  for (const bool with_nan : {false, true}) {
    for (std::size_t n = 1; n < 30; ++n) {
      for (int trial = 0; trial < 10; ++trial) {
        const GasState g = random_gas(n, rng, with_nan);
        for (const bool gravity : {true, false}) {
          params.gravity = gravity;
          hydro::timestep_limits(g, params, limits);
          REQUIRE(limits.edge.size() == g.edges());
          REQUIRE(limits.zone.size() == g.zones());
          double smallest = inf;
          for (const double t : limits.edge) smallest = t < smallest ? t : smallest;
          for (const double t : limits.zone) smallest = t < smallest ? t : smallest;
          CAPTURE(n);
          CAPTURE(trial);
          CHECK(same_bits(smallest, hydro::gas_timestep(g, params).dt));
          CHECK(limits.edge[0] == params.dt_max);  // the wall has no limit of its own
          if (!gravity)
            for (const double t : limits.edge) CHECK(t == params.dt_max);
        }
      }
    }
  }
  // One zone by hand: eq (20) binds there, eq (19) at its outer edge.
  GasState g;
  g.resize(1);
  g.r = {1.0, 2.0};
  g.v = {0.0, 0.0};
  g.accel = {0.0, 0.0};
  g.m = {0.0, 4.0};
  g.u = {1.0};
  params = {};
  hydro::timestep_limits(g, params, limits);
  CHECK(limits.zone[0] ==
        doctest::Approx(params.c_courant / std::sqrt(params.gamma * (params.gamma - 1.0))));
  CHECK(limits.edge[1] == doctest::Approx(params.c_dyn * std::sqrt(pi * pi * 8.0 / 16.0)));
}

TEST_CASE("the step's kernels over ranges of edges and zones give the bits of the whole") {
  std::mt19937_64 rng(1357);
  hydro::SchemeParams params;
  for (const std::size_t n : {1, 2, 7, 33}) {
    GasState whole = random_gas(n, rng, false);
    for (std::size_t i = 0; i < n; ++i) whole.p[i] = 0.4 * whole.rho[i] * whole.u[i];
    hydro::edge_masses(whole.dm, whole.dm_edge);
    whole.v[0] = 0.0;
    for (std::size_t cut = 0; cut <= n; ++cut) {
      CAPTURE(n);
      CAPTURE(cut);
      GasState a = whole, b = whole;
      hydro::ZoneWork wa, wb;
      hydro::kick(a, 0.3, 0.0);
      hydro::drift(a, 0.01);
      hydro::update_zones_work(a, params, wa);
      hydro::edge_acceleration(a, params, a.accel);
      // Edges [0, cut] and [cut + 1, n], zones [0, cut) and [cut, n): every step as two runs.
      hydro::kick(b, 0.3, 0.0, {0, cut + 1});
      hydro::kick(b, 0.3, 0.0, {cut + 1, n + 1});
      hydro::drift(b, 0.01, {0, cut + 1});
      hydro::drift(b, 0.01, {cut + 1, n + 1});
      hydro::update_zones_work(b, params, wb, {0, cut});
      hydro::update_zones_work(b, params, wb, {cut, n});
      hydro::edge_acceleration(b, params, b.accel, {0, cut + 1});
      hydro::edge_acceleration(b, params, b.accel, {cut + 1, n + 1});
      for (std::size_t k = 0; k <= n; ++k) {
        CHECK(same_bits(a.v[k], b.v[k]));
        CHECK(same_bits(a.r[k], b.r[k]));
        CHECK(same_bits(a.accel[k], b.accel[k]));
      }
      for (std::size_t i = 0; i < n; ++i) {
        CHECK(same_bits(a.rho[i], b.rho[i]));
        CHECK(same_bits(a.q[i], b.q[i]));
        CHECK(same_bits(wa.work[i], wb.work[i]));
        CHECK(same_bits(wa.viscous_work[i], wb.viscous_work[i]));
        CHECK(same_bits(wa.rho_old[i], wb.rho_old[i]));
      }
    }
  }
}

TEST_CASE("undo_kick_drift: r^n and v^{n-1/2} back to rounding, with and without damping") {
  std::mt19937_64 rng(2468);
  for (const double t_relax : {0.0, 3.0, 0.1}) {  // h = 0, h < 1 and h > 1 at dt_n = 0.3
    CAPTURE(t_relax);
    GasState before = random_gas(33, rng, false);
    before.v[0] = 0.0;
    GasState g = before;
    hydro::kick(g, 0.3, t_relax);
    hydro::drift(g, 0.01);
    hydro::undo_kick_drift(g, 0.3, 0.01, t_relax);
    for (std::size_t k = 0; k < g.edges(); ++k) {
      CHECK(g.r[k] == doctest::Approx(before.r[k]).epsilon(1e-14));
      CHECK(g.v[k] == doctest::Approx(before.v[k]).epsilon(1e-14).scale(1.0));
    }
  }
}

TEST_CASE("gas_timestep: of equal candidates in different lanes, the first shell is reported") {
  for (std::size_t n = 1; n < 12; ++n) {
    GasState g;
    g.resize(n);
    for (std::size_t i = 0; i <= n; ++i) g.r[i] = 1.0 + static_cast<double>(i);  // dr = 1
    for (std::size_t i = 0; i < n; ++i) g.u[i] = 1.0;  // the Courant criterion ties everywhere
    hydro::TimestepParams params;
    params.gravity = false;
    const hydro::Timestep dt = hydro::gas_timestep(g, params);
    CHECK(dt.limiter == hydro::Limiter::courant);
    CHECK(dt.index == 0);
    g.u[n - 1] = 2.0;  // now the last zone alone binds
    CHECK(hydro::gas_timestep(g, params).index == n - 1);
  }
}

TEST_CASE("update_zones: a branch-free q gives the bits of the conditional one") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (std::size_t n = 1; n < 20; ++n) {
    GasState g;
    g.resize(n);
    double r = 0.0;
    for (std::size_t i = 0; i <= n; ++i) {
      r += 0.5 + uni(rng);
      g.r[i] = r;
      g.v[i] = uni(rng) - 0.5;  // zones compressed, expanding, and shrinking with dv > 0
    }
    for (std::size_t i = 0; i < n; ++i) {
      g.dm[i] = 1.0 + uni(rng);
      g.rho[i] = 0.1 + uni(rng);
      g.u[i] = 0.1 + uni(rng);
      g.p[i] = 2.0 / 3.0 * g.rho[i] * g.u[i];
    }
    GasState want = g;
    const hydro::SchemeParams params;
    hydro::update_zones(g, params);
    for (std::size_t i = 0; i < n; ++i) {  // eqs (11), (15), (14), (4) as they read
      const double volume =
          4.0 * pi / 3.0 *
          (want.r[i + 1] * want.r[i + 1] * want.r[i + 1] - want.r[i] * want.r[i] * want.r[i]);
      const double vol_old = 1.0 / want.rho[i];
      const double vol_new = volume / want.dm[i];
      const double dv = want.v[i + 1] - want.v[i];
      const bool compressing = dv < 0.0 && vol_new < vol_old;
      const double q = compressing ? params.c_q * 2.0 / (vol_new + vol_old) * dv * dv : 0.0;
      want.u[i] -= (want.p[i] + q) * (vol_new - vol_old);
      want.rho[i] = 1.0 / vol_new;
      want.q[i] = q;
      want.p[i] = (params.gamma - 1.0) * want.rho[i] * want.u[i];
      CAPTURE(i);
      CHECK(same_bits(g.q[i], want.q[i]));  // +0, not -0, where q is off
      CHECK(same_bits(g.u[i], want.u[i]));
      CHECK(same_bits(g.rho[i], want.rho[i]));
      CHECK(same_bits(g.p[i], want.p[i]));
    }
  }
}

TEST_CASE("interior_mass_gas_only: recomputed whenever the running sum no longer holds") {
  State s;
  s.gas.resize(9);
  for (std::size_t i = 0; i < 9; ++i) s.gas.dm[i] = 0.1 * static_cast<double>(i + 1);
  s.core_mass = 0.3;
  auto running_sum = [&] {
    double m = s.core_mass;
    bool ok = s.gas.m[0] == m;
    for (std::size_t i = 0; i < 9; ++i) ok = ok && same_bits(s.gas.m[i + 1], m += s.gas.dm[i]);
    return ok;
  };
  gravity::interior_mass_gas_only(s);  // from zeros
  CHECK(running_sum());
  gravity::interior_mass_gas_only(s);  // already right: left as it is
  CHECK(running_sum());
  s.gas.dm[4] = 2.0;  // a zone's mass changed
  gravity::interior_mass_gas_only(s);
  CHECK(running_sum());
  s.core_mass = 1.0;  // the core changed
  gravity::interior_mass_gas_only(s);
  CHECK(running_sum());
  s.gas.m[7] = not_a_number;
  gravity::interior_mass_gas_only(s);
  CHECK(running_sum());
}

TEST_CASE("check_gas_invariants: silent on a valid state, else the first offender's message") {
  State s;
  s.step = 3;
  s.t = 0.5;
  s.gas.resize(11);
  for (std::size_t i = 0; i <= 11; ++i) s.gas.r[i] = 1.0 + static_cast<double>(i);
  for (std::size_t i = 0; i < 11; ++i) {
    s.gas.rho[i] = 1.0;
    s.gas.u[i] = 0.0;  // cold is allowed
  }
  CHECK_NOTHROW(check_gas_invariants(s));
  auto message = [](const State& bad) {
    try {
      check_gas_invariants(bad);
    } catch (const NumericalError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  State bad = s;
  bad.gas.u[6] = -1e-300;
  bad.gas.rho[9] = inf;  // a later zone: the first offender is named
  CHECK(message(bad) == "step 3, t = 0.5: zone 6: u = -1e-300 (must be non-negative and finite)");
  bad = s;
  bad.gas.rho[10] = 0.0;
  CHECK(message(bad) == "step 3, t = 0.5: zone 10: rho = 0 (must be positive and finite)");
  bad = s;
  bad.gas.r[5] = bad.gas.r[4];
  CHECK(message(bad) == "step 3, t = 0.5: gas shells 4 and 5 crossed: r = 5 and 5");
  bad = s;
  bad.gas.v[0] = not_a_number;  // edges are checked before zones
  bad.gas.u[0] = -1.0;
  CHECK(message(bad) == "step 3, t = 0.5: edge 0: r = 1, v = nan (must be finite)");
  bad = s;
  bad.gas.r[11] = inf;
  CHECK(message(bad) == "step 3, t = 0.5: edge 11: r = inf, v = 0 (must be finite)");
}
