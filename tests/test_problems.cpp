// The problems (problems/): each registered once, with its own section in the key registry, and
// the questions a run asks of them answered by the problem, not by comparing its name.
#include <doctest/doctest.h>

#include <cmath>
#include <set>
#include <string>

#include "onion/core/error.hpp"
#include "onion/input/options.hpp"
#include "onion/problems/noh.hpp"
#include "onion/problems/peak.hpp"
#include "onion/problems/problem.hpp"
#include "onion/problems/sedov.hpp"
#include "onion/problems/tophat.hpp"
#include "onion/setup/config.hpp"

using namespace onion;

TEST_CASE("every problem is a choice of [initial] profile and owns a section of its name") {
  const KeySpec* profile = find_key("initial", "profile");
  REQUIRE(profile);
  CHECK(profile->allowed.choices == problems::names());
  std::set<std::string_view> seen;
  for (const problems::Problem* p : problems::registry()) {
    CHECK(seen.insert(p->name()).second);
    const auto keys = p->keys();
    REQUIRE_FALSE(keys.empty());
    for (const KeySpec& key : keys) {
      CHECK(key.section == p->name());
      CHECK(find_key(key.section, key.name) == find_key(p->name(), key.name));
    }
  }
  CHECK(seen.size() == 7);
}

TEST_CASE("a problem's inputs: defaults until set, copied with the Options, each its own") {
  Options a;
  CHECK(a.problem<problems::TophatOptions>().delta_i == 0.3);
  a.problem<problems::TophatOptions>().delta_i = 0.5;
  const Options b = a;
  a.problem<problems::TophatOptions>().delta_i = 0.7;
  CHECK(b.problem<problems::TophatOptions>().delta_i == 0.5);
  CHECK(b.problem<problems::PeakOptions>().filter_mass == 1e12);
  // Set through the key registry, read back through the struct, and the other way round.
  find_key("tophat", "radius")->set(a, KeyValue{2.5});
  CHECK(a.problem<problems::TophatOptions>().radius == 2.5);
  a.problem<problems::PeakOptions>().nu = 3.0;
  CHECK(std::get<double>(find_key("peak", "nu")->get(a)) == 3.0);
  CHECK(std::get<double>(find_key("peak", "nu")->default_value()) == 2.0);
}

TEST_CASE("clock, wall and units come from the problem") {
  Options o;
  for (const problems::Problem* p : problems::registry()) {
    o.initial.profile = std::string(p->name());
    CHECK(problems::has_redshift(o) == (p->name() == "peak"));
    CHECK(p->has_own_wall() == (p->name() == "peak"));
    CHECK(p->cosmic_mass_g(o).has_value() == (p->name() == "peak"));
  }
  o.initial.profile = "tophat";
  o.boundary.r_min = 0.25;
  CHECK(problems::wall_radius(o) == 0.25);
  // The peak's wall is 0.99 of the initial outer radius of the innermost of its shells (§4.2):
  // inside that shell's own radius, and above zero.
  Options peak;
  peak.initial.profile = "peak";
  peak.initial.n_shells = 100;
  const double wall = problems::wall_radius(peak);
  const State s = problems::initial_state(peak);
  CHECK(wall > 0.0);
  CHECK(s.gas.r.front() == wall);
  CHECK(wall < s.gas.r[1]);
  // A problem without a mass unit of its own refuses [units] system = "cosmic" in one line.
  o.units.system = UnitSystem::cosmic;
  o.boundary.r_min = 0.0;
  CHECK_THROWS_AS(validate_options(o), InputError);
}

