// Dark shells in runs: the top hat set-up, pure dark, mixed and absorbing runs through
// Simulation, and every gas routine a no-op without gas.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <doctest/doctest.h>

#include "onion/analysis/energies.hpp"
#include "onion/core/constants.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/gravity/shells.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/problems/problem.hpp"
#include "onion/problems/radial_profile.hpp"
#include "onion/problems/tophat.hpp"
#include "onion/setup/config.hpp"
#include "onion/sim/invariants.hpp"
#include "onion/sim/simulation.hpp"
#include "scratch_dir.hpp"

using namespace onion;

namespace {

// A top hat of n_gas gas zones and n_dark dark shells with the gas share omega_b, validated
// like an input file.
Options tophat_options(long n_gas, long n_dark, double omega_b) {
  Options o;
  o.initial.profile = "tophat";
  o.initial.n_shells = n_gas;
  o.dark.n_shells = n_dark;
  o.cosmology.omega_b = omega_b;
  o.boundary.r_min = 0.05;
  o.problem<problems::TophatOptions>().r_outer = 2.0;
  o.output.progress = false;
  validate_options(o);
  return o;
}

double sum(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0);
}

bool sorted_by_radius(const DarkShells& d) {
  for (std::size_t k = 1; k < d.size(); ++k)
    if (d.r[k - 1] > d.r[k]) return false;
  return true;
}

}  // namespace

TEST_CASE("no gas: empty arrays, and every gas routine is a no-op") {
  State s;
  s.gas.resize(0);
  CHECK(s.gas.edges() == 0);
  CHECK(s.gas.zones() == 0);
  CHECK(s.gas.r.empty());
  CHECK(s.gas.dm_edge.empty());
  hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
  const hydro::SchemeParams params;
  hydro::advance(s, params, 0.1, gravity::interior_mass_gas_only);
  CHECK(s.step == 1);
  CHECK(std::isinf(hydro::gas_timestep(s.gas, hydro::TimestepParams{}).dt));
  CHECK_NOTHROW(check_gas_invariants(s));
  const analysis::Energies e = analysis::energies(s, true, 1.0);
  CHECK(e.total() == 0.0);
  CHECK(analysis::entropy(s.gas, 5.0 / 3.0) == 0.0);
}

TEST_CASE("the top hat of eq (35): masses, Omega_b split, positions and velocities") {
  const Options o = tophat_options(100, 400, 0.2);
  const State s = problems::initial_state(o);
  const problems::Tophat hat(0.3, 1.0, problems::Background::einstein_de_sitter(1.0));
  CHECK(hat.background().rho_H == doctest::Approx(1.0 / (6.0 * pi)));
  // (4 pi / 3) rho_H = H^2 / 2: an unperturbed shell has zero energy.
  CHECK(4.0 * pi / 3.0 * hat.background().rho_H ==
        doctest::Approx(0.5 * hat.background().hubble * hat.background().hubble));
  CHECK(hat.radius_enclosing(hat.enclosed_mass(0.7)) == doctest::Approx(0.7));
  CHECK(hat.radius_enclosing(hat.enclosed_mass(1.7)) == doctest::Approx(1.7));
  const double m_total = hat.enclosed_mass(2.0);
  // Gas, dark and core add up to the whole sphere; each component has its share.
  CHECK(sum(s.gas.dm) + sum(s.dark.m) + s.core_mass == doctest::Approx(m_total).epsilon(1e-13));
  CHECK(sum(s.gas.dm) == doctest::Approx(0.2 * (m_total - hat.enclosed_mass(0.05))));
  CHECK(sum(s.dark.m) == doctest::Approx(0.8 * (m_total - hat.enclosed_mass(0.05))));
  // Equal masses within each component.
  CHECK(*std::max_element(s.gas.dm.begin(), s.gas.dm.end()) ==
        doctest::Approx(*std::min_element(s.gas.dm.begin(), s.gas.dm.end())).epsilon(1e-14));
  CHECK(s.dark.m.front() == s.dark.m.back());
  // The gas density is the Omega_b share of the top hat: inside R_i and outside.
  CHECK(s.gas.rho[3] == doctest::Approx(0.2 * 1.3 * hat.background().rho_H).epsilon(1e-12));
  CHECK(s.gas.rho.back() == doctest::Approx(0.2 * hat.background().rho_H).epsilon(1e-12));
  CHECK(s.t == 1.0);  // the clock starts at t_i
  CHECK(s.gas.r.front() == 0.05);
  CHECK(s.gas.r.back() == 2.0);
  CHECK(s.gas.v.front() == 0.0);  // the wall
  CHECK(s.gas.v[10] == doctest::Approx(hat.background().hubble * s.gas.r[10]));
  // Each dark shell at the midpoint in mass of its slice: its dark interior mass (half of
  // itself included) is the dark mass inside its radius.
  for (std::size_t j : {std::size_t{0}, std::size_t{150}, std::size_t{399}}) {
    double dark_inside = 0.8 * hat.enclosed_mass(0.05) + 0.5 * s.dark.m[j];
    for (std::size_t k = 0; k < s.dark.size(); ++k)
      if (s.dark.r[k] < s.dark.r[j]) dark_inside += s.dark.m[k];
    CHECK(dark_inside == doctest::Approx(0.8 * hat.enclosed_mass(s.dark.r[j])).epsilon(1e-12));
    CHECK(s.dark.v[j] == doctest::Approx(hat.background().hubble * s.dark.r[j]));
    CHECK(s.dark.accel[j] == doctest::Approx(-s.dark.m_int[j] / (s.dark.r[j] * s.dark.r[j])));
  }
  // The interior mass of every gas edge counts the dark shells inside it.
  CHECK(s.gas.m.back() == doctest::Approx(m_total).epsilon(1e-12));

  // The growing mode: v = H r (1 - deltabar / 3), deltabar = delta_i (R_i / r)^3 outside.
  Options g = o;
  g.problem<problems::TophatOptions>().velocity = problems::InitialVelocity::growing;
  const State sg = problems::initial_state(g);
  const double r_in = sg.dark.r[10], r_out = sg.dark.r.back();
  CHECK(sg.dark.v[10] == doctest::Approx(hat.background().hubble * r_in * (1.0 - 0.1)));
  CHECK(sg.dark.v.back() ==
        doctest::Approx(hat.background().hubble * r_out * (1.0 - 0.1 / (r_out * r_out * r_out))));
}

