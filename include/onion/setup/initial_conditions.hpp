#pragma once
#include <functional>
#include <map>
#include <string>

#include "onion/core/state.hpp"
#include "onion/gravity/shells.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/setup/options.hpp"
#include "onion/setup/polytrope.hpp"

namespace onion::setup {

hydro::SchemeParams scheme_params(const Options& opts);
hydro::TimestepParams timestep_params(const Options& opts);
// The central sphere of the dark shells: [dark] r_c (negative: the gas's inner wall,
// perturbations.hpp's wall_radius) and centre.
gravity::DarkCentre dark_centre(const Options& opts);

// An initial profile fills the primitive gas arrays (r, v, dm, rho, u) and the core mass; the
// registry maps `[initial] profile` to it. Adding a profile is one function and one line there.
using InitialProfile = std::function<void(const Options&, State&)>;
const std::map<std::string, InitialProfile>& initial_profiles();

// Derived arrays that every profile needs before the first step: edge masses (eq 13),
// interior masses, pressures (eq 4), q = 0 and the accelerations of eq (9) at t^0.
void complete_state(State& state, const hydro::SchemeParams& params);

// Runs the scheme with the damping -v/t_relax for `duration`, then zeroes the velocities and
// restarts the clock: the polytrope's relaxation to the scheme's own equilibrium (§3.1).
void relax(State& state, const Options& opts, double t_relax, double duration);

// The state at t = 0 for `opts`: the chosen profile, completed.
State initial_state(const Options& opts);

// The first `count` radial modes of the relaxed polytrope that `opts` describes (its
// [polytrope] mode ignored): the eigenvalues that a pulsating run must reproduce.
std::vector<RadialMode> polytrope_modes(const Options& opts, std::size_t count);

}  // namespace onion::setup
