// The names of enumerations (core/enum_names.hpp) and the input keys that choose among them
// (input/key_spec.hpp, Section::choice).
#include <stdexcept>
#include <string>

#include <doctest/doctest.h>

#include "onion/core/enum_names.hpp"
#include "onion/problems/peak.hpp"
#include "onion/problems/table.hpp"
#include "onion/problems/tophat.hpp"
#include "onion/setup/config.hpp"

using namespace onion;

namespace {

template <class Enum, std::size_t N>
void check_round_trip(const EnumNames<Enum, N>& names) {
  for (std::size_t k = 0; k < N; ++k) {
    const auto value = static_cast<Enum>(k);
    CHECK(names.find(names[value]) == value);
  }
  CHECK_FALSE(names.find("").has_value());
  CHECK_FALSE(names.find("no such name").has_value());
}

}  // namespace

TEST_CASE("every names table reads each name back to its value") {
  check_round_trip(unit_system_names);
  check_round_trip(outer_boundary_names);
  check_round_trip(centre_rule_names);
  check_round_trip(freezing_names);
  check_round_trip(cooling_method_names);
  check_round_trip(uvb_kind_names);
  check_round_trip(cooling::cross_sections_names);
  check_round_trip(problems::initial_velocity_names);
  check_round_trip(problems::table_energy_names);
  CHECK(freezing_names[Freezing::automatic] == "auto");
  CHECK(uvb_kind_names[UvbKind::power_law] == "powerlaw");
  CHECK(problems::table_energy_names[problems::TableEnergy::temperature] == "T");
}

TEST_CASE("a choice key sets its field from each of its choices and reads it back by name") {
  for (const KeySpec& key : key_registry()) {
    if (key.kind != KeyKind::choice) continue;
    INFO("[", key.section, "] ", key.name);
    for (const std::string_view choice : key.allowed.choices) {
      Options o;
      key.set(o, KeyValue{std::string(choice)});
      CHECK(std::get<std::string>(key.get(o)) == choice);
    }
  }
  Options o;
  find_key("energy", "freezing")->set(o, KeyValue{std::string("off")});
  CHECK(o.energy.freezing == Freezing::off);
  find_key("table", "energy")->set(o, KeyValue{std::string("T")});
  CHECK(o.problem<problems::TableOptions>().energy == problems::TableEnergy::temperature);
}

TEST_CASE("a choice key lists its choices in the enumeration's order unless it names its own") {
  const auto choices = [](std::string_view section, std::string_view name) {
    const auto& c = find_key(section, name)->allowed.choices;
    return std::vector<std::string>(c.begin(), c.end());
  };
  CHECK(choices("cooling", "uvb") ==
        std::vector<std::string>{"none", "powerlaw", "table", "spectrum"});
  CHECK(choices("tophat", "velocity") == std::vector<std::string>{"hubble", "growing"});
  CHECK(choices("peak", "velocity") == std::vector<std::string>{"growing", "hubble"});
}

TEST_CASE("a choice key's set() refuses a name that is none of its choices") {
  Options o;
  CHECK_THROWS_AS(find_key("cooling", "uvb")->set(o, KeyValue{std::string("tabel")}),
                  std::invalid_argument);
  CHECK(o.cooling.uvb == UvbKind::none);
}
