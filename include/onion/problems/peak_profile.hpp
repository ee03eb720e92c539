#pragma once
#include "onion/core/cosmology.hpp"

namespace onion::problems {

// Kummer's confluent hypergeometric function M(a, b, z) = 1F1(a; b; z) (the "phi" of eq 37,
// Gradshteyn & Ryzhik 9.210.1) for real a, real b > 0 and real z. Series for z >= 0; for z < 0
// Kummer's transformation M(a,b,z) = e^z M(b-a,b,-z) (no alternating cancellation; a
// polynomial when b-a is a non-positive integer), and the large-|z| asymptotic series
// Gamma(b)/Gamma(b-a) |z|^-a sum_k (a)_k (a-b+1)_k / k! |z|^-k beyond |z| = 60, where the
// neglected exponentially small part is below 1e-25 relative.
[[nodiscard]] double kummer_m(double a, double b, double z);

// The orientation-averaged mean density profile around a peak of height nu sigma of a Gaussian
// random field with P(k) = A k^n exp(-k^2 R_f^2): eq (36) = BBKS eq (7.10), with psi from
// eq (37) and the mean curvature <x> from eq (38) (BBKS 6.13-6.14). Radii are s = r / R_f.
//
// Two readings of eq (36) matter, and the paper's own check deltabar(2 R_f)/delta_p = 0.6805
// (§4.1) decides both (computed independently to 30 digits, n = -2, nu = 2):
//   beta = sqrt((n+3)/(n+5)) = 1/sqrt(3), nabla^2 in units of R_* (below): 0.680523  <- this
//   beta = 1/3 as printed,                  nabla^2 in units of R_*:       0.673872
//   beta = 1/sqrt(3),                       nabla^2 in units of R_f:       0.726433
//   beta = 1/3,                             nabla^2 in units of R_f:       0.719708
// So beta = 1/sqrt(3) (the printed "1/3" is the erratum of design.md), and, as in BBKS, the
// Laplacian in eq (36) is taken with respect to r / R_*, R_* = sqrt(3) sigma_1 / sigma_2 =
// R_f sqrt(6 / (n+5)) (R_* = sqrt(2) R_f for n = -2). Only that reading makes
// beta^2 psi + nabla^2 psi / 3 vanish at r = 0, i.e. gives F(0) = nu sigma: a peak of height
// nu, as eq (36) is meant to describe.
class PeakProfile {
 public:
  // n > -3 (for n <= -3 the variance diverges); nu > 0. Throws std::invalid_argument.
  explicit PeakProfile(double n = -2.0, double nu = 2.0);

  [[nodiscard]] double n() const { return n_; }
  [[nodiscard]] double nu() const { return nu_; }
  // beta = gamma_BBKS = sigma_1^2 / (sigma_0 sigma_2) = sqrt((n+3)/(n+5)).
  [[nodiscard]] double beta() const { return beta_; }
  // <x> of eq (38) at this beta and nu.
  [[nodiscard]] double mean_curvature() const { return x_mean_; }
  // (R_* / R_f)^2 = 6 / (n+5).
  [[nodiscard]] double rstar_sq() const { return rstar_sq_; }

  // psi(s) = M((3+n)/2, 3/2, -s^2/4), eq (37); closed form sqrt(pi) erf(u) / (2u), u = s/2,
  // for n = -2.
  [[nodiscard]] double psi(double s) const;
  // R_f^2 nabla^2 psi = -((n+3)/2) M((5+n)/2, 3/2, -s^2/4) (the Fourier transform of
  // -k^2 P(k)); -exp(-u^2)/2 for n = -2.
  [[nodiscard]] double laplacian_psi(double s) const;
  // Interior means (3/s^3) int_0^s f s'^2 ds' of the two, exactly: M((3+n)/2, 5/2, -s^2/4)
  // and -((n+3)/2) M((5+n)/2, 5/2, -s^2/4) (= 3 psi'(s)/s); erf closed forms for n = -2.
  [[nodiscard]] double mean_psi(double s) const;
  [[nodiscard]] double mean_laplacian_psi(double s) const;

  // F(r)/sigma of eq (36), and its interior mean Fbar(r)/sigma (eq 28), both exact (the mean
  // is the term-by-term mean of eq 36, no quadrature).
  [[nodiscard]] double f_over_sigma(double s) const;
  [[nodiscard]] double mean_f_over_sigma(double s) const;

  // The profile normalised to its centre: delta(r)/delta_p and deltabar(r)/delta_p, with
  // delta(0) = delta_p (F(0) = nu sigma, see above).
  [[nodiscard]] double delta(double s) const { return f_over_sigma(s) / f0_; }
  [[nodiscard]] double mean_delta(double s) const { return mean_f_over_sigma(s) / f0_; }

  // deltabar(2 R_f) / delta_p: the paper's 0.6805 for n = -2, nu = 2 (onion: 0.680523).
  [[nodiscard]] double filter_ratio() const { return mean_delta(2.0); }

 private:
  [[nodiscard]] double combine(double p, double l) const;  // eq (36) from psi and R_f^2 lap

  double n_;
  double nu_;
  double a_;  // (3+n)/2
  double beta_;
  double x_mean_;
  double rstar_sq_;
  double f0_;
};

// The parametrisation of eqs (39)-(41): a filter mass M_f (the mass inside 2 R_f, eq 39), a
// collapse redshift z_c (when the 2 R_f shell would reach r = 0 without pressure) and the
// initial peak contrast delta_p give z_i, t_i and R_f. Code units throughout (M_f in code mass
// units; convert solar masses with onion::Units before calling).
struct PeakCollapse {
  double delta_p = 0.0;
  double filter_ratio = 0.0;  // deltabar(2 R_f)/delta_p, onion's value (not the printed 0.6805)
  double z_c = 0.0;
  double z_i = 0.0;
  double t_c = 0.0;            // age at z_c
  double t_i = 0.0;            // age at z_i: the run's start
  double filter_radius = 0.0;  // R_f
  double filter_mass = 0.0;    // M_f
};

// Eq (41), generalised through the growth factor: deltabar_i(2 R_f) D(z_c)/D(z_i) = delta_c,
// deltabar_i(2 R_f) = filter_ratio * delta_p; in Einstein-de Sitter D = 1/(1+z) and this is the
// paper's delta_p = 1.69 (1+z_c)/(1+z_i)/0.6805. delta_c = 1.69 as printed (the exact EdS
// value is 3/20 (12 pi)^(2/3) = 1.6865). Then eq (39): M_f = (4 pi/3) (2 R_f)^3 rho_H(t_i)
// [1 + filter_ratio delta_p], which is eq (40) in EdS. Throws std::invalid_argument if the
// inputs are not positive or the perturbation would already have collapsed (z_i <= z_c).
[[nodiscard]] PeakCollapse peak_collapse(const PeakProfile& profile, const Cosmology& cosmology,
                                         double filter_mass, double z_c, double delta_p = 0.2,
                                         double delta_c = 1.69);

}  // namespace onion::problems
