#pragma once
#include <optional>

#include "onion/core/state.hpp"

// The virial sphere of a run at one moment: the largest radius r_vir within which the mean
// density of all the mass (core, gas and dark shells) is Delta_vir times the critical density,
// M_vir = (4 pi / 3) Delta_vir rho_crit r_vir^3, and the circular velocity there,
// V_c = (G M_vir / r_vir)^(1/2) (G = 1). docs/physics.md, "Circular velocity".
namespace onion::analysis {

struct VirialSphere {
  double r = 0.0, m = 0.0, v_c = 0.0;  // code units
};

// None where no radius reaches the density (nothing has collapsed) or every one does (the
// sphere simulated is inside its own virial radius, which it therefore does not show).
[[nodiscard]] std::optional<VirialSphere> virial_sphere(const State& state, double density);

}  // namespace onion::analysis
