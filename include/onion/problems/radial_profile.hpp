#pragma once
#include <cstddef>
#include <string>
#include <string_view>

#include "onion/core/constants.hpp"
#include "onion/core/state.hpp"
#include "onion/input/options.hpp"
#include "onion/problems/initial_velocity.hpp"
#include "onion/problems/peak_profile.hpp"

// Spherical perturbations of an Einstein-de Sitter background at the initial time t_i, in code
// units (G = 1): the top hat of eq (35), the Gaussian of eq (23) and the mean peak profile of
// eqs (36)-(38). Each is its mean interior overdensity deltabar_i(r) (eq 28), from which the
// enclosed mass, the shells and the growing-mode velocities follow; build_shells turns one into
// gas and dark shells the same way for every profile.
namespace onion::problems {

// The background at t_i: rho_H = 1/(6 pi t_i^2) (eq 26) and H_i = 2/(3 t_i) (eq 24), so that
// (4 pi/3) rho_H = H_i^2/2 and an unperturbed shell has exactly zero energy.
struct Background {
  double t_i = 1.0;
  double rho_H = 1.0 / (6.0 * pi);
  double hubble = 2.0 / 3.0;
  double growth_rate = 1.0;  // f = dln D / dln a at t_i: the growing mode's velocities

  static Background einstein_de_sitter(double t_i);
};

class RadialProfile {
 public:
  explicit RadialProfile(Background background) : bg_(background) {}
  virtual ~RadialProfile() = default;

  [[nodiscard]] const Background& background() const { return bg_; }
  // delta_i(r) (eq 25) and deltabar_i(r) (eq 28).
  [[nodiscard]] virtual double overdensity(double r) const = 0;
  [[nodiscard]] virtual double mean_overdensity(double r) const = 0;
  // (4 pi/3) rho_H r^3 (1 + deltabar_i(r)): total (gas + dark) mass inside r.
  [[nodiscard]] double enclosed_mass(double r) const;
  // The inverse of enclosed_mass, to a relative 1e-15: Newton on dM/dr = 4 pi r^2 rho_H
  // (1 + delta), kept inside a bracket. m >= 0; needs 1 + delta > 0 (M rises with r).
  [[nodiscard]] virtual double radius_enclosing(double m) const;
  // v = H_i r (eq 24), or the linear growing mode v = H_i r (1 - deltabar_i/3) (§4.1).
  [[nodiscard]] double velocity(double r, bool growing_mode) const;

 private:
  Background bg_;
};

// eq (35): delta_i inside R_i, 0 outside.
class Tophat final : public RadialProfile {
 public:
  Tophat(double delta_i, double radius, Background background);
  [[nodiscard]] double overdensity(double r) const override;
  [[nodiscard]] double mean_overdensity(double r) const override;
  [[nodiscard]] double radius_enclosing(double m) const override;  // closed form

 private:
  double delta_i_, radius_;
};

// eq (23): delta_i(r) = delta_0 exp(-r^2/R_i^2); its interior mean (eq 28) in closed form,
// deltabar = delta_0 (3/x^3) [sqrt(pi)/4 erf(x) - (x/2) exp(-x^2)], x = r/R_i.
class GaussianPerturbation final : public RadialProfile {
 public:
  GaussianPerturbation(double delta_0, double radius, Background background);
  [[nodiscard]] double overdensity(double r) const override;
  [[nodiscard]] double mean_overdensity(double r) const override;

 private:
  double delta_0_, radius_;
};

// The mean peak profile of eq (36) scaled to its central contrast delta_p (§4.1), at radii
// s = r / R_f.
class PeakPerturbation final : public RadialProfile {
 public:
  PeakPerturbation(const PeakProfile& shape, double delta_p, double filter_radius,
                   Background background);
  [[nodiscard]] double overdensity(double r) const override;
  [[nodiscard]] double mean_overdensity(double r) const override;

 private:
  PeakProfile shape_;
  double delta_p_, filter_radius_;
};

// Where the shells go and what they carry.
struct ShellLayout {
  std::size_t n_gas = 0;
  std::size_t n_dark = 0;
  double r_min = 0.0;    // the gas's inner wall
  double r_c = 0.0;      // the dark shells' central sphere
  double r_outer = 1.0;  // outer edge of the sphere simulated
  double omega_b = 1.0;  // gas share of every mass ([cosmology] omega_b / omega_m); the dark
                         // shells carry 1 - omega_b
  bool growing_mode = false;
  double u_gas = 0.0;  // initial specific internal energy of the gas, code units
};

// Gas: n_gas zones of equal mass from r_min to r_outer, with the omega_b share of the density,
// edge velocities from the profile (the wall at r_min stays at rest). Dark matter: n_dark
// shells of equal mass carrying the 1 - omega_b share between r_c and r_outer, each at the
// midpoint in mass of its slice, so that with the thin-shell convention (a shell feels half of
// itself, gravity/shells.hpp) its interior mass m_int is the dark mass inside its radius
// exactly. The mass inside r_min (gas share) and inside r_c (dark share) is the core mass. The
// clock starts at t_i, the age of the background.
void build_shells(const RadialProfile& profile, const ShellLayout& layout, State& state);

// The layout of a perturbation's shells from the keys every such problem shares ([initial]
// n_shells, [dark], [cosmology] omega_b, [gas]), with the gas at `temperature` (K).
ShellLayout layout_of(const Options& opts, double r_min, double r_outer, InitialVelocity velocity,
                      double temperature);

// [section] r_outer must lie beyond the gas's wall and, with dark shells, their central sphere;
// throws InputError naming `origin`.
void check_outer_radius(const Options& opts, const std::string& origin, std::string_view section,
                        double r_outer);

}  // namespace onion::problems
