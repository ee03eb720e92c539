#include "onion/cooling/cooling_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "onion/cooling/cooling_table.hpp"
#include "onion/cooling/primordial_gas.hpp"
#include "onion/core/error.hpp"
#include "onion/core/units.hpp"

namespace onion::cooling {

namespace {

PrimordialGas make_gas(const CoolingOptions& o, double gamma) {
  CoolingPhysics physics;
  physics.composition.hydrogen_fraction = o.hydrogen_fraction;
  physics.gamma = gamma;
  physics.compton = o.compton;
  physics.t_cmb0 = o.t_cmb;
  physics.he_excitation = o.he_excitation;
  physics.uvb_effect = o.uvb_effect;
  UVBackground uvb;
  if (o.uvb == UvbKind::power_law && !o.j21_file.empty()) {
    try {
      uvb = UVBackground::table(read_j21_history(o.j21_file, o.alpha, o.cross_sections));
    } catch (const InputError& e) {
      throw InputError(fmt::format("[cooling] j21_file: {}", e.what()));
    }
  } else if (o.uvb == UvbKind::power_law) {
    uvb = UVBackground::power_law(o.j21, o.alpha, o.z_reion, o.cross_sections);
  } else if (o.uvb == UvbKind::spectrum) {
    if (o.uvb_file.empty())
      throw InputError("[cooling] uvb = \"spectrum\" needs [cooling] uvb_file, a spectrum table");
    try {
      uvb = UVBackground::table(read_spectrum(o.uvb_file, o.cross_sections));
    } catch (const InputError& e) {
      throw InputError(fmt::format("[cooling] uvb_file: {}", e.what()));
    }
  } else if (o.uvb == UvbKind::table) {
    if (o.uvb_file.empty())
      throw InputError(
          "[cooling] uvb = \"table\" needs [cooling] uvb_file, a TREECOOL-layout table");
    try {
      uvb = UVBackground::table(read_treecool(o.uvb_file));
    } catch (const InputError& e) {
      throw InputError(fmt::format("[cooling] uvb_file: {}", e.what()));
    }
  }
  return PrimordialGas(physics, std::move(uvb));
}

TableGrid table_grid(const CoolingOptions& o) {
  TableGrid g;
  g.t_min = o.table_t_min;
  g.t_max = o.table_t_max;
  g.points_per_dex = o.table_points_per_dex;
  g.nh_min = o.table_nh_min;
  g.nh_max = o.table_nh_max;
  g.nh_points_per_dex = o.table_nh_points_per_dex;
  g.max_dln_rate = o.table_max_dln_rate;
  return g;
}

}  // namespace

void throw_bad_density_or_energy(double rho, double u) {
  throw NumericalError(fmt::format(
      "cooling: rho = {} g cm^-3, u = {} erg g^-1: density and specific energy must be finite "
      "and > 0",
      rho, u));
}

void CoolingModel::net_rates(std::span<const double> rho, std::span<const double> u,
                             std::span<NetRate> out) const {
  if (rho.size() != u.size() || out.size() != u.size())
    throw std::invalid_argument("CoolingModel::net_rates: rho, u and out differ in length");
  for (std::size_t i = 0; i < u.size(); ++i) out[i] = net_rate(rho[i], u[i]);
}

double CoolingModel::cooling_time(double rho, double u) const {
  const double net = std::abs(net_rate(rho, u).rate);
  return net > 0.0 ? rho * u / net : std::numeric_limits<double>::infinity();
}

std::unique_ptr<CoolingModel> make_cooling_model(const CoolingOptions& options, double gamma) {
  if (options.method == CoolingMethod::direct)
    return std::make_unique<PrimordialGas>(make_gas(options, gamma));
  return std::make_unique<CoolingTable>(make_gas(options, gamma), table_grid(options));
}

CodeUnitScales CodeUnitScales::from(const Units& units) {
  CodeUnitScales s;
  s.density = units.density_g_cm3();
  s.specific_energy = units.specific_energy_cgs();
  s.rate = units.pressure_cgs() / units.time_s();  // erg cm^-3 per code time
  return s;
}

}  // namespace onion::cooling
