// The problems (problems/): each registered once, with its own section in the key registry, and
// the questions a run asks of them answered by the problem, not by comparing its name.
#include <doctest/doctest.h>

#include <set>
#include <string>

#include "onion/core/error.hpp"
#include "onion/input/options.hpp"
#include "onion/problems/peak.hpp"
#include "onion/problems/problem.hpp"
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
  CHECK(seen.size() == 5);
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
