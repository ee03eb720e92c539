#include "onion/setup/tophat.hpp"

#include <algorithm>
#include <cmath>

#include "onion/core/constants.hpp"
#include "onion/core/units.hpp"

namespace onion::setup {

namespace {

double shell_volume(double r0, double r1) { return 4.0 * pi / 3.0 * (r1 * r1 * r1 - r0 * r0 * r0); }

}  // namespace

double Tophat::rho_H() const { return 1.0 / (6.0 * pi * t_i * t_i); }  // eq (26)

double Tophat::hubble() const { return 2.0 / (3.0 * t_i); }  // eq (24)

double Tophat::enclosed_mass(double r) const {
  const double inner = std::min(r, radius);
  return 4.0 * pi / 3.0 * rho_H() * (r * r * r + delta_i * inner * inner * inner);  // eq (35)
}

double Tophat::radius_enclosing(double m) const {
  const double a = 4.0 * pi / 3.0 * rho_H();
  const double m_hat = a * (1.0 + delta_i) * radius * radius * radius;
  if (m <= m_hat) return std::cbrt(m / (a * (1.0 + delta_i)));
  return std::cbrt(m / a - delta_i * radius * radius * radius);
}

double Tophat::mean_overdensity(double r) const {
  if (r <= radius) return delta_i;
  const double x = radius / r;
  return delta_i * x * x * x;  // eq (28)
}

double Tophat::velocity(double r, bool growing_mode) const {
  const double v = hubble() * r;  // eq (24)
  return growing_mode ? v * (1.0 - mean_overdensity(r) / 3.0) : v;  // §4.1
}

void tophat_profile(const Options& opts, State& state) {
  const TophatOptions& to = opts.tophat;
  const Tophat hat{to.delta_i, to.radius, to.t_i};
  const bool growing = to.velocity == "growing";
  const double omega_b = opts.cosmology.omega_b, omega_d = 1.0 - omega_b;
  const double r_min = opts.boundary.r_min;
  const double r_c = opts.dark.r_c < 0.0 ? r_min : opts.dark.r_c;
  const double m_outer = hat.enclosed_mass(to.r_outer);
  // The clock starts at t_i: code time is the age of the Einstein-de Sitter background, so that
  // [run] t_end, snapshot times and the t of eqs (27)-(34) are the same time.
  state.t = to.t_i;

  // Gas: equal-mass zones between the wall and r_outer.
  const auto n_gas = static_cast<std::size_t>(opts.initial.n_shells);
  GasState& gas = state.gas;
  gas.resize(n_gas);
  const double m_wall = hat.enclosed_mass(r_min);
  state.core_mass = n_gas > 0 ? omega_b * m_wall : 0.0;
  if (n_gas > 0) {
    const Units units = Units::from_cgs(opts.units.length_cm, opts.units.mass_g);
    const double u = cgs::k_B * to.temperature /
                     ((opts.gas.gamma - 1.0) * opts.gas.mu * cgs::m_p) / units.specific_energy_cgs();
    const double n = static_cast<double>(n_gas);
    gas.r.front() = r_min;
    gas.r.back() = to.r_outer;
    for (std::size_t i = 1; i < n_gas; ++i)
      gas.r[i] = hat.radius_enclosing(m_wall + (m_outer - m_wall) * static_cast<double>(i) / n);
    for (std::size_t i = 0; i <= n_gas; ++i) gas.v[i] = hat.velocity(gas.r[i], growing);
    const double dm = omega_b * (m_outer - m_wall) / n;
    for (std::size_t i = 0; i < n_gas; ++i) {
      gas.dm[i] = dm;
      gas.rho[i] = dm / shell_volume(gas.r[i], gas.r[i + 1]);  // eq (11)
      gas.u[i] = u;
    }
  }

  // Dark matter: equal-mass shells between r_c and r_outer, at the midpoints in mass.
  const auto n_dark = static_cast<std::size_t>(opts.dark.n_shells);
  DarkShells& dark = state.dark;
  dark.resize(n_dark);
  if (n_dark > 0) {
    const double m_c = hat.enclosed_mass(r_c);
    state.core_mass += omega_d * m_c;
    const double n = static_cast<double>(n_dark);
    for (std::size_t j = 0; j < n_dark; ++j) {
      const double r = hat.radius_enclosing(m_c + (m_outer - m_c) * (static_cast<double>(j) + 0.5) / n);
      dark.r[j] = r;
      dark.v[j] = hat.velocity(r, growing);
      dark.m[j] = omega_d * (m_outer - m_c) / n;
    }
  }
}

}  // namespace onion::setup
