// The UV background: the power law switched on at z_reion or scaled by a J_21(z) table,
// TREECOOL-layout and spectrum tables read, interpolated and rejected with one-line messages.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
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

namespace {

// A spectrum table from power laws J_21 (nu/nu_L)^-alpha at each redshift, nu/nu_L from 0.9 to
// 1e6 (so that the part of the integrals beyond it is below 1e-8) at 40 rows per decade; J
// written to 13 digits.
std::string power_law_spectrum(const std::vector<double>& z, const std::vector<double>& j21,
                               const std::vector<double>& alpha) {
  std::string text = fmt::format("# nu/nu_L and J_nu at each z\nz {}\n", fmt::join(z, " "));
  for (int i = 0; i <= 242; ++i) {
    const double x = 0.9 * std::pow(10.0, i * (6.0 - std::log10(0.9)) / 242.0);
    text.append(fmt::format("{:.12e}", x));
    for (std::size_t k = 0; k < z.size(); ++k)
      text.append(fmt::format(" {:.12e}", j21[k] * std::pow(x, -alpha[k])));
    text.append("\n");
  }
  return text;
}

double largest_difference(const PhotoRates& a, const PhotoRates& b) {
  double worst = 0.0;
  const double x[6] = {a.gamma_HI, a.gamma_HeI, a.gamma_HeII, a.heat_HI, a.heat_HeI, a.heat_HeII};
  const double y[6] = {b.gamma_HI, b.gamma_HeI, b.gamma_HeII, b.heat_HI, b.heat_HeI, b.heat_HeII};
  for (int i = 0; i < 6; ++i) worst = std::max(worst, std::abs(x[i] / y[i] - 1.0));
  return worst;
}

std::string spectrum_error(std::string_view text) {
  try {
    read_spectrum(write_file(text, "spectrum"), CrossSections::osterbrock);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("spectrum table written from power laws reproduces their rates") {
  const std::vector<double> z{0.0, 1.0, 3.0}, j21{1.0, 0.3, 2.0}, alpha{1.0, 1.5, 0.5};
  for (const CrossSections set : {CrossSections::osterbrock, CrossSections::verner}) {
    const auto rows = read_spectrum(write_file(power_law_spectrum(z, j21, alpha), "spec"), set);
    REQUIRE(rows.size() == 3);
    for (std::size_t k = 0; k < z.size(); ++k) {
      CHECK(rows[k].log1pz == doctest::Approx(std::log10(1.0 + z[k])));
      const double d =
          largest_difference(rows[k].rates, power_law_photo_rates(j21[k], alpha[k], set));
      MESSAGE("alpha = ", alpha[k], ": largest relative difference of the six rates ", d);
      // Quadrature to 1e-10 per segment; J cut at 1e6 nu_L: the He I heating integrand (in
      // ln nu) falls as nu^-(alpha + 1.05) (Osterbrock's sigma ~ nu^-2.05), so for alpha = 0.5
      // the part beyond 1e6 nu_L is about 3 (1e6 / 1.81)^-1.55 / 1.55 = 2.5e-9 of it (the
      // factor 3: the integrand at threshold against its mean); the others fall faster.
      // (With the table cut at 1e4 nu_L that part is 4.9e-6, measured.)
      CHECK(d < 1e-8);
    }
  }
  // Between redshifts, the rates are interpolated as for a TREECOOL table.
  const UVBackground uvb = UVBackground::table(read_spectrum(
      write_file(power_law_spectrum(z, j21, alpha), "spec"), CrossSections::osterbrock));
  CHECK(uvb.rates(3.0).gamma_HI ==
        doctest::Approx(power_law_photo_rates(2.0, 0.5, CrossSections::osterbrock).gamma_HI)
            .epsilon(1e-6));
  CHECK_FALSE(uvb.rates(3.5).any());  // off above the last redshift
}

TEST_CASE("J_21 history: the power law scaled by J_21(z)") {
  const auto rows = read_j21_history(write_file("# z J21\n0 1\n2 0.5\n6 0\n", "j21"), 1.0,
                                     CrossSections::osterbrock);
  REQUIRE(rows.size() == 3);
  const PhotoRates unit = power_law_photo_rates(1.0, 1.0, CrossSections::osterbrock);
  CHECK(rows[1].rates.gamma_HI == doctest::Approx(0.5 * unit.gamma_HI).epsilon(1e-14));
  const UVBackground uvb = UVBackground::table(rows);
  const double w = std::log10(2.0) / std::log10(3.0);  // z = 1 between the rows at 0 and 2
  CHECK(uvb.rates(1.0).heat_HeI ==
        doctest::Approx(std::pow(0.5, w) * unit.heat_HeI).epsilon(1e-12));
  CHECK(uvb.rates(4.0).gamma_HI > 0.0);  // linear towards J_21 = 0 at z = 6
  CHECK_FALSE(uvb.rates(6.5).any());
}

TEST_CASE("spectrum table and J_21 history: bad files give one-line errors") {
  std::string missing;
  try {
    read_spectrum("/nonexistent/spectrum.txt", CrossSections::osterbrock);
  } catch (const InputError& e) {
    missing = e.what();
  }
  check_message(missing, {"/nonexistent/spectrum.txt", "No such file"});
  check_message(spectrum_error("0.5 1 1\n2 1 1\n"), {":1:", "the word z"});
  check_message(spectrum_error("z 0\n0.5 1\n2 1\n"), {":1:", "1 redshifts", "at least 2"});
  check_message(spectrum_error("z 1 0.5\n0.5 1 1\n2 1 1\n"),
                {":1:", "column 3 (z) = 0.5", "must increase"});
  check_message(spectrum_error("z 0 -1\n0.5 1 1\n2 1 1\n"), {"column 3 (z) = -1", ">= 0"});
  check_message(spectrum_error("z 0 1\n0.5 1 1\n2 1 1\n1.5 1 1\n"),
                {":4:", "column 1 (nu/nu_L) = 1.5", "must increase", "previous 2"});
  check_message(spectrum_error("z 0 1\n1.2 1 1\n2 1 1\n"), {":2:", "first frequency", "<= 1"});
  check_message(spectrum_error("z 0 1\n0.5 1 1\n2 1 -3e-2\n"),
                {":3:", "column 3 (J_nu at z = 1) = -3e-2", ">= 0"});
  check_message(spectrum_error("z 0 1\n0.5 1 1\n2 1 nan\n"), {":3:", "finite number"});
  check_message(spectrum_error("z 0 1\n0.5 1 1\n2 1\n"), {":3:", "2 columns"});
  check_message(spectrum_error("z 0 1\n0.5 1 1\n"), {"1 frequency rows", "at least 2"});
  std::string history;
  try {
    read_j21_history(write_file("0 1\n2 -1\n", "j21"), 1.0, CrossSections::osterbrock);
  } catch (const InputError& e) {
    history = e.what();
  }
  check_message(history, {":2:", "column 2 (J_21) = -1", ">= 0"});
  try {
    history.clear();
    read_j21_history(write_file("2 1\n1 1\n", "j21"), 1.0, CrossSections::osterbrock);
  } catch (const InputError& e) {
    history = e.what();
  }
  check_message(history, {":2:", "column 1 (z) = 1", "must increase"});
}
