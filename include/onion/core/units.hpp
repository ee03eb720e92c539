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

// What a stored array says of its numbers, in three attributes: `units`, a line for people
// ("code length unit = 2.82e+24 cm"); `unit`, the cgs unit as astropy and unyt parse it ("cm",
// "g/cm**3"; "" for a pure number); and `to_cgs`, the factor that takes the stored values to
// `unit`: value_cgs = value * to_cgs.
struct UnitOf {
  std::string label;
  std::string unit;
  double to_cgs = 1.0;
};

// A quantity stored in code units whose unit is cgs_value of cgs_unit (`unit` above).
UnitOf code_unit(const char* quantity, double cgs_value, const char* cgs_unit);
// A quantity stored in cgs_unit itself ("K"; "" for a pure number, labelled "-").
UnitOf cgs_unit(const char* cgs_unit);

}  // namespace onion