TEST_CASE("a warm top hat: u from [tophat] temperature through [gas] mu") {
  Options o = tophat_options(50, 0, 1.0);
  o.problem<problems::TophatOptions>().temperature = 1e4;
  o.units.length_cm = 3.0856775814913673e21;  // 1 kpc
  o.units.mass_g = 1.98847e41;                // 1e8 solar masses
  const State s = problems::initial_state(o);
  const Units units = Units::from_cgs(o.units.length_cm, o.units.mass_g);
  const double u_cgs = s.gas.u[7] * units.specific_energy_cgs();
  CHECK(u_cgs == doctest::Approx(1.380649e-16 * 1e4 / ((2.0 / 3.0) * 0.59 * 1.67262192369e-24)));
  CHECK(s.dark.size() == 0);
}

TEST_CASE("a pure dark-matter top hat runs through collapse and crossing, conserving energy") {
  Options o = tophat_options(0, 500, 0.0);
  o.run.t_end = 60.0;  // the top hat collapses at t = 37 and its shells cross and rebound
  SUBCASE("eq (14)'s leapfrog") {
    o.scheme.energy_update = EnergyUpdate::paper;
  }
  SUBCASE("the compatible update's drift-kick-drift") {
    o.scheme.energy_update = EnergyUpdate::compatible;
  }
  const hydro::SchemeParams scheme = problems::scheme_params(o);
  Simulation sim(o);
  const State& s = sim.state();
  CHECK(s.gas.edges() == 0);
  const analysis::Energies e0 = analysis::energies(s, scheme);
  const double scale = e0.kinetic + std::abs(e0.potential);
  double worst = 0.0;
  long dark_limited = 0;
  while (s.t < o.run.t_end) {
    const hydro::Timestep dt = sim.step();
    dark_limited += dt.limiter == hydro::Limiter::dark_dynamical;
    REQUIRE_NOTHROW(check_dark_invariants(s));
    worst = std::max(worst, std::abs(analysis::energies(s, scheme).total() - e0.total()) / scale);
  }
  CHECK(dark_limited == s.step);  // only dark shells set the step
  CHECK(sorted_by_radius(s.dark));
  CHECK(s.dark.size() == 500);
  for (double r : s.dark.r) CHECK(r >= 0.05);  // reflected at r_c, never inside
  // Shells crossed: the innermost at t = 0 is not the innermost now.
  CHECK(s.dark.id.front() != 0);
  CHECK(worst < 2e-3);
}

