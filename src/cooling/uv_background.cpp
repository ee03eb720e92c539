#include "onion/cooling/uv_background.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "onion/core/error.hpp"

namespace onion::cooling {

namespace {

namespace fs = std::filesystem;

constexpr std::array<const char*, 7> column_names = {
    "log10(1+z)", "Gamma_HI", "Gamma_HeI", "Gamma_HeII", "heat_HI", "heat_HeI", "heat_HeII"};

std::string read_text(const fs::path& file) {
  std::error_code ignored;
  if (fs::is_directory(file, ignored))
    throw InputError(fmt::format("cannot read UV background table '{}': {}", file.string(),
                                 std::strerror(EISDIR)));
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr)
    throw InputError(fmt::format("cannot open UV background table '{}': {}", file.string(),
                                 std::strerror(errno)));
  std::string text;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) text.append(buffer.data(), n);
  const bool failed = std::ferror(f) != 0;
  const int error = errno;
  std::fclose(f);
  if (failed)
    throw InputError(fmt::format("cannot read UV background table '{}': {}", file.string(),
                                 std::strerror(error)));
  return text;
}

std::optional<double> parse_number(std::string_view text) {
  double value = 0.0;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// log10-linear interpolation where both ends are positive, linear otherwise.
double interpolate(double a, double b, double w) {
  if (a > 0.0 && b > 0.0) return a * std::pow(b / a, w);
  return a + w * (b - a);
}

template <class Rates>  // PhotoRates or const PhotoRates
auto& field(Rates& r, std::size_t i) {
  switch (i) {
    case 0:
      return r.gamma_HI;
    case 1:
      return r.gamma_HeI;
    case 2:
      return r.gamma_HeII;
    case 3:
      return r.heat_HI;
    case 4:
      return r.heat_HeI;
    default:
      return r.heat_HeII;
  }
}

// The whitespace-separated fields of each line that has any ('#' starts a comment), with its
// line number; views into `text`.
struct Fields {
  std::size_t line;
  std::vector<std::string_view> fields;
};
std::vector<Fields> split_rows(const std::string& text) {
  std::vector<Fields> out;
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    ++line_number;
    start = end + 1;
    line = line.substr(0, line.find('#'));
    std::vector<std::string_view> fields;
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      const std::size_t s = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i > s) fields.push_back(line.substr(s, i - s));
    }
    if (!fields.empty()) out.push_back({line_number, std::move(fields)});
    if (end == text.size()) break;
  }
  return out;
}

// A finite number, or InputError naming the file, line, column and what it holds.
double finite_field(const std::string& name, std::size_t line, std::size_t column,
                    std::string_view what, std::string_view text) {
  const auto value = parse_number(text);
  if (!value || !std::isfinite(*value))
    throw InputError(fmt::format("{}:{}: column {} ({}) = {}: expected a finite number", name, line,
                                 column, what, text));
  return *value;
}

}  // namespace

std::vector<TreecoolRow> read_treecool(const fs::path& file) {
  const std::string name = file.string();
  const std::string text = read_text(file);
  std::vector<TreecoolRow> rows;
  for (const auto& [line_number, fields] : split_rows(text)) {
    if (fields.size() != column_names.size())
      throw InputError(
          fmt::format("{}:{}: {} columns; a TREECOOL row has 7: log10(1+z), Gamma_HI, Gamma_HeI, "
                      "Gamma_HeII, heat_HI, heat_HeI, heat_HeII",
                      name, line_number, fields.size()));
    TreecoolRow row;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const auto value = parse_number(fields[c]);
      if (!value || !std::isfinite(*value))
        throw InputError(fmt::format("{}:{}: column {} ({}) = {}: expected a finite number", name,
                                     line_number, c + 1, column_names[c], fields[c]));
      if (*value < 0.0)
        throw InputError(fmt::format("{}:{}: column {} ({}) = {}: must be >= 0", name, line_number,
                                     c + 1, column_names[c], fields[c]));
      if (c == 0)
        row.log1pz = *value;
      else
        field(row.rates, c - 1) = *value;
    }
    if (!rows.empty() && !(row.log1pz > rows.back().log1pz))
      throw InputError(fmt::format(
          "{}:{}: column 1 (log10(1+z)) = {}: must increase from row to row (previous {})", name,
          line_number, row.log1pz, rows.back().log1pz));
    rows.push_back(row);
  }
  if (rows.size() < 2)
    throw InputError(
        fmt::format("{}: {} rows; a UV background table needs at least 2", name, rows.size()));
  return rows;
}

