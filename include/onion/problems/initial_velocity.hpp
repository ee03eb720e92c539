#pragma once
#include "onion/core/enum_names.hpp"

namespace onion::problems {

// The initial velocities of a perturbation's shells: the Hubble flow v = H_i r (eq 24) or the
// linear growing mode v = H_i r (1 - deltabar/3) (§4.1).
enum class InitialVelocity { hubble, growing };
inline constexpr EnumNames<InitialVelocity, 2> initial_velocity_names{{"hubble", "growing"}};

}  // namespace onion::problems
