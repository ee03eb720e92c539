#pragma once
#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include "onion/cooling/cooling_model.hpp"
#include "onion/cooling/equilibrium.hpp"
#include "onion/cooling/rates.hpp"
#include "onion/cooling/uv_background.hpp"
#include "onion/core/constants.hpp"

// Primordial gas in ionization equilibrium (§2.2), evaluated directly: abundances, the cooling
// and heating rates of every process, u <-> T with mu from the equilibrium abundances, and the
// net rate. This is the reference that the tables are measured against, and the "direct"
// cooling model.
namespace onion::cooling {

// The physics that the [cooling] keys choose.
struct CoolingPhysics {
  Composition composition;
  double gamma = 5.0 / 3.0;
  bool compton = false;        // Compton cooling off the CMB
  double t_cmb0 = 2.726;       // K, CMB temperature at z = 0
  bool he_excitation = false;  // collisional excitation of He (Cen 1992), not in KWH Table 2
  // heating: the background's abundances, mu and photoheating, but the cooling of collisional
  // equilibrium (no background); ionization: the background's abundances and cooling without
  // its photoheating.
  UvbEffect uvb_effect = UvbEffect::both;
};

// Rate of each process, erg cm^-3 s^-1, at one density, temperature and redshift.
struct ProcessRates {
  // Cooling (Lambda), in the order of the paper's Fig 1 caption.
  double ci_HI = 0.0, ci_HeI = 0.0, ci_HeII = 0.0;        // collisional ionization
  double rec_HII = 0.0, rec_HeII = 0.0, rec_HeIII = 0.0;  // recombination to H, He, He+
  double diel_HeII = 0.0;                                 // dielectronic recombination of He+
  double ex_HI = 0.0, ex_HeI = 0.0, ex_HeII = 0.0;        // collisional excitation
  double ff = 0.0;                                        // bremsstrahlung
  double compton = 0.0;                                   // Compton (< 0 below T_CMB)
  // Heating (Gamma): photoionization of H, He, He+.
  double heat_HI = 0.0, heat_HeI = 0.0, heat_HeII = 0.0;

  // Lambda of the two-body processes (all but Compton and the n_e^2 n_He+ excitation of He).
  [[nodiscard]] double two_body() const {
    return ci_HI + ci_HeI + ci_HeII + rec_HII + rec_HeII + rec_HeIII + diel_HeII + ex_HI + ex_HeII +
           ff;
  }
  [[nodiscard]] double cooling() const { return two_body() + ex_HeI + compton; }
  [[nodiscard]] double heating() const { return heat_HI + heat_HeI + heat_HeII; }
  [[nodiscard]] double net() const { return heating() - cooling(); }
};

// The processes by name, as the columns of `onion cooling-curve`.
inline constexpr std::array<std::string_view, 15> process_names = {
    "ci_HI",  "ci_HeI",  "ci_HeII", "rec_HII", "rec_HeII", "rec_HeIII", "diel_HeII", "ex_HI",
    "ex_HeI", "ex_HeII", "ff",      "compton", "heat_HI",  "heat_HeI",  "heat_HeII"};
std::array<double, 15> process_values(const ProcessRates& r);

// Everything about gas at one (rho, T) or (rho, u).
struct ThermalState {
  double rho = 0.0;  // g cm^-3
  double n_H = 0.0;  // cm^-3
  double T = 0.0;    // K
  double u = 0.0;    // erg g^-1
  double mu = 0.0;
  Abundances x;
  ProcessRates rates;

  [[nodiscard]] double net() const { return rates.net(); }
  // rho u / |Gamma - Lambda|, s.
  [[nodiscard]] double cooling_time() const {
    const double net_rate = std::abs(rates.net());
    return net_rate > 0.0 ? rho * u / net_rate : std::numeric_limits<double>::infinity();
  }
};

class PrimordialGas : public CoolingModel {
 public:
  PrimordialGas(CoolingPhysics physics, UVBackground uvb);

  void set_redshift(double z) override;
  [[nodiscard]] double redshift() const override { return z_; }
  [[nodiscard]] bool depends_on_redshift() const override {
    return physics_.compton || uvb_.enabled();
  }
  [[nodiscard]] const PhotoRates& photo_rates() const { return photo_; }

  // n_H = X rho / m_p, the paper's n_H = 0.76 rho / m_p.
  [[nodiscard]] double hydrogen_density(double rho) const {
    return physics_.composition.hydrogen_fraction * rho / cgs::m_p;
  }
  // u = k_B T / ((gamma - 1) mu m_p) with mu = mu(n_H, T) from the equilibrium.
  [[nodiscard]] double specific_energy(double rho, double T) const;

  // The state at given density and temperature, at the current redshift.
  [[nodiscard]] ThermalState at_temperature(double rho, double T) const;
  // The state at given density and specific energy: T solved from u (see temperature()).
  [[nodiscard]] ThermalState at_energy(double rho, double u) const;

  // T such that (gamma - 1) mu(n_H, T) m_p u / k_B = T. ln u(ln T) is increasing, and mu lies
  // between its fully ionized and its neutral value, which brackets T within a factor 2.07;
  // Brent's method in ln T then converges to machine precision (about 10 evaluations).
  [[nodiscard]] double temperature(double rho, double u) const override;

  // d/du by a central difference in ln u (relative step 1e-5), accurate to about 1e-9.
  [[nodiscard]] NetRate net_rate(double rho, double u) const override;
  [[nodiscard]] ThermalSummary evaluate(double rho, double u) const override;
  [[nodiscard]] std::string_view name() const override { return "direct"; }

  // The building blocks, at given photoionization rates rather than the current redshift's
  // (the tables evaluate the background at their own redshift nodes). `compton_z` is the
  // redshift of the CMB; NaN leaves the Compton term out.
  [[nodiscard]] ThermalState state(double n_H, double T, const PhotoRates& photo,
                                   double compton_z) const;
  // T from u at n_H, searched in [lnT_lo, lnT_hi] if that brackets it, else in the full bracket.
  [[nodiscard]] double solve_temperature(double n_H, double u, const PhotoRates& photo,
                                         double lnT_lo = std::nan(""),
                                         double lnT_hi = std::nan("")) const;
  // ln u at (n_H, T) and the abundances it uses.
  [[nodiscard]] double log_specific_energy(double n_H, double T, const PhotoRates& photo,
                                           Abundances* x = nullptr) const;

  [[nodiscard]] const CoolingPhysics& physics() const { return physics_; }
  [[nodiscard]] const UVBackground& uv_background() const { return uvb_; }
  // mu of neutral and of fully ionized gas.
  [[nodiscard]] double mu_neutral() const;
  [[nodiscard]] double mu_ionized() const;

 private:
  CoolingPhysics physics_;
  UVBackground uvb_;
  double z_ = 0.0;
  PhotoRates photo_;
};

}  // namespace onion::cooling
