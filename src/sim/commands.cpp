#include "onion/sim/commands.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/problems/problem.hpp"
#include "onion/setup/config.hpp"

namespace onion {

namespace {

Options options_of(const std::string& input, const std::vector<std::string>& sets) {
  return input.empty() ? default_options(sets) : load_options(input, sets);
}

}  // namespace

std::string cooling_curve_csv(const std::string& input, const std::vector<std::string>& sets,
                              cooling::CoolingCurveRequest request) {
  const Options opts = options_of(input, sets);
  request.cooling = opts.cooling;
  request.gamma = opts.gas.gamma;
  std::ostringstream csv;
  cooling::write_cooling_curve(csv, request);
  return csv.str();
}

std::string parcel_csv(const std::string& input, const std::vector<std::string>& sets,
                       energy::ParcelRequest request) {
  const Options opts = options_of(input, sets);
  request.cooling = opts.cooling;
  request.gamma = opts.gas.gamma;
  request.c_cool = opts.scheme.c_cool;
  request.units = {opts.units.length_cm, opts.units.mass_g};
  std::ostringstream csv;
  energy::write_parcel(csv, request);
  return csv.str();
}

std::string cosmology_csv(const std::string& input, const std::vector<std::string>& sets,
                          const CosmologyRequest& request) {
  if (!(request.z_min >= 0.0) || !(request.z_max > request.z_min) || !std::isfinite(request.z_max))
    throw InputError(fmt::format("--z-min {} --z-max {}: need 0 <= z-min < z-max", request.z_min,
                                 request.z_max));
  if (request.points < 2)
    throw InputError(fmt::format("--points {}: need at least 2", request.points));
  std::vector<std::string> overrides;
  if (input.empty()) overrides.emplace_back("initial.profile=peak");  // a run with a background
  overrides.insert(overrides.end(), sets.begin(), sets.end());
  const Options opts = options_of(input, overrides);
  const Units units = problems::run_units(opts);
  const std::unique_ptr<Cosmology> c = problems::run_cosmology(opts);
  const double gyr = units.time_s() / (1e9 * cgs::yr);
  const double km_s_mpc = 1.0 / units.time_s() / (cgs::km / cgs::Mpc);
  const double density = units.mass_g / std::pow(units.length_cm, 3);
  std::ostringstream csv;
  csv << fmt::format("# {}: H0 = {} km/s/Mpc, omega_m = {}, omega_lambda = {}\n", c->name(),
                     opts.cosmology.h0, opts.cosmology.omega_m, opts.cosmology.omega_lambda);
  csv << "z,a,t_gyr,H_km_s_Mpc,D,f,omega_m_z,delta_vir,rho_crit_g_cm3\n";
  const double lo = std::log1p(request.z_min), hi = std::log1p(request.z_max);
  for (int i = 0; i < request.points; ++i) {
    const double z = std::expm1(lo + (hi - lo) * i / (request.points - 1));
    const double t = c->time_of_redshift(z);
    csv << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
                       z, 1.0 / (1.0 + z), t * gyr, c->hubble(t) * km_s_mpc, c->growth_factor(z),
                       c->growth_rate(z), c->matter_fraction(z), c->virial_overdensity(z),
                       c->critical_density(t) * density);
  }
  return csv.str();
}

}  // namespace onion
