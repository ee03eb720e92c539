#include "onion/analysis/white_frenk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "onion/core/constants.hpp"

namespace onion::analysis {
namespace {
namespace k = onion::cgs;

// Einstein-de Sitter: H = H0 (1+z)^(3/2), rho_H = 3 H^2 / (8 pi G), t = 2 / (3 H).
double hubble_s(double h0_km_s_mpc, double z) {
  return h0_km_s_mpc * k::km / k::Mpc * std::pow(1.0 + z, 1.5);
}

// T = mu m_p V_c^2 / (2 k) with mu of the equilibrium at (rho, T): mu falls from 1.22 to 0.59
// across the ionization of hydrogen, so iterate on u = 3 k T / (2 mu m_p) until T repeats.
void virial_temperature(double rho, double v_c, const cooling::CoolingModel& cooling,
                        WhiteFrenkEstimate& e) {
  double mu = 0.59;
  for (int it = 0; it < 200; ++it) {
    const double t_vir = mu * k::m_p * v_c * v_c / (2.0 * k::k_B);
    const double u = 1.5 * k::k_B * t_vir / (mu * k::m_p);
    const double mu_next = cooling.evaluate(rho, u).mu;
    e.temperature = t_vir;
    e.mu = mu;
    if (std::abs(mu_next - mu) <= 1e-12 * mu) return;
    mu = 0.5 * (mu + mu_next);  // damped: at the ionization edge mu(T) is steep
  }
}

}  // namespace

WhiteFrenkEstimate white_frenk(const WhiteFrenkHalo& halo, cooling::CoolingModel& cooling) {
  if (!(halo.total_mass_msun > 0.0) || !(halo.gas_fraction > 0.0 && halo.gas_fraction <= 1.0))
    throw std::invalid_argument("white_frenk: mass must be > 0 and gas fraction in (0, 1]");
  cooling.set_redshift(halo.z);
  WhiteFrenkEstimate e;
  const double h = hubble_s(halo.hubble0_km_s_Mpc, halo.z);
  const double rho_background = 3.0 * h * h / (8.0 * onion::pi * k::G);
  const double mass = halo.total_mass_msun * k::M_sun;
  e.r_vir_cm = std::cbrt(3.0 * mass / (4.0 * onion::pi * halo.overdensity * rho_background));
  e.v_c_cm_s = std::sqrt(k::G * mass / e.r_vir_cm);
  e.t_available_s = 2.0 / (3.0 * h);
  const double rho_gas = halo.gas_fraction * e.v_c_cm_s * e.v_c_cm_s /
                         (4.0 * onion::pi * k::G * e.r_vir_cm * e.r_vir_cm);
  virial_temperature(rho_gas, e.v_c_cm_s, cooling, e);
  const double u = 1.5 * k::k_B * e.temperature / (e.mu * k::m_p);
  const double net = cooling.net_rate(rho_gas, u).rate;
  e.t_cool_vir_s = net < 0.0 ? rho_gas * u / -net : std::numeric_limits<double>::infinity();
  e.r_cool_over_r_vir = std::sqrt(e.t_available_s / e.t_cool_vir_s);
  e.cooled_gas_msun = halo.gas_fraction * halo.total_mass_msun * std::min(1.0, e.r_cool_over_r_vir);
  return e;
}

void write_white_frenk(std::ostream& out, WhiteFrenkHalo halo, cooling::CoolingModel& cooling,
                       double log10_from, double log10_to, double step) {
  out << fmt::format(
      "# onion white-frenk: White & Frenk (1991) cooled gas of a singular isothermal halo, z = {}, "
      "f_g = {}, H0 = {} km/s/Mpc, overdensity {}\n",
      halo.z, halo.gas_fraction, halo.hubble0_km_s_Mpc, halo.overdensity);
  out << "M_total_msun,M_gas_msun,r_vir_kpc,V_c_km_s,T_vir_K,mu,t_cool_vir_s,t_available_s,r_cool_"
         "over_r_vir,"
         "M_cool_msun\n";
  const long n = std::lround(std::floor((log10_to - log10_from) / step + 1e-9)) + 1;
  for (long i = 0; i < n; ++i) {
    halo.total_mass_msun = std::pow(10.0, log10_from + static_cast<double>(i) * step);
    const WhiteFrenkEstimate e = white_frenk(halo, cooling);
    out << fmt::format(
        "{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n",
        halo.total_mass_msun, halo.gas_fraction * halo.total_mass_msun, e.r_vir_cm / k::kpc,
        e.v_c_cm_s / k::km, e.temperature, e.mu, e.t_cool_vir_s, e.t_available_s,
        e.r_cool_over_r_vir, e.cooled_gas_msun);
  }
}

}  // namespace onion::analysis
