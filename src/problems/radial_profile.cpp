#include "onion/problems/radial_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "onion/core/error.hpp"
#include "onion/problems/problem.hpp"

namespace onion::problems {

namespace {

constexpr double four_thirds_pi = 4.0 * pi / 3.0;

double shell_volume(double r0, double r1) {
  return four_thirds_pi * (r1 * r1 * r1 - r0 * r0 * r0);
}

}  // namespace

Background Background::einstein_de_sitter(double t_i) {
  return {t_i, 1.0 / (6.0 * pi * t_i * t_i), 2.0 / (3.0 * t_i)};  // eqs (26), (24)
}

double RadialProfile::enclosed_mass(double r) const {
  return four_thirds_pi * bg_.rho_H * r * r * r * (1.0 + mean_overdensity(r));
}

double RadialProfile::radius_enclosing(double m) const {
  if (!(m >= 0.0)) throw std::invalid_argument(fmt::format("radius_enclosing: mass {} < 0", m));
  if (m == 0.0) return 0.0;
  // Bracket [lo, hi] with M(lo) <= m <= M(hi), starting from the unperturbed radius.
  double r = std::cbrt(m / (four_thirds_pi * bg_.rho_H));
  double lo = r, hi = r;
  while (enclosed_mass(lo) > m) lo *= 0.5;
  while (enclosed_mass(hi) < m) hi *= 2.0;
  r = std::clamp(r, lo, hi);
  for (int it = 0; it < 200; ++it) {
    const double f = enclosed_mass(r) - m;
    if (f == 0.0) return r;
    (f < 0.0 ? lo : hi) = r;
    const double slope = 4.0 * pi * r * r * bg_.rho_H * (1.0 + overdensity(r));
    double next = r - f / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    if (std::abs(next - r) <= 1e-15 * r) return next;
    r = next;
  }
  return r;
}

double RadialProfile::velocity(double r, bool growing_mode) const {
  const double v = bg_.hubble * r;  // eq (24)
  // §4.1, with the growth rate f of the background (1 in Einstein-de Sitter)
  return growing_mode ? v * (1.0 - bg_.growth_rate * mean_overdensity(r) / 3.0) : v;
}

Tophat::Tophat(double delta_i, double radius, Background background)
    : RadialProfile(background), delta_i_(delta_i), radius_(radius) {}

double Tophat::overdensity(double r) const {
  return r < radius_ ? delta_i_ : 0.0;
}  // eq (35)

double Tophat::mean_overdensity(double r) const {
  if (r <= radius_) return delta_i_;
  const double x = radius_ / r;
  return delta_i_ * x * x * x;  // eq (28)
}

double Tophat::radius_enclosing(double m) const {
  const double a = four_thirds_pi * background().rho_H;
  const double r3 = radius_ * radius_ * radius_;
  if (m <= a * (1.0 + delta_i_) * r3) return std::cbrt(m / (a * (1.0 + delta_i_)));
  return std::cbrt(m / a - delta_i_ * r3);
}

GaussianPerturbation::GaussianPerturbation(double delta_0, double radius, Background background)
    : RadialProfile(background), delta_0_(delta_0), radius_(radius) {}

double GaussianPerturbation::overdensity(double r) const {
  const double x = r / radius_;
  return delta_0_ * std::exp(-x * x);  // eq (23)
}

double GaussianPerturbation::mean_overdensity(double r) const {
  const double x = r / radius_;
  // Below x = 1 the closed form loses digits to cancellation (x^3/3 out of terms of order x);
  // there the series 3 sum_k (-x^2)^k / (k! (2k+3)) converges to 1e-17 within 25 terms.
  if (x < 1.0) {
    double sum = 0.0, power = 1.0;  // power = (-x^2)^k / k!
    for (int k = 0; k < 25; ++k) {
      sum += power / (2.0 * k + 3.0);
      power *= -x * x / (k + 1.0);
    }
    return delta_0_ * 3.0 * sum;
  }
  const double integral = 0.25 * std::sqrt(pi) * std::erf(x) - 0.5 * x * std::exp(-x * x);
  return delta_0_ * 3.0 * integral / (x * x * x);  // eq (28) of eq (23)
}

PeakPerturbation::PeakPerturbation(const PeakProfile& shape, double delta_p, double filter_radius,
                                   Background background)
    : RadialProfile(background), shape_(shape), delta_p_(delta_p), filter_radius_(filter_radius) {}

double PeakPerturbation::overdensity(double r) const {
  return delta_p_ * shape_.delta(r / filter_radius_);
}

double PeakPerturbation::mean_overdensity(double r) const {
  return delta_p_ * shape_.mean_delta(r / filter_radius_);
}

void build_shells(const RadialProfile& profile, const ShellLayout& layout, State& state) {
  const double omega_d = 1.0 - layout.omega_b;
  const double m_outer = profile.enclosed_mass(layout.r_outer);
  state.t = profile.background().t_i;

  GasState& gas = state.gas;
  gas.resize(layout.n_gas);
  const double m_wall = profile.enclosed_mass(layout.r_min);
  state.core_mass = layout.n_gas > 0 ? layout.omega_b * m_wall : 0.0;
  if (layout.n_gas > 0) {
    const double n = static_cast<double>(layout.n_gas);
    gas.r.front() = layout.r_min;
    gas.r.back() = layout.r_outer;
    for (std::size_t i = 1; i < layout.n_gas; ++i)
      gas.r[i] = profile.radius_enclosing(m_wall + (m_outer - m_wall) * static_cast<double>(i) / n);
    for (std::size_t i = 0; i <= layout.n_gas; ++i)
      gas.v[i] = profile.velocity(gas.r[i], layout.growing_mode);
    const double dm = layout.omega_b * (m_outer - m_wall) / n;
    for (std::size_t i = 0; i < layout.n_gas; ++i) {
      gas.dm[i] = dm;
      gas.rho[i] = dm / shell_volume(gas.r[i], gas.r[i + 1]);  // eq (11)
      gas.u[i] = layout.u_gas;
    }
  }

  DarkShells& dark = state.dark;
  dark.resize(layout.n_dark);
  if (layout.n_dark > 0) {
    const double m_c = profile.enclosed_mass(layout.r_c);
    state.core_mass += omega_d * m_c;
    const double n = static_cast<double>(layout.n_dark);
    for (std::size_t j = 0; j < layout.n_dark; ++j) {
      const double f = (static_cast<double>(j) + 0.5) / n;
      const double r = profile.radius_enclosing(m_c + (m_outer - m_c) * f);
      dark.r[j] = r;
      dark.v[j] = profile.velocity(r, layout.growing_mode);
      dark.m[j] = omega_d * (m_outer - m_c) / n;
    }
  }
}

ShellLayout layout_of(const Options& opts, double r_min, double r_outer, InitialVelocity velocity,
                      double temperature) {
  ShellLayout l;
  l.n_gas = static_cast<std::size_t>(opts.initial.n_shells);
  l.n_dark = static_cast<std::size_t>(opts.dark.n_shells);
  l.r_min = r_min;
  l.r_c = opts.dark.r_c < 0.0 ? r_min : opts.dark.r_c;  // §2.4: r_min = r_c
  l.r_outer = r_outer;
  l.omega_b = opts.cosmology.omega_b / opts.cosmology.omega_m;
  l.growing_mode = velocity == InitialVelocity::growing;
  l.u_gas = specific_energy(temperature, opts);
  return l;
}

void check_outer_radius(const Options& opts, const std::string& origin, std::string_view section,
                        double r_outer) {
  const double r_min = opts.boundary.r_min;
  const double r_c = opts.dark.r_c < 0.0 ? r_min : opts.dark.r_c;
  const double r_in = std::max(r_min, opts.dark.n_shells > 0 ? r_c : 0.0);
  if (r_outer <= r_in)
    throw InputError(fmt::format(
        "{}: [{}] r_outer = {} must be > {} = {}", origin, section, keys::format_real(r_outer),
        r_in == r_min ? "[boundary] r_min" : "[dark] r_c", keys::format_real(r_in)));
}

}  // namespace onion::problems
