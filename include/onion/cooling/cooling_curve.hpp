#pragma once
#include <cstddef>
#include <ostream>

#include "onion/cooling/cooling_options.hpp"

// The data of the paper's Fig 1 and more, for `onion cooling-curve`: at one hydrogen density
// and redshift, on a grid of temperatures, the equilibrium abundances, mu, the cooling rate of
// every process and the heating, all divided by n_H^2, the net rate and the cooling time.
namespace onion::cooling {

// The temperatures and densities cooling-curve and parcel (energy/parcel.hpp) accept. The rates
// are fits for optically thin atomic gas: past kT = m_e c^2 (6e9 K) they are extrapolations,
// allowed up to 1e12 K to show their asymptotes (validation/cooled_mass/fig11.py reads to
// 1e11 K); at 1e300 K u overflows. 1e-12 to 1e12 cm^-3 spans the intergalactic medium to far
// past where molecules and opacity, which the rates lack, take over; at 1e-300 rho underflows.
inline constexpr double max_temperature_K = 1e12;
inline constexpr double min_n_H = 1e-12, max_n_H = 1e12;  // cm^-3

struct CoolingCurveRequest {
  double n_H = 1.0;  // cm^-3
  double z = 0.0;
  double t_min = 1e3;  // K
  double t_max = 1e9;  // K
  double points_per_dex = 100.0;
  CoolingOptions cooling;  // the physics, the UV background and the method
  double gamma = 5.0 / 3.0;
};

// Writes the curve as CSV: three '#' comment lines (what was computed, the photoionization
// and photoheating rates per ion at z, and the units), a header
// line, one row per temperature. Columns: T, u, mu, x_e, x_HI, x_HII, x_HeI, x_HeII, x_HeIII
// (per n_H), cooling, heating, net (Gamma - Lambda), each process of process_names, all per
// n_H^2, t_cool and dnet_du (per n_H^2), all from the direct evaluation; with cooling.method =
// "table" also the table's T, mu, x_e, cooling, heating, net and dnet_du at the same (rho, u),
// as columns *_table. Throws InputError for a request out of range (n_H <= 0, z <= -1, ...).
void write_cooling_curve(std::ostream& out, const CoolingCurveRequest& request);

}  // namespace onion::cooling
