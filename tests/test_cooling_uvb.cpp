// The UV background: the power law switched on at z_reion, TREECOOL-layout tables read,
// interpolated and rejected with one-line messages.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <doctest/doctest.h>
#include <unistd.h>

#include "onion/cooling/uv_background.hpp"
#include "onion/core/error.hpp"

using namespace onion;
using namespace onion::cooling;
namespace fs = std::filesystem;

namespace {

// One folder per process, removed at exit, so that parallel runs do not share files.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("onion-test-uvb-" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

fs::path write_file(std::string_view text, const std::string& name) {
  static const Scratch scratch;
  static int count = 0;
  const fs::path file = scratch.dir / (std::to_string(count++) + "-" + name);
  std::ofstream(file) << text;
  return file;
}

std::string read_error(std::string_view text) {
  try {
    read_treecool(write_file(text, "TREECOOL"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void check_message(const std::string& message, std::initializer_list<std::string_view> parts) {
  CHECK_MESSAGE(!message.empty(), "no InputError was thrown");
  CHECK_MESSAGE(message.find('\n') == std::string::npos, message);
  for (const std::string_view part : parts)
    CHECK_MESSAGE(message.find(part) != std::string::npos, message, "\n  lacks: ", part);
}

constexpr std::string_view table_text = R"(# log10(1+z) G_HI G_HeI G_HeII q_HI q_HeI q_HeII
0.0   1e-13 1e-13 1e-15 1e-24 2e-24 3e-26
0.5   4e-12 2e-12 1e-14 4e-23 3e-23 2e-25

0.8   1e-12 1e-12 0     1e-23 1e-23 0
)";

}  // namespace

TEST_CASE("no background: zero everywhere") {
  const UVBackground none;
  CHECK_FALSE(none.enabled());
  CHECK_FALSE(none.rates(0.0).any());
  CHECK_FALSE(none.rates(3.0).any());
}

TEST_CASE("power law: constant below z_reion, zero above") {
  const UVBackground uvb = UVBackground::power_law(1.0, 1.0, 6.0, CrossSections::osterbrock);
  CHECK(uvb.enabled());
  CHECK_FALSE(uvb.varies_below_z_off());
  CHECK(uvb.z_off() == 6.0);
  const PhotoRates r = uvb.rates(0.0);
  CHECK(r.gamma_HI > 0.0);
  CHECK(uvb.rates(5.99) == r);
  CHECK(uvb.rates(6.0) == r);
  CHECK_FALSE(uvb.rates(6.01).any());
}

TEST_CASE("TREECOOL table: rows, comments, interpolation in log10(1+z)") {
  const auto rows = read_treecool(write_file(table_text, "TREECOOL"));
  REQUIRE(rows.size() == 3);
  CHECK(rows[1].log1pz == 0.5);
  CHECK(rows[1].rates.gamma_HI == 4e-12);
  CHECK(rows[2].rates.heat_HeI == 1e-23);
  const UVBackground uvb = UVBackground::table(rows);
  CHECK(uvb.varies_below_z_off());
  CHECK(uvb.z_off() == doctest::Approx(std::pow(10.0, 0.8) - 1.0));
  // At a row exactly; below the first row the first row holds; above the last, nothing.
  CHECK(uvb.rates(std::pow(10.0, 0.5) - 1.0).gamma_HI == doctest::Approx(4e-12).epsilon(1e-12));
  CHECK(uvb.rates(0.0) == rows[0].rates);
  CHECK(uvb.rates(-0.5) == rows[0].rates);
  CHECK_FALSE(uvb.rates(std::pow(10.0, 0.81) - 1.0).any());
  // Halfway in log10(1+z): geometric mean where both rows are positive, arithmetic where one
  // is zero.
  const PhotoRates mid = uvb.rates(std::pow(10.0, 0.25) - 1.0);
  CHECK(mid.gamma_HI == doctest::Approx(std::sqrt(1e-13 * 4e-12)).epsilon(1e-12));
  CHECK(mid.heat_HeII == doctest::Approx(std::sqrt(3e-26 * 2e-25)).epsilon(1e-12));
  const PhotoRates upper = uvb.rates(std::pow(10.0, 0.65) - 1.0);
  CHECK(upper.gamma_HeII == doctest::Approx(0.5 * 1e-14).epsilon(1e-12));
}

TEST_CASE("TREECOOL table: bad files give one-line errors naming file, line and value") {
  check_message(read_error("0 1 2 3 4 5 6\n0.1 1 2 3 4 5\n"),
                {"TREECOOL:2:", "6 columns", "has 7"});
  check_message(read_error("0 1 2 3 4 5 6\n0.1 1 -2e-14 3 4 5 6\n"),
                {"TREECOOL:2:", "column 3 (Gamma_HeI) = -2e-14", "must be >= 0"});
  check_message(read_error("0 1 2 3 4 5 6\n0.1 1 2 x 4 5 6\n"),
                {"TREECOOL:2:", "column 4 (Gamma_HeII) = x", "finite number"});
  check_message(read_error("0 1 2 3 4 5 6\n0.1 1 2 nan 4 5 6\n"), {"column 4", "finite"});
  check_message(read_error("0.2 1 2 3 4 5 6\n0.1 1 2 3 4 5 6\n"),
                {"TREECOOL:2:", "column 1 (log10(1+z)) = 0.1", "must increase"});
  check_message(read_error("# only a comment\n0 1 2 3 4 5 6\n"),
                {"TREECOOL", "1 rows", "at least 2"});
  try {
    read_treecool("/nonexistent/TREECOOL");
    FAIL("no error for a missing file");
  } catch (const InputError& e) {
    check_message(e.what(), {"cannot open", "/nonexistent/TREECOOL", "No such file"});
  }
  try {
    read_treecool(fs::temp_directory_path());
    FAIL("no error for a directory");
  } catch (const InputError& e) {
    check_message(e.what(), {"cannot read", "directory"});
  }
}
