// Uses the installed onion through its public headers: the code units (onion_core and fmt)
// and one gas parcel cooled by the arkode-imex integrator (SUNDIALS), so that the
// link needs the static library's private dependencies from onionConfig.cmake.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "onion/core/constants.hpp"
#include "onion/core/units.hpp"
#include "onion/energy/parcel.hpp"

int main() {
  const onion::Units units = onion::Units::from_cgs(onion::cgs::kpc, 1e10 * onion::cgs::M_sun);
  const double t = units.time_s();
  const double expected =
      std::sqrt(std::pow(onion::cgs::kpc, 3) / (onion::cgs::G * 1e10 * onion::cgs::M_sun));
  std::printf("onion %s: time unit of (1 kpc, 1e10 M_sun) = %.6e s = %.4f Myr\n", ONION_VERSION, t,
              t / (1e6 * onion::cgs::yr));
  std::printf("%s\n", onion::code_unit("time", t, "s").label.c_str());
  if (!(std::abs(t - expected) <= 1e-12 * expected)) {
    std::printf("onion_consumer: time unit %.17g, expected %.17g\n", t, expected);
    return 1;
  }

  onion::energy::ParcelRequest parcel;
  parcel.cooling.enabled = true;
  parcel.integrator.name = "arkode-imex";
  std::ostringstream csv;
  onion::energy::write_parcel(csv, parcel);
  long rows = 0;
  std::istringstream lines(csv.str());
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#' && line[0] != 't') ++rows;
  std::printf("parcel (n_H = 1 cm^-3, 1e6 K to 1.1e4 K, arkode-imex): %ld steps\n", rows - 1);
  if (rows < 2) return 1;
  std::printf("onion_consumer: ok\n");
  return 0;
}
