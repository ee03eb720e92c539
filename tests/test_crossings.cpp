#include <cmath>

#include <doctest/doctest.h>

#include "onion/gravity/crossings.hpp"
#include "onion/gravity/shells.hpp"
#include "onion/hydro/gas_scheme.hpp"

using namespace onion;

namespace {

// Dark shells alone (no gas), at the given radii and velocities.
State dark_only(const std::vector<double>& r, const std::vector<double>& v,
                const std::vector<double>& m) {
  State s;
  s.dark.resize(r.size());
  s.dark.r = r;
  s.dark.v = v;
  s.dark.m = m;
  gravity::interior_masses(s);
  return s;
}

// The compatible step up to its kick: the straight paths at t^n, the first half drift with the
// interior masses there, the corrections.
void to_mid_step(State& s, gravity::CrossingKicks& kicks, double dt, gravity::DarkCentre centre) {
  kicks.find(s, dt, centre);
  gravity::dark_step(s, 0.0, 0.5 * dt, centre);
  kicks.correct(s);
}

}  // namespace

TEST_CASE("two dark shells that cross inside the step feel each other for their time outside") {
  // a at 1 falls at unit speed past b at rest at 0.9: they cross at t = 0.1 of dt = 0.3, so a is
  // outside b for a third of the step, b outside a for two thirds; at mid-step a is inside.
  const double ma = 2.0, mb = 3.0, dt = 0.3;
  State s = dark_only({0.9, 1.0}, {0.0, -1.0}, {mb, ma});
  gravity::CrossingKicks kicks;
  to_mid_step(s, kicks, dt, {0.01, false});
  CHECK(kicks.crossings() == 1);
  // In radius order at mid-step: a (0.85), then b (0.9).
  REQUIRE(s.dark.r[0] == doctest::Approx(0.85));
  CHECK(s.dark.accel[0] == doctest::Approx(-(0.5 * ma + mb / 3.0) / (0.85 * 0.85)));
  CHECK(s.dark.accel[1] == doctest::Approx(-(ma + 0.5 * mb - ma / 3.0) / (0.9 * 0.9)));
}

TEST_CASE("a gas edge and a dark shell that cross exchange their edge mass and mass likewise") {
  // One gas zone between edges at 0.5 and 1; the dark shell falls from 1.1 through the outer
  // edge at t = 0.1 of dt = 0.3 and is inside it at mid-step.
  State s;
  s.gas.resize(1);
  s.gas.r = {0.5, 1.0};
  s.gas.dm = {4.0};
  hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
  s.dark.resize(1);
  s.dark.r = {1.1};
  s.dark.v = {-1.0};
  s.dark.m = {3.0};
  gravity::interior_masses(s);
  gravity::CrossingKicks kicks;
  to_mid_step(s, kicks, 0.3, {0.01, false});
  CHECK(kicks.crossings() == 1);
  const double r_dark = 0.95;
  REQUIRE(s.dark.r[0] == doctest::Approx(r_dark));
  // The dark shell: half itself and the inner edge's mass, counted at mid-step, and the outer
  // edge's for the third of the step it was outside it.
  CHECK(s.dark.accel[0] ==
        doctest::Approx(-(1.5 + s.gas.dm_edge[0] + s.gas.dm_edge[1] / 3.0) / (r_dark * r_dark)));
  // The outer edge: its zone, and the dark shell for two thirds of the step, not all of it.
  CHECK(s.gas.m[1] == doctest::Approx(4.0 + 3.0 - 3.0 / 3.0));
  CHECK(s.gas.m[0] == 0.0);
}

TEST_CASE("a bounce off r_c corrects the kick by the pull of the other side of it") {
  const double m = 1.0, r_c = 0.01, dt = 0.004;
  SUBCASE("in the first half drift: the pull before the bounce, reflected with the shell") {
    // From 0.011 at unit speed inwards it meets r_c at 0.001 and is at 0.011 again at mid-step:
    // pulled inwards for a quarter of dt before, outwards in effect for the rest.
    // (A light shell: its own pull must not turn it back to r_c within the step.)
    State s = dark_only({0.011}, {-1.0}, {1e-12});
    gravity::CrossingKicks kicks;
    to_mid_step(s, kicks, dt, {r_c, false});
    const double pull = -0.5e-12 / (s.dark.r[0] * s.dark.r[0]);
    CHECK(s.dark.r[0] == doctest::Approx(0.011));
    CHECK(s.dark.accel[0] == doctest::Approx(pull * (1.0 - 2.0 * 0.25)));
  }
  SUBCASE("in the second half drift: the pull after it, which the reflection would turn around") {
    // From 0.0135: at 0.0115 at mid-step, meets r_c 0.0035 after t^n, so the pull of the last
    // eighth of dt acts on the reflected shell.
    State s = dark_only({0.0135}, {-1.0}, {1e-12});
    gravity::CrossingKicks kicks;
    to_mid_step(s, kicks, dt, {r_c, false});
    const double pull = -0.5e-12 / (0.0115 * 0.0115);
    CHECK(s.dark.accel[0] == doctest::Approx(pull * (1.0 - 2.0 * 0.125)));
  }
  SUBCASE("an absorbing centre takes the shell: nothing to correct") {
    State s = dark_only({0.011, 0.5}, {-1.0, 0.0}, {m, m});
    gravity::CrossingKicks kicks;
    to_mid_step(s, kicks, dt, {r_c, true});
    REQUIRE(s.dark.size() == 1);
    CHECK(s.dark.accel[0] == doctest::Approx(-(m + 0.5 * m) / 0.25));
  }
}
