#pragma once
#include <span>
#include <string_view>

#include "onion/core/enum_names.hpp"

// Photoionization by a uniform ultraviolet background: cross-sections of H, He and He+, and
// the rates per ion that follow from a spectrum J_nu (KWH eqs 29-31):
//   Gamma_X = int_{nu_X}^inf 4 pi J_nu / (h nu) sigma_X(nu) dnu              (s^-1)
//   eps_X   = int_{nu_X}^inf 4 pi J_nu / (h nu) sigma_X(nu) h (nu - nu_X) dnu  (erg s^-1)
namespace onion::cooling {

enum class Ion { HI = 0, HeI = 1, HeII = 2 };

// Ionization thresholds, eV (Verner et al. 1996, Table 1).
double threshold_ev(Ion ion);

// Which photoionization cross-sections to integrate against.
enum class CrossSections {
  // Osterbrock (1989, eq 2.4 and Table 2.2), as Black (1981) and KWH: the exact hydrogenic
  // cross-section for H and He+, and the fit a_T [beta x^-s + (1 - beta) x^-(s+1)] for He.
  osterbrock,
  // The analytic fits of Verner et al. (1996, ApJ 465, 487, eq 1 and Table 1).
  verner,
};
inline constexpr EnumNames<CrossSections, 2> cross_sections_names{{"osterbrock", "verner"}};

// sigma_X at photon energy E (eV), cm^2; 0 below threshold.
double cross_section(Ion ion, double energy_ev, CrossSections set);

// The six rates that a uniform background sets: photoionization rates per ion (s^-1) and
// photoheating rates per ion (erg s^-1), in the order of the TREECOOL files.
struct PhotoRates {
  double gamma_HI = 0.0, gamma_HeI = 0.0, gamma_HeII = 0.0;
  double heat_HI = 0.0, heat_HeI = 0.0, heat_HeII = 0.0;

  [[nodiscard]] bool any() const {
    return gamma_HI > 0.0 || gamma_HeI > 0.0 || gamma_HeII > 0.0 || heat_HI > 0.0 ||
           heat_HeI > 0.0 || heat_HeII > 0.0;
  }
  [[nodiscard]] PhotoRates scaled(double f) const {
    return {f * gamma_HI, f * gamma_HeI, f * gamma_HeII, f * heat_HI, f * heat_HeI, f * heat_HeII};
  }
  bool operator==(const PhotoRates&) const = default;
};

// The rates of a power-law background J_nu = j21 1e-21 (nu / nu_L)^-alpha
// erg s^-1 cm^-2 Hz^-1 sr^-1 (nu_L the H Lyman limit), integrated numerically to a relative
// accuracy of 1e-12. Requires j21 >= 0 and alpha > -1 (so that the He heating integral, with
// sigma_He ~ nu^-2.05 far above threshold, converges).
PhotoRates power_law_photo_rates(double j21, double alpha, CrossSections set);

// The rates of a tabulated spectrum: J_nu = j21[i] 1e-21 erg s^-1 cm^-2 Hz^-1 sr^-1 at
// nu = nu_over_nu_L[i] nu_L, a power law in nu between neighbouring nodes (J linear in nu
// where one of the two is 0), zero above the last node; each segment integrated in ln nu to a
// relative accuracy of 1e-10. Requires at least 2 nodes, nu_over_nu_L > 0 and increasing,
// j21 finite and >= 0 (throws std::invalid_argument otherwise; read_spectrum checks the file).
PhotoRates spectrum_photo_rates(std::span<const double> nu_over_nu_L, std::span<const double> j21,
                                CrossSections set);

}  // namespace onion::cooling
