// Dark shells on block timesteps: the order of shells and its bookings (gravity/block_shells.hpp),
// the mass over a step (core/crossed_mass.hpp), and a mixed run's energy.
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "onion/analysis/energies.hpp"
#include "onion/core/crossed_mass.hpp"
#include "onion/gravity/block_shells.hpp"
#include "onion/setup/config.hpp"
#include "onion/sim/simulation.hpp"

using namespace onion;

namespace {

// Two dark shells of unit mass, no gas: the inner at rest at r = 1, the outer at r = 2 falling
// at unit speed, neither accelerating; r_c = 0.1, a tick of 0.25.
State two_shells() {
  State s;
  s.dark.resize(2);
  s.dark.r = {1.0, 2.0};
  s.dark.v = {0.0, -1.0};
  s.dark.m = {1.0, 1.0};
  s.dark.m_int = {0.5, 1.5};  // half of itself, and the inner one for the outer
  s.dark.accel = {0.0, 0.0};
  return s;
}

Options mixed_options(const char* timesteps) {
  // examples/mixed_selfsimilar.toml, smaller and shorter.
  return default_options({"initial.profile=\"gaussian\"", "gaussian.delta_0=0.2",
                          "gaussian.radius=1.0", "gaussian.r_outer=4.5", "gaussian.t_i=1.0",
                          "gaussian.velocity=\"hubble\"", "boundary.r_min=0.5",
                          "cosmology.omega_b=0.1", "scheme.energy_update=\"compatible\"",
                          std::string("scheme.timesteps=\"") + timesteps + "\"", "run.t_end=1000.0",
                          "initial.n_shells=50", "dark.n_shells=500", "output.progress=false",
                          "output.snapshot_every=0"});
}

// |E(t_end) - E(0)| / (K + |W|)(0), the summary's energy error at the end.
double energy_error(const char* timesteps) {
  Simulation sim(mixed_options(timesteps));
  const hydro::SchemeParams scheme{.gravity = true, .compatible = true};
  const analysis::Energies e0 = analysis::energies(sim.state(), scheme);
  while (sim.state().t < 1000.0) sim.step();
  const analysis::Energies e1 = analysis::energies(sim.state(), scheme);
  return std::abs(e1.total() - e0.total()) / (e0.kinetic + e0.thermal + std::abs(e0.potential));
}

}  // namespace

TEST_CASE("a pair that passes is booked to both, at one time and radius, by hand") {
  const State s = two_shells();
  gravity::ShellOrder order;
  order.begin(s, 0.25, 0.1);
  // At tick 2 (t = 0.5) the outer one is at 1.5: nothing passed.
  order.arrive(1, 2.0);
  CHECK(order.crossings() == 0);
  // At tick 6 (t = 1.5) it is at 0.5, inside the other: their separation, 1 at the start and
  // -0.5 now, changes sign at 2/3 of the way, t = 1 (tick 4), at r = 1.
  order.arrive(1, 6.0);
  CHECK(order.crossings() == 1);
  CHECK(order.descents(6.0) == 0);
  CHECK(order.mass_now(0) == 1.5);  // the other one outside it now
  CHECK(order.mass_now(1) == 0.5);
  const CrossedMass inner = order.step_mass(0, 0.0, 8.0);
  const CrossedMass outer = order.step_mass(1, 0.0, 6.0);
  REQUIRE(inner.jumps.size() == 1);
  REQUIRE(outer.jumps.size() == 1);
  CHECK(inner.jumps[0].at == doctest::Approx(4.0).epsilon(1e-15));
  CHECK(inner.jumps[0].r == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(inner.jumps[0].at == outer.jumps[0].at);
  CHECK(inner.jumps[0].r == outer.jumps[0].r);
  CHECK(inner.jumps[0].dm == 1.0);
  CHECK(outer.jumps[0].dm == -1.0);
  // Its next step counts from the mass it has now.
  CHECK(order.start_step(1) == 0.5);
  CHECK(order.step_mass(1, 6.0, 2.0).jumps.empty());
}

TEST_CASE("the mass over a step gives each jump's energy to round-off") {
  // From r0 = 2 to r1 = 1, jumps at 1.7 (-0.3) and 1.2 (+0.5): the work of -m/r^2 along the
  // way, piece by piece, equals the difference quotient's m_eff (1/r1 - 1/r0).
  const std::vector<MassJump> jumps{{3.0, 1.7, -0.3}, {7.0, 1.2, 0.5}};
  const CrossedMass m{.start = 2.0, .t0 = 0.0, .length = 10.0, .jumps = jumps};
  const double r0 = 2.0, r1 = 1.0;
  const double pieces =
      2.0 * (1.0 / 1.7 - 1.0 / r0) + 1.7 * (1.0 / 1.2 - 1.0 / 1.7) + 2.2 * (1.0 / r1 - 1.0 / 1.2);
  CHECK(m.over_path(r0, 1.01).at(r1) * (1.0 / r1 - 1.0 / r0) ==
        doctest::Approx(pieces).epsilon(1e-15));
  // A jump off the path (at 2.5, outside [1, 2]) counts by its share of the time instead.
  const std::vector<MassJump> off{{4.0, 2.5, 1.0}};
  const CrossedMass o{.start = 2.0, .t0 = 0.0, .length = 10.0, .jumps = off};
  CHECK(o.over_path(r0, r1).at(r1) == doctest::Approx(2.6).epsilon(1e-15));
}

TEST_CASE("a mixed collapse on block steps keeps its energy far better than on global steps") {
  // Measured: 3.3e-7 on block steps against 5.0e-5 on global ones (whose crossings are second
  // order, gravity/crossings.hpp); the crossings booked after one of a pair had stepped, before
  // that was fixed, gave 1e-4 and more on the full-size run (docs/block-timesteps.md).
  const double global = energy_error("global"), block = energy_error("block");
  CHECK(global > 1e-6);
  CHECK(block < 0.1 * global);
}
