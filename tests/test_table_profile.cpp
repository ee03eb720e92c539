#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/core/state.hpp"
#include "onion/core/units.hpp"
#include "onion/problems/table_profile.hpp"

using namespace onion;
using namespace onion::problems;
namespace fs = std::filesystem;

namespace {

fs::path write_table(const std::string& text) {
  const fs::path dir = fs::path(ONION_BINARY_DIR) / "test-output" / "table_profile";
  fs::create_directories(dir);
  const fs::path file = dir / "profile.txt";
  std::ofstream(file) << text;
  return file;
}

// The message of the InputError that reading `text` raises, with the file name cut off.
std::string error_after_file_name(const std::string& text, bool energy_is_temperature = false) {
  const fs::path file = write_table(text);
  try {
    read_profile_table(file, energy_is_temperature);
  } catch (const InputError& e) {
    const std::string message = e.what();
    REQUIRE(message.rfind(file.string(), 0) == 0);
    return message.substr(file.string().size());
  }
  return "no error";
}

const Units code_units = Units::from_cgs(cgs::kpc, 1e10 * cgs::M_sun);

}  // namespace

TEST_CASE("comments, blank lines, commas and CRLF are accepted") {
  const fs::path file = write_table(
      "# r rho v u\n"
      "\n"
      "0, 2.0, 0, 1   # centre\r\n"
      "   0.5\t2.0 ,-0.5, 2e0\n"
      "1 2 -1 3");
  const ProfileTable t = read_profile_table(file, false);
  CHECK(t.r == std::vector<double>{0.0, 0.5, 1.0});
  CHECK(t.rho == std::vector<double>{2.0, 2.0, 2.0});
  CHECK(t.v == std::vector<double>{0.0, -0.5, -1.0});
  CHECK(t.e == std::vector<double>{1.0, 2.0, 3.0});
}

TEST_CASE("every malformed table is reported on one line") {
  const std::string good = "0 1 0 1\n0.6 1 0 1\n";
  CHECK(error_after_file_name(good + "1 1 0\n") == ":3: expected 4 numbers, found 3");
  CHECK(error_after_file_name(good + "1 1 0 1 5\n") == ":3: expected 4 numbers, found 5");
  CHECK(error_after_file_name(good + "1 -1 0 1\n") == ":3: column 2 (rho) = -1: must be > 0");
  CHECK(error_after_file_name(good + "1 0 0 1\n") == ":3: column 2 (rho) = 0: must be > 0");
  CHECK(error_after_file_name(good + "0.5 1 0 1\n") ==
        ":3: r = 0.5 is not larger than the previous r = 0.6");
  CHECK(error_after_file_name(good + "0.6 1 0 1\n") ==
        ":3: r = 0.6 is not larger than the previous r = 0.6");
  CHECK(error_after_file_name("-0.1 1 0 1\n" + good) == ":1: column 1 (r) = -0.1: must be >= 0");
  CHECK(error_after_file_name(good + "1 1 0 -2\n") == ":3: column 4 (u) = -2: must be >= 0");
  CHECK(error_after_file_name(good + "1 1 0 -2\n", true) == ":3: column 4 (T) = -2: must be >= 0");
  CHECK(error_after_file_name(good + "1 1 inf 1\n") == ":3: column 3 (v) = inf: must be finite");
  CHECK(error_after_file_name(good + "1 nan 0 1\n") == ":3: column 2 (rho) = nan: must be finite");
  CHECK(error_after_file_name(good + "1 1 0 1x\n") == ":3: column 4 (u) = '1x' is not a number");
  CHECK(error_after_file_name("r rho v u\n" + good) == ":1: column 1 (r) = 'r' is not a number");
  CHECK(error_after_file_name("# only one row\n0 1 0 1\n") == ": need at least 2 rows, found 1");
}

TEST_CASE("a missing table is reported with its name and the reason") {
  CHECK_THROWS_WITH_AS(read_profile_table("no/such/profile.txt", false),
                       "cannot open profile table 'no/such/profile.txt': No such file or directory",
                       InputError);
  const fs::path dir = write_table("").parent_path();
  CHECK_THROWS_WITH_AS(read_profile_table(dir, false),
                       ("cannot read profile table '" + dir.string() + "': Is a directory").c_str(),
                       InputError);
}

TEST_CASE("a uniform sphere gives equal-mass shells at the cube-root radii") {
  const ProfileTable t{{0.0, 0.5, 1.0}, {2.0, 2.0, 2.0}, {0.0, -0.5, -1.0}, {1.0, 2.0, 3.0}};
  const std::size_t n = 8;
  GasState gas;
  shells_from_table(t, n, false, 0.6, 5.0 / 3.0, code_units, gas);
  REQUIRE(gas.edges() == n + 1);
  REQUIRE(gas.zones() == n);
  const double dm = 4.0 / 3.0 * pi * 2.0 / static_cast<double>(n);
  for (std::size_t i = 0; i <= n; ++i) {
    const double r = std::cbrt(static_cast<double>(i) / static_cast<double>(n));
    CHECK(gas.r[i] == doctest::Approx(r).epsilon(1e-14));
    CHECK(gas.v[i] == doctest::Approx(-r).epsilon(1e-14));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double r_mid = std::cbrt((static_cast<double>(i) + 0.5) / static_cast<double>(n));
    CHECK(gas.dm[i] == doctest::Approx(dm).epsilon(1e-14));
    CHECK(gas.rho[i] == doctest::Approx(2.0).epsilon(1e-13));
    CHECK(gas.u[i] == doctest::Approx(1.0 + 2.0 * r_mid).epsilon(1e-14));
  }
}

