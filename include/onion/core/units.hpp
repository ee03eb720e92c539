#pragma once
#include <string>

namespace onion {

// Code units: G = 1 inside the solver. A length and a mass unit in cgs fix everything else;
// the time unit follows from G = 1 as t = sqrt(L^3 / (G M)). cgs appears only at the edges
// (input, output, cooling rates).
struct Units {
  double length_cm = 1.0;
  double mass_g = 1.0;

  [[nodiscard]] double time_s() const;
  [[nodiscard]] double velocity_cm_s() const { return length_cm / time_s(); }
  [[nodiscard]] double density_g_cm3() const;
  [[nodiscard]] double pressure_cgs() const;         // erg cm^-3
  [[nodiscard]] double specific_energy_cgs() const;  // erg g^-1
  [[nodiscard]] double energy_erg() const;

  // Units whose length and mass are given in cgs; throws std::invalid_argument if not positive.
  static Units from_cgs(double length_cm, double mass_g);
};

// The "units" attribute written beside each dataset: the code unit and its cgs value.
std::string unit_label(const char* quantity, double cgs_value, const char* cgs_unit);

}  // namespace onion
