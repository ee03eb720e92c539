#pragma once
#include <memory>
#include <string>

#include "onion/core/units.hpp"

namespace onion {

// The background universe of §4.1, in code units (G = 1, onion::Units). The solver only ever
// needs the time-redshift relation, H(t) for the growing-mode velocities (§4.1,
// v = H r (1 - deltabar/3)), the background density rho_H(t) of eq (26)/(39), and the linear
// growth factor that eq (41) uses to carry deltabar from z_i to z_c. Everything is behind this
// interface so that open and Lambda models (the "straightforward generalisation" the paper
// mentions below eq 41) slot in through make_cosmology() without touching the set-up code.
class Cosmology {
 public:
  virtual ~Cosmology() = default;

  [[nodiscard]] virtual std::string name() const = 0;
  // Present Hubble rate and age t0, code units.
  [[nodiscard]] virtual double hubble0() const = 0;
  [[nodiscard]] virtual double age() const = 0;
  // H(t) = (da/dt)/a.
  [[nodiscard]] virtual double hubble(double t) const = 0;
  // Cosmic time of redshift z and its inverse (t measured from the big bang).
  [[nodiscard]] virtual double time_of_redshift(double z) const = 0;
  [[nodiscard]] virtual double redshift_of_time(double t) const = 0;
  // Mean matter density rho_H(t) of the background (eq 26; the critical density when
  // Omega = 1).
  [[nodiscard]] virtual double background_density(double t) const = 0;
  // Linear growing mode D(z), normalised to D(0) = 1, and its inverse: eq (41) reads
  // deltabar_i D(z_c) / D(z_i) = delta_c.
  [[nodiscard]] virtual double growth_factor(double z) const = 0;
  [[nodiscard]] virtual double redshift_of_growth(double d) const = 0;
  // f = dln D / dln a, the growing mode's velocity factor: its peculiar velocity is
  // -f H r deltabar / 3 (1 in Einstein-de Sitter).
  [[nodiscard]] virtual double growth_rate(double z) const = 0;
  // Omega_Lambda today: with H0, the acceleration Omega_Lambda H0^2 r of the cosmological
  // constant on every shell.
  [[nodiscard]] virtual double omega_lambda() const = 0;
  // Omega_m(z), the matter density over the critical density 3 H^2 / (8 pi G).
  [[nodiscard]] virtual double matter_fraction(double z) const = 0;
  // The virial overdensity Delta_vir over the critical density at z: Bryan & Norman (1998),
  // eq (6), for the flat and the Lambda-free models (18 pi^2 in Einstein-de Sitter).
  [[nodiscard]] double virial_overdensity(double z) const;
  // 3 H(t)^2 / (8 pi G), G = 1.
  [[nodiscard]] double critical_density(double t) const;

  [[nodiscard]] double scale_factor(double t) const { return 1.0 / (1.0 + redshift_of_time(t)); }

 protected:
  // Whether the model has no cosmological constant (which of Bryan & Norman's fits holds).
  [[nodiscard]] virtual bool lambda_free() const = 0;
};

// Omega = 1, no Lambda: a = (t/t0)^(2/3), so H = 2/(3t), t0 = 2/(3 H0),
// t = t0 (1+z)^(-3/2), rho_H = 3 H^2 / (8 pi G) = 1/(6 pi t^2) with G = 1, and D = a.
class EinsteinDeSitter final : public Cosmology {
 public:
  // H0 in code units (see hubble_to_code); throws std::invalid_argument if not positive.
  explicit EinsteinDeSitter(double hubble0_code);

  [[nodiscard]] std::string name() const override { return "einstein-de-sitter"; }
  [[nodiscard]] double hubble0() const override { return h0_; }
  [[nodiscard]] double age() const override { return t0_; }
  [[nodiscard]] double hubble(double t) const override;
  [[nodiscard]] double time_of_redshift(double z) const override;
  [[nodiscard]] double redshift_of_time(double t) const override;
  [[nodiscard]] double background_density(double t) const override;
  [[nodiscard]] double growth_factor(double z) const override;
  [[nodiscard]] double redshift_of_growth(double d) const override;
  [[nodiscard]] double growth_rate(double /*z*/) const override { return 1.0; }
  [[nodiscard]] double matter_fraction(double /*z*/) const override { return 1.0; }
  [[nodiscard]] double omega_lambda() const override { return 0.0; }

