#pragma once
#include <cstddef>
#include <vector>

#include "onion/core/state.hpp"

namespace onion::energy {

// §5's pre-heating test: "the gas is held at a finite temperature prior to shocking". Every zone
// whose shell has no shock time yet (t_shock, by shell id; ids, zone to shell) is set to u_hold,
// not floored, so that the infall's adiabatic compression does not heat it either. Returns the
// energy the hold added (negative if it took some), which the caller books in E_rad as negative
// radiation so that E_tot still closes.
double hold_unshocked(GasState& gas, double u_hold, const std::vector<double>& t_shock,
                      const std::vector<std::size_t>& ids);

}  // namespace onion::energy
