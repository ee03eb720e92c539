#include "onion/problems/peak_profile.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "onion/core/constants.hpp"

namespace onion::problems {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Plain Maclaurin series sum_k (a)_k / (b)_k z^k / k!, used only where its terms do not
// alternate heavily (z >= 0, or a non-positive integer so that it terminates).
double kummer_series(double a, double b, double z) {
  double term = 1.0;
  double sum = 1.0;
  for (int k = 0; k < 100000; ++k) {
    term *= (a + k) / (b + k) * z / (k + 1);
    sum += term;
    if (term == 0.0 || std::abs(term) <= kEps * std::abs(sum)) return sum;
  }
  throw std::runtime_error(
      fmt::format("kummer_m: series did not converge (a={}, b={}, z={})", a, b, z));
}

bool is_nonpositive_integer(double v) {
  return v <= 0.0 && v == std::floor(v);
}

// Leading (algebraic) asymptotic series of M(a, b, -x), x -> +infinity (Abramowitz & Stegun
// 13.5.1), summed up to its smallest term.
double kummer_asymptotic(double a, double b, double x) {
  double term = 1.0;
  double sum = 1.0;
  for (int k = 0; k < 200; ++k) {
    const double next = term * (a + k) * (a - b + 1.0 + k) / ((k + 1) * x);
    if (std::abs(next) >= std::abs(term)) break;  // the series has started to diverge
    term = next;
    sum += term;
    if (std::abs(term) <= kEps * std::abs(sum)) break;
  }
  return std::tgamma(b) / std::tgamma(b - a) * std::pow(x, -a) * sum;
}

}  // namespace

double kummer_m(double a, double b, double z) {
  if (!(b > 0.0)) throw std::invalid_argument(fmt::format("kummer_m: b = {} must be > 0", b));
  if (z >= 0.0 || is_nonpositive_integer(a)) return kummer_series(a, b, z);
  const double x = -z;
  // Kummer's transformation: the series of M(b-a, b, x) has terms of one sign after at most a
  // few, so no cancellation; it terminates if b-a is a non-positive integer (e.g. psi's
  // Laplacian for n = -2, where M(3/2, 3/2, -x) = e^-x).
  if (is_nonpositive_integer(b - a) || x <= 60.0) return std::exp(-x) * kummer_series(b - a, b, x);
  return kummer_asymptotic(a, b, x);
}

PeakProfile::PeakProfile(double n, double nu) : n_(n), nu_(nu) {
  if (!(n > -3.0) || !std::isfinite(n))
    throw std::invalid_argument(fmt::format("peak profile: n = {} must be > -3", n));
  if (!(nu > 0.0) || !std::isfinite(nu))
    throw std::invalid_argument(fmt::format("peak profile: nu = {} must be > 0", nu));
  a_ = 0.5 * (3.0 + n);
  // beta = sigma_1^2/(sigma_0 sigma_2) with sigma_j^2 ~ Gamma((n+3+2j)/2) R_f^-(n+3+2j):
  // sqrt((n+3)/(n+5)) = 1/sqrt(3) for n = -2 (the paper prints 1/3; see the header).
  beta_ = std::sqrt((n + 3.0) / (n + 5.0));
  // R_*^2 = 3 sigma_1^2/sigma_2^2 = 3 R_f^2 Gamma((n+5)/2)/Gamma((n+7)/2) = 6 R_f^2/(n+5).
  rstar_sq_ = 6.0 / (n + 5.0);
  // Eq (38) (BBKS 6.13-6.14); the exponent is -(beta/2)(beta nu/2)^2.
  const double b = beta_;
  const double bn2 = 0.5 * b * nu;
  x_mean_ = b * nu +
            (3.0 * (1.0 - b * b) + (1.216 - 0.9 * b * b * b * b) * std::exp(-0.5 * b * bn2 * bn2)) /
                (std::sqrt(3.0 * (1.0 - b * b) + 0.45 + bn2 * bn2) + bn2);
  f0_ = f_over_sigma(0.0);  // = nu up to rounding; computed, not assumed
}

double PeakProfile::psi(double s) const {
  const double u = 0.5 * std::abs(s);
  if (n_ == -2.0) {
    // M(1/2, 3/2, -u^2) = sqrt(pi) erf(u) / (2u) (G&R: gamma(1/2, u^2) = 2 M(1/2, 3/2, -u^2) u).
    if (u < 1e-4) return 1.0 - u * u / 3.0;
    return 0.5 * std::sqrt(pi) * std::erf(u) / u;
  }
  return kummer_m(a_, 1.5, -u * u);
}