 private:
  [[nodiscard]] bool lambda_free() const override { return true; }
  double h0_;
  double t0_;
};

// Matter, a cosmological constant and the curvature they leave, Omega_k = 1 - Omega_m -
// Omega_Lambda, without radiation: H = H0 E(a), E^2 = Omega_m a^-3 + Omega_k a^-2 + Omega_Lambda.
// The age is t(a) = integral_0^a da' / (a' H) and the growing mode Heath's (1977) integral,
// D ~ E(a) integral_0^a da' / (a' E)^3, which holds for any such mixture; both by Gauss-Legendre
// quadrature in s = sqrt(a), where the integrands are smooth down to a = 0, and t(a) inverted by
// Newton's method.
class Friedmann final : public Cosmology {
 public:
  // H0 in code units; Omega_m > 0, Omega_Lambda >= 0, and E^2 > 0 from a = 0 to well past today
  // (a model that recollapses or bounces is refused); throws std::invalid_argument otherwise.
  Friedmann(std::string name, double hubble0_code, double omega_m, double omega_lambda);

  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] double hubble0() const override { return h0_; }
  [[nodiscard]] double age() const override { return t0_; }
  [[nodiscard]] double hubble(double t) const override;
  [[nodiscard]] double time_of_redshift(double z) const override;
  [[nodiscard]] double redshift_of_time(double t) const override;
  [[nodiscard]] double background_density(double t) const override;
  [[nodiscard]] double growth_factor(double z) const override;
  [[nodiscard]] double redshift_of_growth(double d) const override;
  [[nodiscard]] double growth_rate(double z) const override;
  [[nodiscard]] double matter_fraction(double z) const override;

  [[nodiscard]] double omega_lambda() const override { return omega_lambda_; }

 private:
  [[nodiscard]] bool lambda_free() const override { return omega_lambda_ == 0.0; }
  [[nodiscard]] double e_squared(double a) const;
  // a^3 E^2 at a = s^2: Omega_m + Omega_k s^2 + Omega_Lambda s^6, the quadratures' polynomial.
  [[nodiscard]] double cubed_e_squared(double s2) const {
    return omega_m_ + omega_k_ * s2 + omega_lambda_ * s2 * s2 * s2;
  }
  [[nodiscard]] double time_of_scale(double a) const;
  [[nodiscard]] double scale_of_time(double t) const;
  [[nodiscard]] double growth_integral(double a) const;  // integral_0^a da' / (a' E)^3
  [[nodiscard]] double unnormalised_growth(double a) const;
  [[nodiscard]] double growth_rate_at(double a) const;

  std::string name_;
  double h0_, omega_m_, omega_lambda_, omega_k_;
  double t0_ = 0.0, d0_ = 1.0;
  // The last inversion of t(a): a run asks the redshift of one time several times a step.
  mutable double last_t_ = -1.0, last_a_ = 0.0;
};

// H0 = 50 km/s/Mpc was the usual choice when the paper was written (design.md §1).
inline constexpr double kDefaultHubble0_km_s_Mpc = 50.0;

// H0 in km/s/Mpc -> code units: H0 [1/s] times the code time unit.
[[nodiscard]] double hubble_to_code(double h0_km_s_Mpc, const Units& units);

// Parameters of a background model: "eds" (alias "einstein-de-sitter"), which rejects
// omega_m != 1 or omega_lambda != 0 rather than ignoring them; "lcdm", flat (omega_lambda = 1 -
// omega_m); "open", omega_lambda = 0 and omega_m < 1.
struct CosmologyParams {
  std::string model = "eds";
  double h0_km_s_Mpc = kDefaultHubble0_km_s_Mpc;
  double omega_m = 1.0;
  double omega_lambda = 0.0;
};

// A model's own H0 (km/s/Mpc), Omega_m and Omega_Lambda, for the keys an input leaves unset:
// Einstein-de Sitter's are the paper's (H0 = 50); lcdm's Planck 2018's (Planck Collaboration
// 2020, A&A 641, A6, Table 2, TT,TE,EE+lowE+lensing+BAO: H0 = 67.66, Omega_m = 0.3111; its
// Omega_b h^2 = 0.02242 gives Omega_b = 0.04897, kPlanck2018OmegaB, for mixed runs); open's a
// low-density model of the paper's time (Omega_m = 0.3, H0 = 70). Throws std::invalid_argument
// for an unknown model.
struct CosmologyDefaults {
  double h0_km_s_Mpc, omega_m, omega_lambda;
};
inline constexpr double kPlanck2018OmegaB = 0.02242 / (0.6766 * 0.6766);
[[nodiscard]] CosmologyDefaults cosmology_defaults(const std::string& model);

// Factory from a model name; throws std::invalid_argument for an unknown name or parameters
// the model cannot honour.
[[nodiscard]] std::unique_ptr<Cosmology> make_cosmology(const CosmologyParams& params,
                                                        const Units& units);

}  // namespace onion
