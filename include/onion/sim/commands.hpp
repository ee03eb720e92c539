#pragma once
#include <string>
#include <vector>

#include "onion/cooling/cooling_curve.hpp"
#include "onion/energy/parcel.hpp"

// The computations behind `onion cooling-curve`, `onion parcel` and `onion cosmology`, as the
// command line and the Python package both ask them: the physics keys of an input file (or the
// defaults, `input` empty) with `sets` (section.key=value) over them, and the CSV text of the
// answer. Throw InputError for bad input, NumericalError when the computation fails.
namespace onion {

// The [cooling] and [gas] keys.
std::string cooling_curve_csv(const std::string& input, const std::vector<std::string>& sets,
                              cooling::CoolingCurveRequest request);
// The [cooling], [gas], [scheme] c_cool and [units] keys.
std::string parcel_csv(const std::string& input, const std::vector<std::string>& sets,
                       energy::ParcelRequest request);

// The [cosmology] background of a peak run (the defaults, or `input`, with `sets` over them)
// at `points` redshifts from z_min to z_max, equally spaced in ln(1 + z): z, a, the age t (Gyr),
// H (km/s/Mpc), the growth factor D (D(0) = 1), f = dln D/dln a, Omega_m(z), Delta_vir (Bryan &
// Norman) and the critical density (g cm^-3).
struct CosmologyRequest {
  double z_min = 0.0, z_max = 30.0;
  int points = 100;
};
std::string cosmology_csv(const std::string& input, const std::vector<std::string>& sets,
                          const CosmologyRequest& request);

}  // namespace onion
