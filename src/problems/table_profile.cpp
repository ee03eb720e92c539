#include "onion/problems/table_profile.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"

namespace onion::problems {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t n_columns = 4;
using Row = std::array<double, n_columns>;

// fopen rather than a stream: it reliably leaves the reason for a failure in errno.
std::string read_file(const fs::path& file) {
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr)
    throw InputError(
        fmt::format("cannot open profile table '{}': {}", file.string(), std::strerror(errno)));
  std::string text;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) text.append(buffer.data(), n);
  const bool failed =
      std::ferror(f) != 0;  // e.g. EISDIR: a directory opens fine but cannot be read
  const int error = errno;
  std::fclose(f);
  if (failed)
    throw InputError(
        fmt::format("cannot read profile table '{}': {}", file.string(), std::strerror(error)));
  return text;
}

// The fields of one line, with the comment removed; commas count as whitespace.
std::vector<std::string_view> split_fields(std::string_view line) {
  line = line.substr(0, line.find('#'));
  const auto is_separator = [](char c) {
    return c == ',' || std::isspace(static_cast<unsigned char>(c)) != 0;
  };
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

std::optional<double> parse_number(std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

class RowParser {
 public:
  RowParser(const fs::path& file, bool energy_is_temperature)
      : file_(file.string()), names_{"r", "rho", "v", energy_is_temperature ? "T" : "u"} {}

  Row parse(std::string_view line_text, std::size_t line, const ProfileTable& so_far) const {
    const std::vector<std::string_view> fields = split_fields(line_text);
    if (fields.size() != n_columns)
      fail(line, fmt::format("expected {} numbers, found {}", n_columns, fields.size()));
    Row row{};
    for (std::size_t c = 0; c < n_columns; ++c) {
      const std::optional<double> value = parse_number(fields[c]);
      if (!value)
        fail(line,
             fmt::format("column {} ({}) = '{}' is not a number", c + 1, names_[c], fields[c]));
      row[c] = *value;
      if (!std::isfinite(row[c])) fail_column(line, row, c, "must be finite");
    }
    if (!(row[0] >= 0.0)) fail_column(line, row, 0, "must be >= 0");
    if (!(row[1] > 0.0)) fail_column(line, row, 1, "must be > 0");
    if (!(row[3] >= 0.0)) fail_column(line, row, 3, "must be >= 0");
    if (!so_far.r.empty() && !(row[0] > so_far.r.back()))
      fail(line,
           fmt::format("r = {} is not larger than the previous r = {}", row[0], so_far.r.back()));
    return row;
  }

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", file_, line, what));
  }

 private:
  [[noreturn]] void fail_column(std::size_t line, const Row& row, std::size_t c,
                                const char* rule) const {
    fail(line, fmt::format("column {} ({}) = {}: {}", c + 1, names_[c], row[c], rule));
  }

  std::string file_;
  std::array<const char*, n_columns> names_;
};

// The segment [x[k], x[k+1]] of an increasing x that holds `at`; the end segments extend
// outwards, so rounding just outside the table still finds one.
std::size_t segment_of(const std::vector<double>& x, double at) {
  const auto above = std::upper_bound(x.begin() + 1, x.end() - 1, at);
  return static_cast<std::size_t>(above - x.begin()) - 1;
}

// Gas mass inside radius r for the table's density, piecewise linear in r.
class EnclosedMass {
 public:
  explicit EnclosedMass(const ProfileTable& table) : table_(table), at_point_(table.r.size(), 0.0) {
    for (std::size_t k = 0; k + 1 < table.r.size(); ++k)
      at_point_[k + 1] = at_point_[k] + segment_mass(k, table.r[k + 1] - table.r[k]);
  }

  [[nodiscard]] double total() const { return at_point_.back(); }

  [[nodiscard]] double mass_within(double r) const {
    const std::size_t k = segment_of(table_.r, r);
    return at_point_[k] + segment_mass(k, r - table_.r[k]);
  }

  // Inverts the mass within one table segment by bisection: robust, and only called a few
  // times per shell.
  [[nodiscard]] double radius_enclosing(double mass) const {
    const std::size_t k = segment_of(at_point_, mass);
    const double wanted = mass - at_point_[k];
    double lo = 0.0;
    double hi = table_.r[k + 1] - table_.r[k];
    for (double mid = 0.5 * (lo + hi); mid > lo && mid < hi; mid = 0.5 * (lo + hi))
      (segment_mass(k, mid) < wanted ? lo : hi) = mid;
    return table_.r[k] + 0.5 * (lo + hi);
  }

 private:
  // Mass between r[k] and r[k] + d, integrated in the offset from r[k] rather than as a
  // difference of cubes, which would lose digits for thin segments at large radius.
  [[nodiscard]] double segment_mass(std::size_t k, double d) const {
    const double a = table_.r[k];
    const double rho_a = table_.rho[k];
    const double slope = (table_.rho[k + 1] - rho_a) / (table_.r[k + 1] - a);
    return 4.0 * pi * d *
           (rho_a * a * a + d * (2.0 * a * rho_a + slope * a * a) / 2.0 +
            d * d * (rho_a + 2.0 * a * slope) / 3.0 + slope * d * d * d / 4.0);
  }

  const ProfileTable& table_;
  std::vector<double> at_point_;  // mass inside table.r[k]
};

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  const std::size_t k = segment_of(x, at);
  return y[k] + (y[k + 1] - y[k]) * (at - x[k]) / (x[k + 1] - x[k]);
}

