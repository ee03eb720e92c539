#include "onion/sim/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace onion {

namespace {
constexpr double quiet_start_s = 3.0;  // short runs print nothing
constexpr double tty_interval_s = 0.5;
constexpr double log_interval_s = 30.0;

std::string human_seconds(double s) {
  if (s < 120.0) return fmt::format("{:.0f} s", s);
  if (s < 7200.0) return fmt::format("{:.1f} min", s / 60.0);
  return fmt::format("{:.1f} h", s / 3600.0);
}
}  // namespace

Progress::Progress(bool enabled, double t_end)
    : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0), t_end_(t_end) {}

double Progress::wall_seconds() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

void Progress::update(double t, long step, double dt, const std::string& limiter,
                      std::optional<double> z) {
  if (!enabled_) return;
  const auto now = Clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  const double wall = wall_seconds();
  if (wall < quiet_start_s || since_last < (tty_ ? tty_interval_s : log_interval_s)) return;
  last_ = now;
  const double done = t_end_ > 0.0 ? t / t_end_ : 0.0;
  const std::string eta = done > 0.0 ? human_seconds(wall * (1.0 - done) / done) : "?";
  const std::string line =
      fmt::format("t = {:.6g} / {:.6g} ({:.1f}%){}  step {}  dt = {:.3g} [{}]  wall {}  ETA {}", t,
                  t_end_, 100.0 * done, z ? fmt::format("  z = {:.4f}", *z) : "", step, dt, limiter,
                  human_seconds(wall), eta);
  std::fprintf(stderr, tty_ ? "\r%-100s" : "%s\n", line.c_str());
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (enabled_ && printed_ && tty_) std::fputc('\n', stderr);
}

}  // namespace onion