double PeakProfile::laplacian_psi(double s) const {
  const double u = 0.5 * std::abs(s);
  if (n_ == -2.0) return -0.5 * std::exp(-u * u);
  return -a_ * kummer_m(a_ + 1.0, 1.5, -u * u);
}

double PeakProfile::mean_psi(double s) const {
  const double u = 0.5 * std::abs(s);
  // Closed form for n = -2, from int_0^u erf(v) v dv; it cancels as u -> 0, so the (fast,
  // exact) series takes over below u = 0.5.
  if (n_ == -2.0 && u >= 0.5) {
    const double u2 = u * u;
    return 0.75 * std::sqrt(pi) * (u2 - 0.5) * std::erf(u) / (u2 * u) + 0.75 * std::exp(-u2) / u2;
  }
  return kummer_m(a_, 2.5, -u * u);
}

double PeakProfile::mean_laplacian_psi(double s) const {
  const double u = 0.5 * std::abs(s);
  // 3 psi'(s)/s, the interior mean of a Laplacian; closed form for n = -2 (same cancellation
  // caveat as mean_psi).
  if (n_ == -2.0 && u >= 0.5) {
    const double u2 = u * u;
    return 0.75 * (std::exp(-u2) - 0.5 * std::sqrt(pi) * std::erf(u) / u) / u2;
  }
  return -a_ * kummer_m(a_ + 1.0, 2.5, -u * u);
}

double PeakProfile::combine(double p, double l) const {
  // Eq (36) with nabla^2 in units of R_*: R_*^2 nabla^2 psi / 3 = (rstar_sq / 3) R_f^2 nabla^2.
  const double b2 = beta_ * beta_;
  const double lap3 = rstar_sq_ * l / 3.0;
  return (nu_ * (p + lap3) - (x_mean_ / beta_) * (b2 * p + lap3)) / (1.0 - b2);
}

double PeakProfile::f_over_sigma(double s) const {
  return combine(psi(s), laplacian_psi(s));
}

double PeakProfile::mean_f_over_sigma(double s) const {
  return combine(mean_psi(s), mean_laplacian_psi(s));
}

PeakCollapse peak_collapse(const PeakProfile& profile, const Cosmology& cosmology,
                           double filter_mass, double z_c, double delta_p, double delta_c) {
  if (!(filter_mass > 0.0) || !std::isfinite(filter_mass))
    throw std::invalid_argument(fmt::format("peak collapse: M_f = {} must be > 0", filter_mass));
  if (!(z_c > -1.0) || !std::isfinite(z_c))
    throw std::invalid_argument(fmt::format("peak collapse: z_c = {} must be > -1", z_c));
  if (!(delta_p > 0.0) || !(delta_c > 0.0))
    throw std::invalid_argument(
        fmt::format("peak collapse: delta_p = {} and delta_c = {} must be > 0", delta_p, delta_c));

  PeakCollapse out;
  out.delta_p = delta_p;
  out.filter_ratio = profile.filter_ratio();
  out.z_c = z_c;
  out.filter_mass = filter_mass;
  // Eq (41): the linear deltabar at 2 R_f, grown from z_i, reaches delta_c at z_c.
  const double mean_i = out.filter_ratio * delta_p;
  if (!(mean_i < delta_c))
    throw std::invalid_argument(fmt::format(
        "peak collapse: deltabar_i(2 R_f) = {} is not below delta_c = {}: no linear start", mean_i,
        delta_c));
  out.z_i = cosmology.redshift_of_growth(cosmology.growth_factor(z_c) * mean_i / delta_c);
  out.t_i = cosmology.time_of_redshift(out.z_i);
  out.t_c = cosmology.time_of_redshift(z_c);
  // Eq (39) solved for R_f (eq 40 when rho_H = 1/(6 pi t^2)).
  const double rho_h = cosmology.background_density(out.t_i);
  const double two_rf_cubed = 3.0 * filter_mass / (4.0 * pi * rho_h * (1.0 + mean_i));
  out.filter_radius = 0.5 * std::cbrt(two_rf_cubed);
  return out;
}

}  // namespace onion::problems
