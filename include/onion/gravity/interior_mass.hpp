#pragma once
#include "onion/core/state.hpp"

namespace onion::gravity {

// The total mass interior to every gas edge, m_i of eq (9), when the gas is the only
// component: the mass inside the inner wall plus every zone inside the edge. Dark matter
// (a later module) supplies its own function of the same shape, merging its shells in.
void interior_mass_gas_only(State& state);

}  // namespace onion::gravity
