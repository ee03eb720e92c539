// Shock, cooling and freezing times of gas shells (analysis/shell_events.hpp) on hand-made
// histories of one zone.
#include <cmath>

#include <doctest/doctest.h>

#include "onion/analysis/shell_events.hpp"
#include "onion/core/constants.hpp"

using namespace onion;

namespace {

// One zone between r = 1 and 2 of mass 1 (interior mass 3 at the outer edge), falling in at
// speed `v` and compressed from rho_old to rho with viscous pressure q.
struct OneZone {
  GasState gas;
  std::vector<double> rho_old{1.0};
  OneZone() {
    gas.resize(1);
    gas.r = {1.0, 2.0};
    gas.m = {2.0, 3.0};
    gas.dm = {1.0};
  }
  void step(analysis::ShellEvents& e, double t, double v, double rho, double q, double T,
            double radiated = 0.0) {
    rho_old[0] = gas.rho[0] > 0.0 ? gas.rho[0] : rho;
    gas.v = {v, v};
    gas.rho = {rho};
    gas.q = {q};
    const std::vector<double> temperature{T}, lost{radiated};
    const std::vector<double> viscous_work{-q * (1.0 / rho - 1.0 / rho_old[0])};
    const std::vector<std::size_t> ids{0};
    e.update(
        gas, viscous_work, [&](std::size_t i) { return temperature[i]; }, lost, t, ids);
  }
};

}  // namespace

TEST_CASE("a shock is viscous heating reaching a quarter of the infall's kinetic energy") {
  analysis::ShellEvents e(1);
  OneZone z;
  z.step(e, 1.0, 3.0, 1.0, 0.0, 0.0);   // expansion: no kinetic energy of infall
  z.step(e, 2.0, -2.0, 1.0, 0.0, 0.0);  // infall: k_max = 2
  CHECK(std::isnan(e.t_shock()[0]));
  // Heating -q (1/rho - 1/rho_old) = q (1 - 1/2) = 0.5 q: 0.4 (q = 0.8) is below 0.25 k_max = 0.5.
  z.step(e, 3.0, -2.0, 2.0, 0.8, 1e3);
  CHECK(std::isnan(e.t_shock()[0]));
  z.step(e, 4.0, -0.1, 2.0, 0.0, 1e3);  // no compression: no heating
  CHECK(std::isnan(e.t_shock()[0]));
  z.step(e, 5.0, -0.1, 4.0, 0.8, 1e4);  // q (1/2 - 1/4) = 0.2, total 0.6 >= 0.5
  CHECK(e.t_shock()[0] == 5.0);
  CHECK(e.rho_mean_shock()[0] == doctest::Approx(3.0 / (4.0 * pi / 3.0 * 8.0)));
  const double dm[] = {1.0};
  CHECK(e.shocked_mass(dm) == 1.0);
  CHECK(e.cooled_mass(dm) == 0.0);
}

TEST_CASE("cooled: below 1.2e4 K after the shock, having radiated half the shock's heat") {
  const double dm[] = {2.0};
  analysis::ShellEvents e(1);
  OneZone z;
  z.step(e, 1.0, -1.0, 1.0, 0.0, 0.0);
  z.step(e, 2.0, -1.0, 2.0, 4.0, 9e3);  // shocked (heat 2 >= 0.25 k_max), but below 1e4 K
  REQUIRE(e.t_shock()[0] == 2.0);
  z.step(e, 3.0, -1.0, 2.0, 0.0, 9e3, 1e-3);
  CHECK(e.cooled_mass(dm) == 0.0);           // cold, but radiated next to nothing: never cooled
  z.step(e, 4.0, -1.0, 2.0, 0.0, 3e4, 0.2);  // compression heats it (shell A of §4.2)
  z.step(e, 5.0, -1.0, 2.0, 0.0, 1.1e4, 0.7);
  CHECK(std::isnan(e.t_cool()[0]));  // radiated 0.901 < half of the heat 2
  z.step(e, 6.0, -1.0, 2.0, 0.0, 1.1e4, 0.2);
  CHECK(e.t_cool()[0] == 6.0);
  CHECK(e.cooled_mass(dm) == 2.0);
  // One post-shock dynamical time (3 pi / (16 rhobar))^(1/2) after t_shock = 2.
  const double t_dyn = std::sqrt(3.0 * pi / (16.0 * e.rho_mean_shock()[0]));
  CHECK(e.dynamical_deadline(0) == doctest::Approx(2.0 + t_dyn));
  CHECK(e.cooled_mass_within_dynamical_time(dm) == (6.0 <= 2.0 + t_dyn ? 2.0 : 0.0));

  // Gas that cools within the step it shocks counts too.
  analysis::ShellEvents g(1);
  OneZone y;
  y.step(g, 1.0, -1.0, 1.0, 0.0, 0.0);
  y.step(g, 2.0, -1.0, 2.0, 4.0, 1.05e4, 1.5);
  CHECK(g.t_shock()[0] == 2.0);
  CHECK(g.t_cool()[0] == 2.0);

  // Frozen without a recorded shock: shocked, cooled (within its dynamical time) at the freeze.
  analysis::ShellEvents f(1);
  f.freeze(0, 0, 7.0, 0.5);
  CHECK(f.t_frozen()[0] == 7.0);
  CHECK(f.t_shock()[0] == 7.0);
  CHECK(f.rho_mean_shock()[0] == 0.5);
  CHECK(f.shocked_mass(dm) == 2.0);
  CHECK(f.cooled_mass(dm) == 2.0);
  CHECK(f.cooled_mass_within_dynamical_time(dm) == 2.0);

  // Frozen after its shock: the shock's time and density stay.
  const double rho_at = e.rho_mean_shock()[0];
  e.freeze(0, 0, 10.0, 99.0);
  CHECK(e.t_shock()[0] == 2.0);
  CHECK(e.rho_mean_shock()[0] == rho_at);
  CHECK(e.t_cool()[0] == 6.0);
}
