#pragma once
#include "onion/problems/zone_spacing.hpp"

// The problem "noh": Noh's (1987, J. Comput. Phys. 72, 78) spherical implosion. Cold gas of
// uniform density rho_0 falls in at speed v_0 onto the centre, without gravity; a shock runs
// out at v_0 (gamma - 1) / 2 (1/3 for gamma = 5/3), behind it the gas is at rest with
// u = v_0^2 / 2 and rho = rho_0 ((gamma + 1) / (gamma - 1))^3 (64 for gamma = 5/3), and in front
// it is compressed by the infall alone, rho = rho_0 (1 + v_0 t / r)^2 (validation/noh/).
namespace onion::problems {

// [noh]
struct NohOptions {
  double density = 1.0;  // rho_0, code units
  double speed = 1.0;    // v_0 of the infall, code units
  double u = 1e-6;       // the cold gas's specific energy, code units (0 is allowed)
  double r_outer = 1.0;  // outer radius of the sphere simulated, code length
  ZoneSpacing spacing = ZoneSpacing::equal_radius;
  double ratio = 1.0;  // geometric: the ratio of neighbouring zones' widths
};

}  // namespace onion::problems