TEST_CASE("an absorbing centre adds the shells that reach r_c to the core mass") {
  State s;
  s.core_mass = 1.0;
  s.dark.resize(5);
  s.dark.r = {0.5, 0.05, 0.3, 0.08, 0.2};
  s.dark.m = {1.0, 2.0, 3.0, 4.0, 5.0};
  s.dark.v = {10.0, 20.0, 30.0, 40.0, 50.0};
  gravity::interior_masses(s);  // sorts the shells: r 0.05, 0.08, 0.2, 0.3, 0.5
  CHECK(s.dark.id == std::vector<std::uint32_t>{1, 3, 4, 2, 0});
  CHECK(gravity::absorb_inside(s, 0.1) == 2);
  CHECK(s.core_mass == 7.0);
  CHECK(s.dark.size() == 3);
  CHECK(s.dark.r == std::vector<double>{0.2, 0.3, 0.5});
  CHECK(s.dark.v == std::vector<double>{50.0, 30.0, 10.0});
  CHECK(s.dark.id == std::vector<std::uint32_t>{4, 2, 0});
  CHECK(gravity::absorb_inside(s, 0.1) == 0);
  gravity::interior_masses(s);
  CHECK(s.dark.m_int[0] == 7.0 + 2.5);  // the core and half of itself
}

TEST_CASE("an absorbing run keeps the mass and the interior mass of every surviving shell") {
  Options o = tophat_options(0, 300, 0.0);
  o.dark.centre = CentreRule::absorb;
  o.dark.r_c = 0.2;
  o.run.t_end = 45.0;  // past the collapse of the top hat (t = 37): a third of the shells gone
  Simulation sim(o);
  const State& s = sim.state();
  const double m_total = sum(s.dark.m) + s.core_mass;
  std::vector<double> m_int0 = s.dark.m_int;
  while (s.t < o.run.t_end) sim.step();
  CHECK(s.dark.size() < 250);
  CHECK(s.dark.size() > 100);
  CHECK(sum(s.dark.m) + s.core_mass == doctest::Approx(m_total).epsilon(1e-13));
  // Cold collapse without crossing (§3.3): every shell keeps its interior mass.
  for (std::size_t j = 0; j < s.dark.size(); ++j)
    CHECK(s.dark.m_int[j] == doctest::Approx(m_int0[s.dark.id[j]]).epsilon(1e-12));
}

TEST_CASE("a pure dark run whose shells are all absorbed ends there, ok, and says so") {
  Options o = tophat_options(0, 50, 0.0);
  o.problem<problems::TophatOptions>().r_outer = o.problem<problems::TophatOptions>().radius;
  o.dark.centre = CentreRule::absorb;
  o.dark.r_c = 0.2;
  o.run.t_end = 1000.0;  // the top hat has collapsed at t = 37; no dt_max bounds the empty run
  const testing::ScratchDir dir("absorbed", "unused");
  Simulation sim(o);
  const RunSummary summary = sim.run(dir.path());
  CHECK(summary.status == "ok");
  CHECK(summary.note.starts_with("all shells absorbed"));
  CHECK(sim.state().dark.size() == 0);
  CHECK(summary.t < 50.0);
}

TEST_CASE("a mixed top hat: dark shells cross the gas, energy is conserved") {
  Options o = tophat_options(100, 1000, 0.1);
  o.run.t_end = 50.0;
  o.problem<problems::TophatOptions>().temperature = 0.0;
  Simulation sim(o);
  const State& s = sim.state();
  const analysis::Energies e0 = analysis::energies(s, true);
  const double scale = e0.kinetic + e0.thermal + std::abs(e0.potential);
  while (s.t < o.run.t_end) {
    sim.step();
    REQUIRE_NOTHROW(check_gas_invariants(s));
  }
  const analysis::Energies e = analysis::energies(s, true);
  CHECK(e0.thermal == 0.0);                         // cold at the start ...
  CHECK(e.thermal > 5e-3 * std::abs(e.potential));  // ... shocked by now
  CHECK(std::abs(e.total() - e0.total()) / scale < 2e-3);
  CHECK(sorted_by_radius(s.dark));
}

TEST_CASE("dt_dyn of eq (19) over dark shells") {
  DarkShells d;
  d.resize(3);
  d.r = {1.0, 0.5, 2.0};
  d.m_int = {1.0, 2.0, 0.5};
  const hydro::Timestep dt = hydro::dark_timestep(d, 0.01);
  CHECK(dt.limiter == hydro::Limiter::dark_dynamical);
  CHECK(dt.index == 1);
  CHECK(dt.dt == doctest::Approx(0.01 * std::sqrt(pi * pi * 0.125 / 8.0)));
}
