// `onion run --wall-limit`: the time formats of sbatch --time, and when a run stops.
#include <chrono>
#include <string>

#include <doctest/doctest.h>

#include "onion/core/error.hpp"
#include "onion/sim/wall_limit.hpp"

using onion::sim::parse_wall_limit;
using onion::sim::WallLimit;

TEST_CASE("the limit is read as sbatch --time reads it") {
  CHECK(parse_wall_limit("90", "--wall-limit") == 90.0 * 60.0);  // minutes
  CHECK(parse_wall_limit("1:30", "--wall-limit") == 90.0);       // minutes:seconds
  CHECK(parse_wall_limit("02:00:05", "--wall-limit") == 7205.0);
  CHECK(parse_wall_limit("1-0", "--wall-limit") == 86400.0);  // days-hours
  CHECK(parse_wall_limit("1-2:03", "--wall-limit") == 86400.0 + 7200.0 + 180.0);
  CHECK(parse_wall_limit("0-00:00:07", "--wall-limit") == 7.0);
  CHECK(parse_wall_limit("100:00:00", "--wall-limit") == 360000.0);  // hours above 24 lead
}

TEST_CASE("anything else is refused, naming the option and the text") {
  for (const char* bad : {"", "1:61:00", "0:60", "1-24", "1h", "1:2:3:4", "-5", "1--2", "1-", ":30",
                          "1.5", "2 ", "1-1:1:1:1"}) {
    CAPTURE(bad);
    const std::string expected = std::string("--wall-limit ") + bad + ": must be a time";
    CHECK_THROWS_WITH_AS((void)parse_wall_limit(bad, "--wall-limit"),
                         doctest::Contains(expected.c_str()), onion::InputError);
  }
  CHECK_THROWS_WITH_AS((void)parse_wall_limit("0:00:00", "--wall-limit"),
                       "--wall-limit 0:00:00: must be longer than 0", onion::InputError);
}

TEST_CASE("a run stops once what is left would not cover its reserve") {
  const auto start = WallLimit::Clock::now();
  const auto at = [&](double seconds) {
    return start + std::chrono::duration_cast<WallLimit::Clock::duration>(
                       std::chrono::duration<double>(seconds));
  };
  CHECK_FALSE(WallLimit().reached(at(1e9), 0));  // no limit
  WallLimit limit(100.0, start, "1:40");
  CHECK(limit.reserve(0) == 1.0);
  CHECK_FALSE(limit.reached(at(98.9), 0));
  CHECK(limit.reached(at(99.0), 0));
  limit.step_took(2.0);
  limit.step_took(0.5);  // the longest step counts
  limit.checkpoint_took(3.0);
  CHECK(limit.reserve(1000) == doctest::Approx(4.0 + 6.0 + 2.0 + 1.0));
  CHECK_FALSE(limit.reached(at(86.9), 1000));
  CHECK(limit.reached(at(87.0), 1000));
}
