#include "onion/cooling/photoionization.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "onion/core/constants.hpp"

namespace onion::cooling {

namespace {

constexpr double megabarn = 1e-18;  // cm^2

// Exact hydrogenic cross-section for nuclear charge Z at nu / nu_1 = x >= 1:
// sigma = (6.30e-18 / Z^2) x^-4 exp(4 - 4 arctan(eps) / eps) / (1 - exp(-2 pi / eps)),
// eps = sqrt(x - 1) (Osterbrock 1989, eq 2.4).
double hydrogenic(double x, double z_charge) {
  const double a0 = 6.30e-18 / (z_charge * z_charge);
  const double x4 = x * x * x * x;
  const double eps2 = x - 1.0;
  if (eps2 < 1e-12) return a0 / x4;  // the factor tends to 1 at threshold
  const double eps = std::sqrt(eps2);
  return a0 / x4 * std::exp(4.0 - 4.0 * std::atan(eps) / eps) / -std::expm1(-2.0 * pi / eps);
}

// He I: a_T [beta x^-s + (1 - beta) x^-(s+1)], x = nu / nu_T, a_T = 7.83e-18 cm^2,
// beta = 1.66, s = 2.05 (Osterbrock 1989, Table 2.2).
double helium_fit(double x) {
  constexpr double a_t = 7.83e-18, beta = 1.66, s = 2.05;
  return a_t * (beta * std::pow(x, -s) + (1.0 - beta) * std::pow(x, -(s + 1.0)));
}

// Verner et al. (1996) eq 1: sigma = sigma_0 F(y), F = [(x-1)^2 + y_w^2] y^(0.5 P - 5.5)
// (1 + sqrt(y / y_a))^-P, x = E / E_0 - y_0, y = sqrt(x^2 + y_1^2); their Table 1.
struct VernerFit {
  double e0, sigma0_mb, y_a, p, y_w, y_0, y_1;
};
double verner(const VernerFit& f, double energy_ev) {
  const double x = energy_ev / f.e0 - f.y_0;
  const double y = std::sqrt(x * x + f.y_1 * f.y_1);
  return f.sigma0_mb * megabarn * ((x - 1.0) * (x - 1.0) + f.y_w * f.y_w) *
         std::pow(y, 0.5 * f.p - 5.5) * std::pow(1.0 + std::sqrt(y / f.y_a), -f.p);
}
constexpr VernerFit verner_HI{4.298e-1, 5.475e4, 3.288e1, 2.963, 0.0, 0.0, 0.0};
constexpr VernerFit verner_HeI{1.361e1, 9.492e2, 1.469, 3.188, 2.039, 4.434e-1, 2.136};
constexpr VernerFit verner_HeII{1.720, 1.369e4, 3.288e1, 2.963, 0.0, 0.0, 0.0};

// Adaptive Simpson on [a, b] to a relative tolerance, with Richardson's correction.
double simpson_step(const std::function<double(double)>& f, double a, double b, double fa,
                    double fm, double fb, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b);
  const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double delta = left + right - whole;
  // Refinement ends also where the difference is rounding (a spectrum spanning many decades
  // set the tolerance below it, and every interval split to the depth limit: 2^40 calls), or
  // NaN (a spectrum beyond double range; the caller sees the NaN).
  const double rounding = 1e-14 * (std::abs(left) + std::abs(right));
  if (depth <= 0 || !(std::abs(delta) > std::max(15.0 * tol, rounding)))
    return left + right + delta / 15.0;
  return simpson_step(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
         simpson_step(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

double integrate(const std::function<double(double)>& f, double a, double b, double rel_tol,
                 int pieces = 64) {
  // A first coarse pass sets the absolute tolerance from the size of the integral.
  double coarse = 0.0;
  const double h = (b - a) / pieces;
  for (int i = 0; i < pieces; ++i) {
    const double x0 = a + i * h;
    coarse += h / 6.0 * (f(x0) + 4.0 * f(x0 + 0.5 * h) + f(x0 + h));
  }
  const double tol = rel_tol * std::abs(coarse) / pieces;
  double sum = 0.0;
  for (int i = 0; i < pieces; ++i) {
    const double x0 = a + i * h, x1 = x0 + h;
    const double f0 = f(x0), fm = f(0.5 * (x0 + x1)), f1 = f(x1);
    sum += simpson_step(f, x0, x1, f0, fm, f1, h / 6.0 * (f0 + 4.0 * fm + f1), tol, 40);
  }
  return sum;
}

// One ion's photoionization and photoheating rates into their fields.
void set_rates(PhotoRates& rates, Ion ion, double gamma, double heat) {
  switch (ion) {
    case Ion::HI:
      rates.gamma_HI = gamma;
      rates.heat_HI = heat;
      break;
    case Ion::HeI:
      rates.gamma_HeI = gamma;
      rates.heat_HeI = heat;
      break;
    case Ion::HeII:
      rates.gamma_HeII = gamma;
      rates.heat_HeII = heat;
      break;
  }
}

}  // namespace

double threshold_ev(Ion ion) {
  switch (ion) {
    case Ion::HI:
      return 13.60;
    case Ion::HeI:
      return 24.59;
    case Ion::HeII:
      return 54.42;
  }
  return 0.0;
}

double cross_section(Ion ion, double energy_ev, CrossSections set) {
  const double e_th = threshold_ev(ion);
  if (!(energy_ev >= e_th)) return 0.0;
  if (set == CrossSections::verner) {
    switch (ion) {
      case Ion::HI:
        return verner(verner_HI, energy_ev);
      case Ion::HeI:
        return verner(verner_HeI, energy_ev);
      case Ion::HeII:
        return verner(verner_HeII, energy_ev);
    }
  }
  switch (ion) {
    case Ion::HI:
      return hydrogenic(energy_ev / e_th, 1.0);
    case Ion::HeI:
      return helium_fit(energy_ev / e_th);
    case Ion::HeII:
      return hydrogenic(energy_ev / e_th, 2.0);
  }
  return 0.0;
}

PhotoRates power_law_photo_rates(double j21, double alpha, CrossSections set) {
  if (!(j21 >= 0.0) || !std::isfinite(j21))
    throw std::invalid_argument("power-law background: j21 must be finite and >= 0");
  if (!(alpha > -1.0) || !std::isfinite(alpha))
    throw std::invalid_argument("power-law background: alpha must be finite and > -1");
  PhotoRates rates;
  if (j21 == 0.0) return rates;
  const double j0 = 1e-21 * j21;  // erg s^-1 cm^-2 Hz^-1 sr^-1 at the Lyman limit
  const double e_lyman = threshold_ev(Ion::HI);
  for (const Ion ion : {Ion::HI, Ion::HeI, Ion::HeII}) {
    const double e_th = threshold_ev(ion);
    const double nu_th = e_th * cgs::eV / cgs::h_planck;
    // With t = nu_X / nu and t = s^2 (smooth at t -> 0, where sigma ~ t^3 or t^3.5):
    //   Gamma = 4 pi J(nu_X) / h int_0^1 sigma(nu_X / t) t^(alpha - 1) dt        (KWH eq 29)
    //   eps   = 4 pi J(nu_X) nu_X int_0^1 sigma(nu_X / t) t^(alpha - 2) (1 - t) dt (KWH eq 31)
    const auto sigma_t = [&](double t) { return cross_section(ion, e_th / t, set); };
    const auto gamma_integrand = [&](double s) {
      if (s <= 0.0) return 0.0;
      const double t = s * s;
      return 2.0 * s * sigma_t(t) * std::pow(t, alpha - 1.0);
    };
    const auto heat_integrand = [&](double s) {
      if (s <= 0.0) return 0.0;
      const double t = s * s;
      return 2.0 * s * sigma_t(t) * std::pow(t, alpha - 2.0) * (1.0 - t);
    };
    const double j_th = j0 * std::pow(e_th / e_lyman, -alpha);
    const double gamma =
        4.0 * pi * j_th / cgs::h_planck * integrate(gamma_integrand, 0.0, 1.0, 1e-12);
    const double heat = 4.0 * pi * j_th * nu_th * integrate(heat_integrand, 0.0, 1.0, 1e-12);
    set_rates(rates, ion, gamma, heat);
  }
  return rates;
}

PhotoRates spectrum_photo_rates(std::span<const double> nu_over_nu_L, std::span<const double> j21,
                                CrossSections set) {
  const std::size_t n = nu_over_nu_L.size();
  if (n < 2 || j21.size() != n)
    throw std::invalid_argument("spectrum: needs at least 2 nodes, one J per frequency");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(nu_over_nu_L[i] > 0.0) || !std::isfinite(nu_over_nu_L[i]) ||
        (i > 0 && !(nu_over_nu_L[i] > nu_over_nu_L[i - 1])))
      throw std::invalid_argument("spectrum: frequencies must be finite, > 0 and increasing");
    if (!(j21[i] >= 0.0) || !std::isfinite(j21[i]))
      throw std::invalid_argument("spectrum: J must be finite and >= 0");
  }
  const double e_lyman = threshold_ev(Ion::HI);
  const double nu_lyman = e_lyman * cgs::eV / cgs::h_planck;
  PhotoRates rates;
  for (const Ion ion : {Ion::HI, Ion::HeI, Ion::HeII}) {
    const double x_th = threshold_ev(ion) / e_lyman;  // threshold in units of nu_L
    double gamma = 0.0, heat = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double xa = nu_over_nu_L[i], xb = nu_over_nu_L[i + 1];
      const double lo = std::max(xa, x_th);
      if (!(xb > lo) || (j21[i] == 0.0 && j21[i + 1] == 0.0)) continue;
      const bool power = j21[i] > 0.0 && j21[i + 1] > 0.0;
      const double slope = power ? std::log(j21[i + 1] / j21[i]) / std::log(xb / xa) : 0.0;
      const auto j_at = [&](double x) {  // J_nu / (1e-21 erg s^-1 cm^-2 Hz^-1 sr^-1)
        return power ? j21[i] * std::pow(x / xa, slope)
                     : j21[i] + (j21[i + 1] - j21[i]) * (x - xa) / (xb - xa);
      };
      // In l = ln(nu / nu_L), dnu / (h nu) = dl / h (KWH eqs 29 and 31).
      const auto gamma_integrand = [&](double l) {
        const double x = std::exp(l);
        return j_at(x) * cross_section(ion, x * e_lyman, set);
      };
      const auto heat_integrand = [&](double l) {
        const double x = std::exp(l);
        return j_at(x) * cross_section(ion, x * e_lyman, set) * (x - x_th);
      };
      gamma += integrate(gamma_integrand, std::log(lo), std::log(xb), 1e-10, 4);
      heat += integrate(heat_integrand, std::log(lo), std::log(xb), 1e-10, 4);
    }
    gamma *= 4.0 * pi * 1e-21 / cgs::h_planck;
    heat *= 4.0 * pi * 1e-21 * nu_lyman;
    set_rates(rates, ion, gamma, heat);
  }
  return rates;
}

}  // namespace onion::cooling
