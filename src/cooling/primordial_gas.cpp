#include "onion/cooling/primordial_gas.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "brent.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"

namespace onion::cooling {

std::array<double, 15> process_values(const ProcessRates& r) {
  return {r.ci_HI,  r.ci_HeI,  r.ci_HeII, r.rec_HII, r.rec_HeII, r.rec_HeIII, r.diel_HeII, r.ex_HI,
          r.ex_HeI, r.ex_HeII, r.ff,      r.compton, r.heat_HI,  r.heat_HeI,  r.heat_HeII};
}

PrimordialGas::PrimordialGas(CoolingPhysics physics, UVBackground uvb)
    : physics_(physics), uvb_(std::move(uvb)) {
  const double X = physics_.composition.hydrogen_fraction;
  if (!(X > 0.0 && X <= 1.0))
    throw std::invalid_argument(fmt::format("hydrogen mass fraction {} must be in (0, 1]", X));
  if (!(physics_.gamma > 1.0))
    throw std::invalid_argument(fmt::format("gamma = {} must be > 1", physics_.gamma));
  set_redshift(0.0);
}

void PrimordialGas::set_redshift(double z) {
  if (!(z > -1.0) || !std::isfinite(z))
    throw std::invalid_argument(fmt::format("cooling: redshift z = {} must be finite and > -1", z));
  z_ = z;
  photo_ = uvb_.rates(z);
}

double PrimordialGas::mu_neutral() const {
  const Composition& c = physics_.composition;
  return 1.0 / (c.hydrogen_fraction * (1.0 + c.helium_per_hydrogen()));
}

double PrimordialGas::mu_ionized() const {
  const Composition& c = physics_.composition;
  return 1.0 / (c.hydrogen_fraction * (2.0 + 3.0 * c.helium_per_hydrogen()));
}

ThermalState PrimordialGas::state(double n_H, double T, const PhotoRates& photo,
                                  double compton_z) const {
  const Composition& comp = physics_.composition;
  const RateCoefficients k = rate_coefficients(T);
  ThermalState s;
  s.n_H = n_H;
  s.T = T;
  s.rho = n_H * cgs::m_p / comp.hydrogen_fraction;
  s.x = ionization_equilibrium(n_H, k, photo, comp);
  s.mu = mean_molecular_weight(s.x, comp);
  s.u = cgs::k_B * T / ((physics_.gamma - 1.0) * s.mu * cgs::m_p);  // eq (4) with p = n k T

  // The cooling processes' abundances: the background's, or with uvb_effect = "heating" those
  // of collisional equilibrium, as if it had not ionized the gas.
  const Abundances x = physics_.uvb_effect == UvbEffect::heating
                           ? ionization_equilibrium(n_H, k, PhotoRates{}, comp)
                           : s.x;
  const double ne = x.e * n_H;
  const double n_HI = x.HI * n_H, n_HII = x.HII * n_H;
  const double n_HeI = x.HeI * n_H, n_HeII = x.HeII * n_H, n_HeIII = x.HeIII * n_H;
  ProcessRates& r = s.rates;
  r.ci_HI = k.ci_HI * ne * n_HI;
  r.ci_HeI = k.ci_HeI * ne * n_HeI;
  r.ci_HeII = k.ci_HeII * ne * n_HeII;
  r.rec_HII = k.rec_HII * ne * n_HII;
  r.rec_HeII = k.rec_HeII * ne * n_HeII;
  r.rec_HeIII = k.rec_HeIII * ne * n_HeIII;
  r.diel_HeII = k.diel_HeII * ne * n_HeII;
  r.ex_HI = k.ex_HI * ne * n_HI;
  r.ex_HeII = k.ex_HeII * ne * n_HeII;
  r.ex_HeI = physics_.he_excitation ? k.ex_HeI * ne * ne * n_HeII : 0.0;
  r.ff = k.ff * ne * (n_HII + n_HeII + 4.0 * n_HeIII);
  r.compton = physics_.compton && !std::isnan(compton_z)
                  ? compton_cooling_per_electron(T, compton_z, physics_.t_cmb0) * ne
                  : 0.0;
  if (physics_.uvb_effect != UvbEffect::ionization) {  // of the background's abundances
    r.heat_HI = s.x.HI * n_H * photo.heat_HI;          // KWH eq 31
    r.heat_HeI = s.x.HeI * n_H * photo.heat_HeI;
    r.heat_HeII = s.x.HeII * n_H * photo.heat_HeII;
  }
  return s;
}

double PrimordialGas::log_specific_energy(double n_H, double T, const PhotoRates& photo,
                                          Abundances* x) const {
  const Abundances a =
      ionization_equilibrium(n_H, rate_coefficients(T), photo, physics_.composition);
  if (x) *x = a;
  const double mu = mean_molecular_weight(a, physics_.composition);
  return std::log(cgs::k_B * T / ((physics_.gamma - 1.0) * mu * cgs::m_p));
}

double PrimordialGas::solve_temperature(double n_H, double u, const PhotoRates& photo,
                                        double lnT_lo, double lnT_hi) const {
  const double ln_u = std::log(u);
  const auto f = [&](double lnT) { return log_specific_energy(n_H, std::exp(lnT), photo) - ln_u; };
  int evaluations = 0;
  if (std::isfinite(lnT_lo) && std::isfinite(lnT_hi) && lnT_lo < lnT_hi) {
    const double f_lo = f(lnT_lo), f_hi = f(lnT_hi);
    if (f_lo <= 0.0 && f_hi >= 0.0)
      return std::exp(detail::brent(f, lnT_lo, lnT_hi, f_lo, f_hi, 1e-14, &evaluations));
  }
  // T = (gamma - 1) mu m_p u / k_B with mu between its ionized and neutral values; widened by
  // 1e-12 so that rounding cannot lose the sign change at either end.
  const double c = (physics_.gamma - 1.0) * cgs::m_p * u / cgs::k_B;
  const double lo = std::log(c * mu_ionized()) - 1e-12;
  const double hi = std::log(c * mu_neutral()) + 1e-12;
  return std::exp(detail::brent(f, lo, hi, f(lo), f(hi), 1e-14, &evaluations));
}

double PrimordialGas::specific_energy(double rho, double T) const {
  if (!(rho > 0.0) || !std::isfinite(rho) || !(T > 0.0) || !std::isfinite(T))
    throw NumericalError(fmt::format(
        "cooling: rho = {} g cm^-3, T = {} K: density and temperature must be finite and > 0", rho,
        T));
  return std::exp(log_specific_energy(hydrogen_density(rho), T, photo_));
}

ThermalState PrimordialGas::at_temperature(double rho, double T) const {
  if (!(rho > 0.0) || !std::isfinite(rho) || !(T > 0.0) || !std::isfinite(T))
    throw NumericalError(fmt::format(
        "cooling: rho = {} g cm^-3, T = {} K: density and temperature must be finite and > 0", rho,
        T));
  return state(hydrogen_density(rho), T, photo_, z_);
}

double PrimordialGas::temperature(double rho, double u) const {
  check_density_and_energy(rho, u);
  return solve_temperature(hydrogen_density(rho), u, photo_);
}

ThermalState PrimordialGas::at_energy(double rho, double u) const {
  const double T = temperature(rho, u);
  ThermalState s = state(hydrogen_density(rho), T, photo_, z_);
  s.u = u;
  return s;
}

NetRate PrimordialGas::net_rate(double rho, double u) const {
  constexpr double h = 1e-5;
  const double up = u * std::exp(h), down = u * std::exp(-h);
  const double plus = at_energy(rho, up).net(), minus = at_energy(rho, down).net();
  return {at_energy(rho, u).net(), (plus - minus) / (up - down)};
}

ThermalSummary PrimordialGas::evaluate(double rho, double u) const {
  const ThermalState s = at_energy(rho, u);
  ThermalSummary out;
  out.T = s.T;
  out.mu = s.mu;
  out.x_e = s.x.e;
  out.cooling = s.rates.cooling();
  out.heating = s.rates.heating();
  out.net = net_rate(rho, u);
  return out;
}

}  // namespace onion::cooling
