#include <doctest/doctest.h>

#include <limits>

#include "onion/boundary/inner_wall.hpp"

using onion::boundary::freeze_flag;

namespace {
constexpr double never =
    std::numeric_limits<double>::infinity();  // t_cool of gas that does not cool
}

TEST_CASE("freezing flag: set once t_cool < c_f t_dyn") {
  for (const bool lapse : {false, true}) {
    CHECK(freeze_flag(false, 2e4, 0.009, 1.0, 0.01, lapse));
    CHECK_FALSE(freeze_flag(false, 2e4, 0.011, 1.0, 0.01, lapse));
    CHECK_FALSE(freeze_flag(false, 5e3, never, 1.0, 0.01, lapse));
  }
}

TEST_CASE("freezing flag: design.md's reading keeps it whatever the gas does next") {
  CHECK(freeze_flag(true, 1e9, 1e3, 1.0, 0.01, false));  // shocked hot after the flag
  CHECK(freeze_flag(true, 1e4, never, 1.0, 0.01, false));
}

TEST_CASE("freezing flag: with lapse, hot gas cooling slower than its dynamical time loses it") {
  CHECK_FALSE(freeze_flag(true, 1e9, 1e3, 1.0, 0.01, true));
  CHECK_FALSE(freeze_flag(true, 1.2e4, never, 1.0, 0.01, true));  // heated, at the threshold
  // Still cooling fast, or slower but within t_dyn: kept.
  CHECK(freeze_flag(true, 1e6, 0.5, 1.0, 0.01, true));
  // Cold gas at the 1e4 K edge (t_cool infinite) keeps it, so cooled gas still freezes.
  CHECK(freeze_flag(true, 1.19e4, never, 1.0, 0.01, true));
  CHECK(freeze_flag(true, 1e4, never, 1.0, 0.01, true));
}
