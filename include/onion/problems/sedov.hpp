#pragma once
#include "onion/problems/zone_spacing.hpp"

// The problem "sedov": the Sedov-Taylor point explosion. An energy E is put as heat into the
// innermost zones of cold gas of uniform density rho_0 at rest, without gravity; the blast wave
// then follows the similarity solution of Sedov (1959) and Taylor (1950), its shock at
// R = xi_0 (E t^2 / rho_0)^(1/5) (xi_0 = 1.1517 for gamma = 5/3), once it has swept up much
// more than the heated mass (validation/sedov/).
namespace onion::problems {

// [sedov]
struct SedovOptions {
  double density = 1.0;  // rho_0, code units
  double energy = 1.0;   // E, code units
  double u = 1e-10;      // the cold gas's specific energy, code units (0 is allowed)
  double r_outer = 1.2;  // outer radius of the sphere simulated, code length
  long zones = 1;        // E goes into this many innermost zones, by mass ...
  double radius = 0.0;   // ... or, if > 0, into every zone inside this radius
  ZoneSpacing spacing = ZoneSpacing::equal_radius;
  double ratio = 1.0;  // geometric: the ratio of neighbouring zones' widths
};

}  // namespace onion::problems
