#include "onion/core/cosmology.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "onion/core/constants.hpp"

namespace onion {

namespace {
void require_positive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(
        fmt::format("cosmology: {} must be positive and finite, got {}", what, v));
}
}  // namespace

EinsteinDeSitter::EinsteinDeSitter(double hubble0_code) : h0_(hubble0_code), t0_(0.0) {
  require_positive(hubble0_code, "H0");
  t0_ = 2.0 / (3.0 * h0_);
}

double EinsteinDeSitter::hubble(double t) const {
  require_positive(t, "t");
  return 2.0 / (3.0 * t);
}

double EinsteinDeSitter::time_of_redshift(double z) const {
  if (!(z > -1.0)) throw std::invalid_argument(fmt::format("cosmology: z = {} <= -1", z));
  return t0_ * std::pow(1.0 + z, -1.5);
}

double EinsteinDeSitter::redshift_of_time(double t) const {
  require_positive(t, "t");
  return std::pow(t / t0_, -2.0 / 3.0) - 1.0;
}

double EinsteinDeSitter::background_density(double t) const {
  require_positive(t, "t");
  return 1.0 / (6.0 * pi * t * t);
}

double EinsteinDeSitter::growth_factor(double z) const {
  if (!(z > -1.0)) throw std::invalid_argument(fmt::format("cosmology: z = {} <= -1", z));
  return 1.0 / (1.0 + z);
}

double EinsteinDeSitter::redshift_of_growth(double d) const {
  require_positive(d, "growth factor");
  return 1.0 / d - 1.0;
}

double hubble_to_code(double h0_km_s_Mpc, const Units& units) {
  require_positive(h0_km_s_Mpc, "H0");
  return h0_km_s_Mpc * cgs::km / cgs::Mpc * units.time_s();
}

std::unique_ptr<Cosmology> make_cosmology(const CosmologyParams& params, const Units& units) {
  const double h0 = hubble_to_code(params.h0_km_s_Mpc, units);
  if (params.model == "eds" || params.model == "einstein-de-sitter") {
    if (params.omega_m != 1.0 || params.omega_lambda != 0.0)
      throw std::invalid_argument(fmt::format(
          "cosmology: model \"{}\" needs omega_m = 1 and omega_lambda = 0 (got {} and {})",
          params.model, params.omega_m, params.omega_lambda));
    return std::make_unique<EinsteinDeSitter>(h0);
  }
  throw std::invalid_argument(fmt::format(
      "cosmology: unknown model \"{}\" (allowed: eds, einstein-de-sitter)", params.model));
}

}  // namespace onion
