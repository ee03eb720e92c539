#include "onion/cooling/equilibrium.hpp"

#include <cmath>
#include <limits>

namespace onion::cooling {

namespace {

// Per hydrogen nucleus and per unit n_H, at electron fraction y = n_e / n_H: the rate at which
// an ion is ionized (I) and at which the next stage recombines (A), both divided by n_H.
//   H:   I_H = y Gamma_eHI + Gamma_gHI / n_H,    A_H = y alpha_HII        (KWH eq 33)
//   He:  I_1 = y Gamma_eHeI + Gamma_gHeI / n_H,  A_1 = y (alpha_HeII + alpha_d)
//        I_2 = y Gamma_eHeII + Gamma_gHeII / n_H, A_2 = y alpha_HeIII     (KWH eqs 35-37)
// The fractions of He are in the ratio A_1 A_2 : I_1 A_2 : I_1 I_2.
struct Balance {
  double g_H, g_1, g_2;  // photoionization rates over n_H, cm^3 s^-1
  double y_He;           // n_He / n_H
  const RateCoefficients* k;

  // The electrons that the ions release at electron fraction y, and d/dy.
  struct Electrons {
    double e, de;
  };
  Electrons electrons(double y) const {
    const double a1 = k->alpha_HeII + k->alpha_d;
    const double i_h = y * k->gamma_eHI + g_H, a_h = y * k->alpha_HII;
    const double d_h = i_h + a_h;
    const double x_hii = i_h / d_h;
    const double dx_hii = -k->alpha_HII * g_H / (d_h * d_h);  // derivative of I_H / (I_H + A_H)
    const double i1 = y * k->gamma_eHeI + g_1, aa1 = y * a1;
    const double i2 = y * k->gamma_eHeII + g_2, aa2 = y * k->alpha_HeIII;
    const double w0 = aa1 * aa2, w1 = i1 * aa2, w2 = i1 * i2;
    const double dw0 = a1 * aa2 + aa1 * k->alpha_HeIII;
    const double dw1 = k->gamma_eHeI * aa2 + i1 * k->alpha_HeIII;
    const double dw2 = k->gamma_eHeI * i2 + i1 * k->gamma_eHeII;
    const double d = w0 + w1 + w2, n = w1 + 2.0 * w2;
    const double e_he = y_He * n / d;
    const double de_he = y_He * ((dw1 + 2.0 * dw2) * d - n * (dw0 + dw1 + dw2)) / (d * d);
    return {x_hii + e_he, dx_hii + de_he};
  }

  Abundances abundances(double y) const {
    Abundances x;
    const double i_h = y * k->gamma_eHI + g_H, a_h = y * k->alpha_HII;
    x.HI = a_h / (i_h + a_h);
    x.HII = i_h / (i_h + a_h);
    const double i1 = y * k->gamma_eHeI + g_1, aa1 = y * (k->alpha_HeII + k->alpha_d);
    const double i2 = y * k->gamma_eHeII + g_2, aa2 = y * k->alpha_HeIII;
    const double w0 = aa1 * aa2, w1 = i1 * aa2, w2 = i1 * i2;
    const double d = w0 + w1 + w2;
    x.HeI = y_He * w0 / d;
    x.HeII = y_He * w1 / d;
    x.HeIII = y_He * w2 / d;
    x.e = x.HII + x.HeII + 2.0 * x.HeIII;
    return x;
  }
};

// The positive root of the hydrogen-only balance y = x_HII(y), a lower bound of the full root
// (helium adds electrons): (alpha + Gamma_e) y^2 + (g - Gamma_e) y - g = 0.
double hydrogen_only_root(const RateCoefficients& k, double g) {
  const double a = k.alpha_HII + k.gamma_eHI;
  const double b = g - k.gamma_eHI;
  const double s = std::sqrt(b * b + 4.0 * a * g);
  return b > 0.0 ? 2.0 * g / (b + s) : (s - b) / (2.0 * a);
}

}  // namespace

Abundances ionization_equilibrium(double n_H, const RateCoefficients& k, const PhotoRates& photo,
                                  const Composition& composition, int* iterations) {
  const double y_He = composition.helium_per_hydrogen();
  const bool photoionized = photo.gamma_HI > 0.0 || photo.gamma_HeI > 0.0 || photo.gamma_HeII > 0.0;
  if (iterations) *iterations = 0;
  if (!photoionized) {
    // Collisional equilibrium: every rate is proportional to n_e, which cancels (y = 1 below).
    const Balance b{0.0, 0.0, 0.0, y_He, &k};
    return b.abundances(1.0);
  }
  const Balance b{photo.gamma_HI / n_H, photo.gamma_HeI / n_H, photo.gamma_HeII / n_H, y_He, &k};
  // Bracket [lo, hi] with f(lo) <= 0 <= f(hi); f(y) = y - e(y) is increasing, f' >= 1.
  double lo = hydrogen_only_root(k, b.g_H);
  double hi = 1.0 + 2.0 * y_He;
  if (!(lo > 0.0)) lo = std::numeric_limits<double>::min();
  double y = lo;
  int n = 0;
  bool hi_tried = false;
  constexpr int max_iterations = 200;
  for (; n < max_iterations; ++n) {
    const Balance::Electrons e = b.electrons(y);
    const double f = y - e.e;
    // f' >= 1, so |f| bounds the distance to the root: at rounding level, y is the root.
    if (std::abs(f) <= 2.0 * std::numeric_limits<double>::epsilon() * y) break;
    if (f < 0.0)
      lo = y;
    else
      hi = y;
    double next = y - f / (1.0 - e.de);
    if (next >= hi && !hi_tried) {  // try the upper end once: the root of ionized gas is there
      next = hi;
      hi_tried = true;
    } else if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);  // Newton left the bracket
    }
    const double step = std::abs(next - y);
    y = next;
    constexpr double eps = std::numeric_limits<double>::epsilon();
    if (step <= 4.0 * eps * y || hi - lo <= 4.0 * eps * hi) break;
  }
  if (iterations) *iterations = n + 1;
  return b.abundances(y);
}

double mean_molecular_weight(const Abundances& x, const Composition& composition) {
  return 1.0 / (composition.hydrogen_fraction * (1.0 + composition.helium_per_hydrogen() + x.e));
}

}  // namespace onion::cooling