TEST_CASE("equal widths and geometric widths: each zone's mass that of the table's density") {
  // rho = 1 + r, given at five points so that zones straddle table rows.
  const ProfileTable t{{0.5, 0.8, 1.0, 1.7, 2.0},
                       {1.5, 1.8, 2.0, 2.7, 3.0},
                       {0.0, -0.3, -0.5, -1.2, -1.5},
                       {1.0, 1.0, 1.0, 1.0, 1.0}};
  const auto mass_inside = [](double r) {
    return 4.0 * pi * (r * r * r / 3.0 + r * r * r * r / 4.0);
  };
  const std::size_t n = 6;
  for (const ZoneSpacing spacing : {ZoneSpacing::equal_radius, ZoneSpacing::geometric}) {
    CAPTURE(zone_spacing_names[spacing]);
    GasState gas;
    shells_from_table(t, n, false, 0.6, 5.0 / 3.0, code_units, gas, spacing, 1.2);
    CHECK(gas.r.front() == 0.5);
    CHECK(gas.r.back() == 2.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double width = gas.r[i + 1] - gas.r[i];
      if (spacing == ZoneSpacing::equal_radius) CHECK(width == doctest::Approx(0.25));
      if (spacing == ZoneSpacing::geometric && i > 0)
        CHECK(width / (gas.r[i] - gas.r[i - 1]) == doctest::Approx(1.2));
      CHECK(gas.dm[i] ==
            doctest::Approx(mass_inside(gas.r[i + 1]) - mass_inside(gas.r[i])).epsilon(1e-13));
    }
    for (std::size_t i = 0; i <= n; ++i) CHECK(gas.v[i] == doctest::Approx(0.5 - gas.r[i]));
  }
}

TEST_CASE("an inner wall and a density gradient keep the shells at equal mass") {
  // rho = 1 + r, given at five points so that shells straddle table rows.
  const ProfileTable t{{0.5, 0.8, 1.0, 1.7, 2.0},
                       {1.5, 1.8, 2.0, 2.7, 3.0},
                       {0.0, 0.0, 0.0, 0.0, 0.0},
                       {1.0, 1.0, 1.0, 1.0, 1.0}};
  const auto mass_inside = [](double r) {
    return 4.0 * pi * (r * r * r / 3.0 + r * r * r * r / 4.0);
  };
  const std::size_t n = 7;
  GasState gas;
  shells_from_table(t, n, false, 0.6, 5.0 / 3.0, code_units, gas);
  const double total = mass_inside(2.0) - mass_inside(0.5);
  CHECK(gas.r.front() == 0.5);
  CHECK(gas.r.back() == 2.0);
  for (std::size_t i = 0; i <= n; ++i)
    CHECK(mass_inside(gas.r[i]) - mass_inside(0.5) ==
          doctest::Approx(total * static_cast<double>(i) / static_cast<double>(n)).epsilon(1e-13));
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(gas.dm[i] == doctest::Approx(total / static_cast<double>(n)).epsilon(1e-13));
    // The mean density of a zone lies between the densities at its edges.
    CHECK(gas.rho[i] > 1.0 + gas.r[i]);
    CHECK(gas.rho[i] < 1.0 + gas.r[i + 1]);
  }
}

TEST_CASE("a temperature column becomes specific energy in code units") {
  const ProfileTable t{{0.0, 1.0}, {1.0, 1.0}, {0.0, 0.0}, {1e4, 1e4}};
  const double mu = 0.6;
  const double gamma = 5.0 / 3.0;
  GasState gas;
  shells_from_table(t, 3, true, mu, gamma, code_units, gas);
  const double u_cgs = cgs::k_B * 1e4 / ((gamma - 1.0) * mu * cgs::m_p);
  for (const double u : gas.u)
    CHECK(u * code_units.specific_energy_cgs() == doctest::Approx(u_cgs).epsilon(1e-14));
}

TEST_CASE("an inconsistent table or no shells is a programming error") {
  GasState gas;
  const ProfileTable ragged{{0.0, 1.0}, {1.0}, {0.0, 0.0}, {1.0, 1.0}};
  const ProfileTable one_row{{0.0}, {1.0}, {0.0}, {1.0}};
  const ProfileTable good{{0.0, 1.0}, {1.0, 1.0}, {0.0, 0.0}, {1.0, 1.0}};
  CHECK_THROWS_AS(shells_from_table(ragged, 4, false, 0.6, 5.0 / 3.0, code_units, gas),
                  std::invalid_argument);
  CHECK_THROWS_AS(shells_from_table(one_row, 4, false, 0.6, 5.0 / 3.0, code_units, gas),
                  std::invalid_argument);
  CHECK_THROWS_AS(shells_from_table(good, 0, false, 0.6, 5.0 / 3.0, code_units, gas),
                  std::invalid_argument);
}
