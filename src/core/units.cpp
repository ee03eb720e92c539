#include "onion/core/units.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "onion/core/constants.hpp"

namespace onion {

double Units::time_s() const {
  return std::sqrt(length_cm * length_cm * length_cm / (cgs::G * mass_g));
}
double Units::density_g_cm3() const {
  return mass_g / (length_cm * length_cm * length_cm);
}
double Units::specific_energy_cgs() const {
  return velocity_cm_s() * velocity_cm_s();
}
double Units::pressure_cgs() const {
  return density_g_cm3() * specific_energy_cgs();
}
double Units::energy_erg() const {
  return mass_g * specific_energy_cgs();
}

Units Units::from_cgs(double length, double mass) {
  if (!(length > 0.0) || !(mass > 0.0) || !std::isfinite(length) || !std::isfinite(mass))
    throw std::invalid_argument("units: length and mass must be positive and finite");
  return Units{length, mass};
}

UnitOf code_unit(const char* quantity, double cgs_value, const char* cgs_unit) {
  return {fmt::format("code {} unit = {:.10g} {}", quantity, cgs_value, cgs_unit), cgs_unit,
          cgs_value};
}

UnitOf cgs_unit(const char* unit) {
  return {*unit == '\0' ? "-" : unit, unit, 1.0};
}

}  // namespace onion