std::vector<TreecoolRow> read_spectrum(const fs::path& file, CrossSections set) {
  const std::string name = file.string();
  const std::string text = read_text(file);  // the fields are views into it
  const std::vector<Fields> rows = split_rows(text);
  if (rows.empty() || rows.front().fields.front() != "z")
    throw InputError(fmt::format(
        "{}:{}: a spectrum table starts with a row of the word z and the redshifts, e.g. "
        "'z 0 1 2'",
        name, rows.empty() ? 1 : rows.front().line));
  const Fields& head = rows.front();
  std::vector<double> z;
  for (std::size_t c = 1; c < head.fields.size(); ++c) {
    const double value = finite_field(name, head.line, c + 1, "z", head.fields[c]);
    if (value < 0.0)
      throw InputError(fmt::format("{}:{}: column {} (z) = {}: must be >= 0", name, head.line,
                                   c + 1, head.fields[c]));
    // In log10(1 + z), as the rates are interpolated: redshifts closer than rounding are equal.
    if (!z.empty() && !(std::log10(1.0 + value) > std::log10(1.0 + z.back())))
      throw InputError(
          fmt::format("{}:{}: column {} (z) = {}: must increase from column to "
                      "column (previous {})",
                      name, head.line, c + 1, head.fields[c], z.back()));
    z.push_back(value);
  }
  if (z.size() < 2)
    throw InputError(fmt::format("{}:{}: {} redshifts; a spectrum table needs at least 2", name,
                                 head.line, z.size()));
  std::vector<double> nu;
  std::vector<std::vector<double>> j(z.size());  // j[iz][inu]
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& [line, fields] = rows[r];
    if (fields.size() != z.size() + 1)
      throw InputError(
          fmt::format("{}:{}: {} columns; each row has nu/nu_L and J_nu at each of "
                      "the {} redshifts",
                      name, line, fields.size(), z.size()));
    const double x = finite_field(name, line, 1, "nu/nu_L", fields[0]);
    if (!(x > 0.0))
      throw InputError(
          fmt::format("{}:{}: column 1 (nu/nu_L) = {}: must be > 0", name, line, fields[0]));
    if (!nu.empty() && !(x > nu.back()))
      throw InputError(
          fmt::format("{}:{}: column 1 (nu/nu_L) = {}: must increase from row to "
                      "row (previous {})",
                      name, line, fields[0], nu.back()));
    if (nu.empty() && x > 1.0)
      throw InputError(
          fmt::format("{}:{}: column 1 (nu/nu_L) = {}: the first frequency must be "
                      "<= 1, the H ionization threshold (J_nu is not extrapolated)",
                      name, line, fields[0]));
    nu.push_back(x);
    for (std::size_t c = 0; c < z.size(); ++c) {
      const std::string what = fmt::format("J_nu at z = {}", z[c]);
      const double value = finite_field(name, line, c + 2, what, fields[c + 1]);
      if (value < 0.0)
        throw InputError(fmt::format("{}:{}: column {} ({}) = {}: must be >= 0", name, line, c + 2,
                                     what, fields[c + 1]));
      j[c].push_back(value);
    }
  }
  if (nu.size() < 2)
    throw InputError(
        fmt::format("{}: {} frequency rows; a spectrum table needs at least 2", name, nu.size()));
  std::vector<TreecoolRow> out;
  for (std::size_t c = 0; c < z.size(); ++c) {
    const PhotoRates r = spectrum_photo_rates(nu, j[c], set);
    for (const double v :
         {r.gamma_HI, r.gamma_HeI, r.gamma_HeII, r.heat_HI, r.heat_HeI, r.heat_HeII})
      if (!std::isfinite(v))
        throw InputError(
            fmt::format("{}:{}: column {} (J_nu at z = {}): the photo rates overflow; "
                        "J_nu must be far below 1e300",
                        name, head.line, c + 2, z[c]));
    out.push_back({std::log10(1.0 + z[c]), r});
  }
  return out;
}