TEST_CASE("zone spacings: equal masses, equal widths, widths in a constant ratio") {
  using problems::ZoneSpacing;
  const double r_in = 0.5, r_out = 2.0;
  const std::size_t n = 20;
  const auto mass = problems::uniform_sphere_edges(ZoneSpacing::equal_mass, r_in, r_out, n, 1.0);
  const auto width = problems::uniform_sphere_edges(ZoneSpacing::equal_radius, r_in, r_out, n, 1.0);
  const auto ratio = problems::uniform_sphere_edges(ZoneSpacing::geometric, r_in, r_out, n, 1.1);
  for (const auto* r : {&mass, &width, &ratio}) {
    REQUIRE(r->size() == n + 1);
    CHECK(r->front() == r_in);
    CHECK(r->back() == r_out);
  }
  const double shell = (r_out * r_out * r_out - r_in * r_in * r_in) / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(std::pow(mass[i + 1], 3) - std::pow(mass[i], 3) == doctest::Approx(shell));
    CHECK(width[i + 1] - width[i] == doctest::Approx((r_out - r_in) / static_cast<double>(n)));
    if (i > 0) CHECK((ratio[i + 1] - ratio[i]) / (ratio[i] - ratio[i - 1]) == doctest::Approx(1.1));
  }
  // A ratio of 1 is equal widths.
  const auto one = problems::uniform_sphere_edges(ZoneSpacing::geometric, r_in, r_out, n, 1.0);
  for (std::size_t i = 0; i <= n; ++i) CHECK(one[i] == doctest::Approx(width[i]));
}

TEST_CASE("noh: uniform cold gas falling in, the centre at rest; no gravity, no wall") {
  Options o;
  o.initial.profile = "noh";
  o.initial.n_shells = 50;
  o.run.gravity = false;
  o.problem<problems::NohOptions>().speed = 2.0;
  const State s = problems::initial_state(o);
  REQUIRE(s.gas.zones() == 50);
  CHECK(s.gas.r.front() == 0.0);
  CHECK(s.gas.r.back() == 1.0);
  CHECK(s.gas.v[0] == 0.0);
  for (std::size_t i = 1; i <= 50; ++i) CHECK(s.gas.v[i] == -2.0);
  double mass = 0.0;
  for (std::size_t i = 0; i < 50; ++i) {
    CHECK(s.gas.rho[i] == doctest::Approx(1.0));
    mass += s.gas.dm[i];
  }
  CHECK(mass == doctest::Approx(4.0 * 3.141592653589793 / 3.0));
  o.run.gravity = true;
  CHECK_THROWS_WITH_AS(validate_options(o),
                       doctest::Contains("profile = \"noh\" is a test without gravity"),
                       InputError);
  o.run.gravity = false;
  o.boundary.r_min = 0.1;
  CHECK_THROWS_WITH_AS(validate_options(o), doctest::Contains("[boundary] r_min = 0.1 must be 0"),
                       InputError);
}

TEST_CASE("sedov: E as heat in the innermost zones, by mass; bad sizes refused") {
  Options o;
  o.initial.profile = "sedov";
  o.initial.n_shells = 40;
  o.run.gravity = false;
  auto& so = o.problem<problems::SedovOptions>();
  so.zones = 3;
  auto heat = [](const State& s, std::size_t zones) {
    double e = 0.0;
    for (std::size_t i = 0; i < zones; ++i) e += s.gas.dm[i] * s.gas.u[i];
    return e;
  };
  State s = problems::initial_state(o);
  const double heated_mass = s.gas.dm[0] + s.gas.dm[1] + s.gas.dm[2];
  CHECK(heat(s, 3) == doctest::Approx(1.0 + 1e-10 * heated_mass).epsilon(1e-14));
  CHECK(s.gas.u[0] == doctest::Approx(s.gas.u[2]));
  CHECK(s.gas.u[3] == 1e-10);
  so.radius = 0.15;  // zones of width 0.03: five inside
  s = problems::initial_state(o);
  CHECK(s.gas.u[4] > 1.0);
  CHECK(s.gas.u[5] == 1e-10);
  CHECK(heat(s, 5) == doctest::Approx(1.0).epsilon(1e-9));
  so.radius = 0.0;
  so.zones = 41;
  CHECK_THROWS_WITH_AS(
      validate_options(o),
      doctest::Contains("[sedov] zones = 41 must be at most [initial] n_shells = 40"), InputError);
  so.zones = 1;
  so.radius = 1.2;
  CHECK_THROWS_WITH_AS(validate_options(o),
                       doctest::Contains("[sedov] radius = 1.2 must be < r_outer"), InputError);
  so.radius = 0.0;
  o.run.gravity = true;
  CHECK_THROWS_WITH_AS(validate_options(o),
                       doctest::Contains("profile = \"sedov\" is a test without gravity"),
                       InputError);
}
