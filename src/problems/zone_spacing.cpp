#include "onion/problems/zone_spacing.hpp"

#include <cmath>

#include "onion/core/constants.hpp"

namespace onion::problems {

std::vector<double> uniform_sphere_edges(ZoneSpacing spacing, double r_inner, double r_outer,
                                         std::size_t n, double ratio) {
  std::vector<double> r(n + 1);
  const double nd = static_cast<double>(n);
  const double in3 = r_inner * r_inner * r_inner, out3 = r_outer * r_outer * r_outer;
  double width = (r_outer - r_inner) / nd;  // geometric: the innermost width
  if (spacing == ZoneSpacing::geometric && ratio != 1.0)
    width = (r_outer - r_inner) * (ratio - 1.0) / (std::pow(ratio, nd) - 1.0);
  r[0] = r_inner;
  for (std::size_t i = 1; i < n; ++i) {
    const double f = static_cast<double>(i) / nd;
    switch (spacing) {
      case ZoneSpacing::equal_mass:
        r[i] = std::cbrt(in3 + f * (out3 - in3));
        break;
      case ZoneSpacing::equal_radius:
        r[i] = r_inner + f * (r_outer - r_inner);
        break;
      case ZoneSpacing::geometric:
        r[i] = r[i - 1] + width * std::pow(ratio, static_cast<double>(i - 1));
        break;
    }
  }
  r[n] = r_outer;
  return r;
}

void fill_uniform_sphere(GasState& gas, ZoneSpacing spacing, double r_outer, std::size_t n,
                         double ratio, double density, double u) {
  gas.resize(n);
  gas.r = uniform_sphere_edges(spacing, 0.0, r_outer, n, ratio);
  for (std::size_t i = 0; i < n; ++i) {
    const double r0 = gas.r[i], r1 = gas.r[i + 1];
    gas.rho[i] = density;
    gas.dm[i] = density * 4.0 * pi / 3.0 * (r1 * r1 * r1 - r0 * r0 * r0);
    gas.u[i] = u;
  }
}

}  // namespace onion::problems
