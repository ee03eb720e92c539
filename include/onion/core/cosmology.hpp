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

  [[nodiscard]] double scale_factor(double t) const { return 1.0 / (1.0 + redshift_of_time(t)); }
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

 private:
  double h0_;
  double t0_;
};

// H0 = 50 km/s/Mpc was the usual choice when the paper was written (design.md §1).
inline constexpr double kDefaultHubble0_km_s_Mpc = 50.0;

// H0 in km/s/Mpc -> code units: H0 [1/s] times the code time unit.
[[nodiscard]] double hubble_to_code(double h0_km_s_Mpc, const Units& units);

// Parameters of a background model. Only "eds" (alias "einstein-de-sitter") exists now; the
// density parameters are carried so that an "open" or "lambda" model can be added without
// changing callers. EdS rejects omega_m != 1 or omega_lambda != 0 rather than ignoring them.
struct CosmologyParams {
  std::string model = "eds";
  double h0_km_s_Mpc = kDefaultHubble0_km_s_Mpc;
  double omega_m = 1.0;
  double omega_lambda = 0.0;
};

// Factory from a model name; throws std::invalid_argument for an unknown name or parameters
// the model cannot honour.
[[nodiscard]] std::unique_ptr<Cosmology> make_cosmology(const CosmologyParams& params,
                                                        const Units& units);

}  // namespace onion
