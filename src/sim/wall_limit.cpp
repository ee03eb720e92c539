#include "onion/sim/wall_limit.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstddef>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "onion/core/error.hpp"

namespace onion::sim {

namespace {

// A field of digits only, as a whole number.
std::optional<long> whole_number(std::string_view field) {
  if (field.empty() || field.size() > 9) return std::nullopt;
  long value = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size()) return std::nullopt;
  return value;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> fields;
  for (;;) {
    const std::size_t at = text.find(separator);
    fields.push_back(text.substr(0, at));
    if (at == std::string_view::npos) return fields;
    text.remove_prefix(at + 1);
  }
}

// The seconds of Slurm's formats, or nothing for another text.
std::optional<double> slurm_seconds(std::string_view text) {
  long days = 0;
  std::string_view clock = text;
  const bool with_days = text.find('-') != std::string_view::npos;
  if (with_days) {
    const auto parts = split(text, '-');
    if (parts.size() != 2) return std::nullopt;
    const auto d = whole_number(parts[0]);
    if (!d) return std::nullopt;
    days = *d;
    clock = parts[1];
  }
  const auto fields = split(clock, ':');
  if (fields.size() > 3) return std::nullopt;
  std::array<long, 3> v{};
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const auto n = whole_number(fields[k]);
    if (!n) return std::nullopt;
    v[k] = *n;
  }
  // Without days: minutes, minutes:seconds, hours:minutes:seconds; with days: hours,
  // hours:minutes, hours:minutes:seconds.
  long hours = 0, minutes = 0, seconds = 0;
  if (with_days) {
    hours = v[0];
    minutes = fields.size() > 1 ? v[1] : 0;
    seconds = fields.size() > 2 ? v[2] : 0;
    if (hours >= 24) return std::nullopt;
  } else if (fields.size() == 3) {
    hours = v[0];
    minutes = v[1];
    seconds = v[2];
  } else {
    minutes = v[0];
    seconds = fields.size() > 1 ? v[1] : 0;
  }
  const bool leading_minutes = !with_days && fields.size() < 3;
  if ((!leading_minutes && minutes >= 60) || seconds >= 60) return std::nullopt;
  return static_cast<double>(((days * 24 + hours) * 60 + minutes) * 60 + seconds);
}

}  // namespace

double parse_wall_limit(std::string_view text, std::string_view option) {
  const auto seconds = slurm_seconds(text);
  if (!seconds)
    throw InputError(fmt::format(
        "{} {}: must be a time as sbatch --time takes it: minutes, minutes:seconds, "
        "hours:minutes:seconds, days-hours, days-hours:minutes or days-hours:minutes:seconds",
        option, text));
  if (!(*seconds > 0.0))
    throw InputError(fmt::format("{} {}: must be longer than 0", option, text));
  return *seconds;
}

WallLimit::WallLimit(double seconds, Clock::time_point start, std::string text)
    : seconds_(seconds), start_(start), text_(std::move(text)) {}

void WallLimit::step_took(double seconds) {
  longest_step_ = std::max(longest_step_, seconds);
}

void WallLimit::checkpoint_took(double seconds) {
  longest_checkpoint_ = std::max(longest_checkpoint_, seconds);
}

double WallLimit::reserve(long snapshots) const {
  return 2.0 * longest_step_ + 2.0 * longest_checkpoint_ + 2e-3 * static_cast<double>(snapshots) +
         1.0;
}

bool WallLimit::reached(Clock::time_point now, long snapshots) const {
  if (!set()) return false;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  return elapsed + reserve(snapshots) >= seconds_;
}

}  // namespace onion::sim
