#pragma once
#include <limits>
#include <memory>
#include <span>
#include <string_view>

#include "onion/cooling/cooling_options.hpp"

// The interface through which the energy integrators see radiative cooling and heating: the
// net rate (Gamma - Lambda) per unit volume of gas of density rho and specific internal energy
// u at the current redshift, its derivative with respect to u for implicit integrators, and
// the temperature. cgs throughout (rho in g cm^-3, u in erg g^-1, rates in erg cm^-3 s^-1);
// callers convert from code units (CodeUnitScales below).
//
// Two models implement it: "direct" (PrimordialGas: the equilibrium solved at every call, the
// reference) and "table" (CoolingTable: interpolation in tables built once per run, the one
// the step loop uses). A new model is one class and one line in make_cooling_model's registry.
// Evaluation is const and may run on several threads at once; set_redshift may not (a table
// background builds its redshift slices there).
namespace onion {
struct Units;
}

namespace onion::cooling {

struct NetRate {
  double rate = 0.0;       // Gamma - Lambda, erg cm^-3 s^-1 (negative when the gas cools)
  double d_rate_du = 0.0;  // d(Gamma - Lambda)/du at fixed rho, g cm^-3 s^-1
};

// What the CSV of `onion cooling-curve` and the diagnostics need beyond the net rate.
struct ThermalSummary {
  double T = 0.0;        // K
  double mu = 0.0;       // mean molecular weight
  double x_e = 0.0;      // n_e / n_H
  double cooling = 0.0;  // Lambda, erg cm^-3 s^-1 (Compton included; negative if it heats)
  double heating = 0.0;  // Gamma (photoheating), erg cm^-3 s^-1
  NetRate net;
};

class CoolingModel {
 public:
  virtual ~CoolingModel() = default;

  // The redshift for the UV background and the Compton term; call it before evaluating.
  virtual void set_redshift(double z) = 0;
  [[nodiscard]] virtual double redshift() const = 0;
  // Whether the rates at one (rho, u) can differ from one redshift to another (the Compton
  // term, a UV background): where not, a rate evaluated at one redshift holds at all
  // (energy::RateMemo keeps rates across steps on that ground).
  [[nodiscard]] virtual bool depends_on_redshift() const { return true; }

  // Both throw NumericalError unless rho and u are finite and > 0.
  [[nodiscard]] virtual NetRate net_rate(double rho, double u) const = 0;
  // The same for many zones at once, out[i] = net_rate(rho[i], u[i]) bit for bit (spans of one
  // length, else std::invalid_argument): a model may overlap the zones' work (the table does,
  // CoolingTable::net_rates); this default calls net_rate in turn.
  virtual void net_rates(std::span<const double> rho, std::span<const double> u,
                         std::span<NetRate> out) const;
  [[nodiscard]] virtual double temperature(double rho, double u) const = 0;
  [[nodiscard]] virtual ThermalSummary evaluate(double rho, double u) const = 0;

  // t_cool = rho u / |Gamma - Lambda| (eq 21 without c_c); infinite where the net rate is 0.
  [[nodiscard]] double cooling_time(double rho, double u) const;

  [[nodiscard]] virtual std::string_view name() const = 0;
};

// The model that [cooling] method names, with gamma from [gas]. Throws InputError for a UV
// background table that cannot be read or parsed (the message names [cooling] uvb_file).
std::unique_ptr<CoolingModel> make_cooling_model(const CoolingOptions& options, double gamma);

// Factors from code units to cgs for the cooling interface: rho_cgs = rho * density,
// u_cgs = u * specific_energy, and a rate in erg cm^-3 s^-1 divided by `rate` is in code
// energy per code volume per code time.
struct CodeUnitScales {
  double density = 1.0, specific_energy = 1.0, rate = 1.0;
  static CodeUnitScales from(const Units& units);
};

// Throws NumericalError naming rho and u unless both are finite and > 0.
[[noreturn]] void throw_bad_density_or_energy(double rho, double u);
inline void check_density_and_energy(double rho, double u) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!(rho > 0.0 && rho < inf) || !(u > 0.0 && u < inf)) [[unlikely]]  // NaN fails both
    throw_bad_density_or_energy(rho, u);
}

}  // namespace onion::cooling
