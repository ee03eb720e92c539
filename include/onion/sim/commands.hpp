#pragma once
#include <string>
#include <vector>

#include "onion/cooling/cooling_curve.hpp"
#include "onion/energy/parcel.hpp"

// The computations behind `onion cooling-curve` and `onion parcel`, as the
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

}  // namespace onion