std::vector<TreecoolRow> read_j21_history(const fs::path& file, double alpha, CrossSections set) {
  const std::string name = file.string();
  const PhotoRates unit = power_law_photo_rates(1.0, alpha, set);
  std::vector<TreecoolRow> out;
  double z_previous = 0.0;
  const std::string text = read_text(file);  // the fields are views into it
  for (const auto& [line, fields] : split_rows(text)) {
    if (fields.size() != 2)
      throw InputError(fmt::format("{}:{}: {} columns; a J_21 history row has 2: z, J_21", name,
                                   line, fields.size()));
    const double z = finite_field(name, line, 1, "z", fields[0]);
    const double j21 = finite_field(name, line, 2, "J_21", fields[1]);
    if (z < 0.0)
      throw InputError(
          fmt::format("{}:{}: column 1 (z) = {}: must be >= 0", name, line, fields[0]));
    if (!out.empty() && !(std::log10(1.0 + z) > std::log10(1.0 + z_previous)))
      throw InputError(
          fmt::format("{}:{}: column 1 (z) = {}: must increase from row to row "
                      "(previous {})",
                      name, line, fields[0], z_previous));
    if (j21 < 0.0)
      throw InputError(
          fmt::format("{}:{}: column 2 (J_21) = {}: must be >= 0", name, line, fields[1]));
    if (!std::isfinite(unit.heat_HeI * j21))
      throw InputError(fmt::format("{}:{}: column 2 (J_21) = {}: the photo rates overflow", name,
                                   line, fields[1]));
    out.push_back({std::log10(1.0 + z), unit.scaled(j21)});
    z_previous = z;
  }
  if (out.size() < 2)
    throw InputError(fmt::format("{}: {} rows; a J_21 history needs at least 2", name, out.size()));
  return out;
}

UVBackground UVBackground::power_law(double j21, double alpha, double z_reion, CrossSections set) {
  if (!(z_reion >= 0.0)) throw std::invalid_argument("power-law background: z_reion must be >= 0");
  UVBackground uvb;
  uvb.kind_ = Kind::power_law;
  uvb.constant_ = power_law_photo_rates(j21, alpha, set);
  uvb.z_reion_ = z_reion;
  return uvb;
}

UVBackground UVBackground::table(std::vector<TreecoolRow> rows) {
  if (rows.size() < 2) throw std::invalid_argument("UV background table: needs at least 2 rows");
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (!(rows[i].log1pz > rows[i - 1].log1pz))
      throw std::invalid_argument("UV background table: log10(1+z) must increase");
  UVBackground uvb;
  uvb.kind_ = Kind::table;
  uvb.rows_ = std::move(rows);
  return uvb;
}

double UVBackground::z_off() const {
  switch (kind_) {
    case Kind::none:
      return -1.0;  // off everywhere
    case Kind::power_law:
      return z_reion_;
    case Kind::table:
      return std::pow(10.0, rows_.back().log1pz) - 1.0;
  }
  return -1.0;
}

PhotoRates UVBackground::rates(double z) const {
  switch (kind_) {
    case Kind::none:
      return {};
    case Kind::power_law:
      return z <= z_reion_ ? constant_ : PhotoRates{};
    case Kind::table:
      break;
  }
  const double x = std::log10(1.0 + z);
  if (x > rows_.back().log1pz) return {};
  if (x <= rows_.front().log1pz) return rows_.front().rates;
  const auto upper =
      std::lower_bound(rows_.begin(), rows_.end(), x,
                       [](const TreecoolRow& row, double v) { return row.log1pz < v; });
  const TreecoolRow& a = *(upper - 1);
  const TreecoolRow& b = *upper;
  const double w = (x - a.log1pz) / (b.log1pz - a.log1pz);
  PhotoRates r;
  for (std::size_t i = 0; i < 6; ++i)
    field(r, i) = interpolate(field(a.rates, i), field(b.rates, i), w);
  return r;
}

}  // namespace onion::cooling
