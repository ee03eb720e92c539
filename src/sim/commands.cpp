#include "onion/sim/commands.hpp"

#include <sstream>

#include "onion/setup/config.hpp"

namespace onion {

namespace {

Options options_of(const std::string& input, const std::vector<std::string>& sets) {
  return input.empty() ? default_options(sets) : load_options(input, sets);
}

}  // namespace

std::string cooling_curve_csv(const std::string& input, const std::vector<std::string>& sets,
                              cooling::CoolingCurveRequest request) {
  const Options opts = options_of(input, sets);
  request.cooling = opts.cooling;
  request.gamma = opts.gas.gamma;
  std::ostringstream csv;
  cooling::write_cooling_curve(csv, request);
  return csv.str();
}

std::string parcel_csv(const std::string& input, const std::vector<std::string>& sets,
                       energy::ParcelRequest request) {
  const Options opts = options_of(input, sets);
  request.cooling = opts.cooling;
  request.gamma = opts.gas.gamma;
  request.c_cool = opts.scheme.c_cool;
  request.units = {opts.units.length_cm, opts.units.mass_g};
  std::ostringstream csv;
  energy::write_parcel(csv, request);
  return csv.str();
}

}  // namespace onion