// r1^3 - r0^3 factored, for the same reason as segment_mass.
double shell_volume(double r0, double r1) {
  return 4.0 / 3.0 * pi * (r1 - r0) * (r1 * r1 + r1 * r0 + r0 * r0);
}

void check_table_shape(const ProfileTable& table, std::size_t n_shells) {
  const std::size_t n = table.r.size();
  if (table.rho.size() != n || table.v.size() != n || table.e.size() != n)
    throw std::invalid_argument("profile table: columns differ in length");
  if (n < 2) throw std::invalid_argument("profile table: fewer than 2 rows");
  if (n_shells == 0) throw std::invalid_argument("profile table: no shells requested");
}

}  // namespace

ProfileTable read_profile_table(const fs::path& file, bool energy_is_temperature) {
  const std::string text = read_file(file);
  const RowParser parser(file, energy_is_temperature);
  ProfileTable table;
  std::size_t line = 0;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line_text = std::string_view(text).substr(start, end - start);
    start = end + 1;
    ++line;
    if (split_fields(line_text).empty()) continue;
    const Row row = parser.parse(line_text, line, table);
    table.r.push_back(row[0]);
    table.rho.push_back(row[1]);
    table.v.push_back(row[2]);
    table.e.push_back(row[3]);
  }
  if (table.r.size() < 2)
    throw InputError(
        fmt::format("{}: need at least 2 rows, found {}", file.string(), table.r.size()));
  return table;
}

void shells_from_table(const ProfileTable& table, std::size_t n_shells, bool energy_is_temperature,
                       double mu, double gamma, const Units& units, GasState& gas,
                       ZoneSpacing spacing, double ratio) {
  check_table_shape(table, n_shells);
  const EnclosedMass enclosed(table);
  const double n = static_cast<double>(n_shells);
  const double dm = enclosed.total() / n;
  const double u_per_e = energy_is_temperature ? cgs::k_B / ((gamma - 1.0) * mu * cgs::m_p) /
                                                     units.specific_energy_cgs()
                                               : 1.0;

  const bool equal_mass = spacing == ZoneSpacing::equal_mass;
  gas.resize(n_shells);
  if (equal_mass) {
    gas.r.front() = table.r.front();
    gas.r.back() = table.r.back();
    for (std::size_t i = 1; i < n_shells; ++i)
      gas.r[i] = enclosed.radius_enclosing(enclosed.total() * static_cast<double>(i) / n);
  } else {
    gas.r = uniform_sphere_edges(spacing, table.r.front(), table.r.back(), n_shells, ratio);
  }
  for (std::size_t i = 0; i <= n_shells; ++i) gas.v[i] = interpolate(table.r, table.v, gas.r[i]);
  for (std::size_t i = 0; i < n_shells; ++i) {
    const double m0 = equal_mass ? 0.0 : enclosed.mass_within(gas.r[i]);
    const double m1 = equal_mass ? 0.0 : enclosed.mass_within(gas.r[i + 1]);
    gas.dm[i] = equal_mass ? dm : m1 - m0;
    gas.rho[i] = gas.dm[i] / shell_volume(gas.r[i], gas.r[i + 1]);
    const double r_mid = enclosed.radius_enclosing(
        equal_mass ? enclosed.total() * (static_cast<double>(i) + 0.5) / n : 0.5 * (m0 + m1));
    gas.u[i] = u_per_e * interpolate(table.r, table.e, r_mid);
  }
}

}  // namespace onion::problems
