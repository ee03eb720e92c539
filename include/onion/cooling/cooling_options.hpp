#pragma once
#include <string>

#include "onion/cooling/photoionization.hpp"
#include "onion/core/enum_names.hpp"

namespace onion {

// The cooling function: interpolated in tables built once per run, or the equilibrium solved
// at each call.
enum class CoolingMethod { table, direct };
inline constexpr EnumNames<CoolingMethod, 2> cooling_method_names{{"table", "direct"}};

// The UV background: none, a power law J21 (nu/nu_L)^-alpha, a TREECOOL-layout table of the six
// photo rates, or a table of the spectrum J_nu(z).
enum class UvbKind { none, power_law, table, spectrum };
inline constexpr EnumNames<UvbKind, 4> uvb_kind_names{{"none", "powerlaw", "table", "spectrum"}};

// What the UV background does to the gas: both its photoionization (the abundances, and so
// which line cooling there is) and its photoheating; or one of them alone, the other taken as
// without a background (Thoul & Weinberg 1996, §4: which of the two suppresses the cooling).
enum class UvbEffect { both, heating, ionization };
inline constexpr EnumNames<UvbEffect, 3> uvb_effect_names{{"both", "heating", "ionization"}};

// The [cooling] keys: radiative cooling and heating of primordial gas (§2.2). Here rather than
// in input/options.hpp, which gathers every section, so that the cooling layer needs nothing
// above it.
struct CoolingOptions {
  bool enabled = false;  // cool and heat the gas through [energy] integrator
  CoolingMethod method = CoolingMethod::table;
  double hydrogen_fraction = 0.76;  // X, by mass; helium 1 - X
  bool compton = false;             // Compton cooling off the CMB
  double t_cmb = 2.726;             // K, CMB temperature at z = 0
  bool he_excitation = false;       // He (2^3S) collisional excitation, Cen 1992 (not in KWH)
  UvbKind uvb = UvbKind::none;
  std::string uvb_file;  // TREECOOL-layout table ("table") or J_nu(z) ("spectrum")
  double j21 = 1.0;      // power law: J at the Lyman limit, 1e-21 erg/s/cm^2/Hz/sr
  double alpha = 1.0;    // power law: J ~ nu^-alpha
  double z_reion = 6.0;  // power law: zero at z > z_reion
  std::string j21_file;  // power law: a table J_21(z) instead of j21 and z_reion
  UvbEffect uvb_effect = UvbEffect::both;
  cooling::CrossSections cross_sections = cooling::CrossSections::osterbrock;
  double table_t_min = 10.0;           // K
  double table_t_max = 1e9;            // K
  double table_points_per_dex = 50.0;  // nodes per decade of u
  double table_nh_min = 1e-9;          // cm^-3, with a UV background
  double table_nh_max = 1e4;           // cm^-3
  double table_nh_points_per_dex = 10.0;
  double table_max_dln_rate = 0.1;  // redshift slices of a table UV background
};

}  // namespace onion
