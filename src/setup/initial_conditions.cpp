#include "onion/setup/initial_conditions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "onion/core/error.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/gravity/shells.hpp"
#include "onion/setup/perturbations.hpp"
#include "onion/setup/polytrope.hpp"
#include "onion/setup/table_profile.hpp"

namespace onion::setup {

hydro::SchemeParams scheme_params(const Options& opts) {
  hydro::SchemeParams p;
  p.gamma = opts.gas.gamma;
  p.c_q = opts.scheme.c_q;
  p.p_ext = opts.boundary.outer == "pressure" ? opts.boundary.p_ext : 0.0;
  p.gravity = opts.run.gravity;
  return p;
}

hydro::TimestepParams timestep_params(const Options& opts) {
  hydro::TimestepParams p;
  p.c_dyn = opts.scheme.c_dyn;
  p.c_courant = opts.scheme.c_courant;
  p.c_cool = opts.scheme.c_cool;
  p.c_vel = opts.scheme.c_vel;
  p.c_acc = opts.scheme.c_acc;
  p.gamma = opts.gas.gamma;
  p.gravity = opts.run.gravity;
  p.dt_max =
      opts.scheme.dt_max > 0.0 ? opts.scheme.dt_max : std::numeric_limits<double>::infinity();
  return p;
}

gravity::DarkCentre dark_centre(const Options& opts) {
  gravity::DarkCentre c;
  c.r_c = opts.dark.r_c < 0.0 ? wall_radius(opts) : opts.dark.r_c;  // §2.4: r_min = r_c
  c.absorbing = opts.dark.centre == "absorb";
  return c;
}

void complete_state(State& state, const hydro::SchemeParams& params) {
  GasState& gas = state.gas;
  hydro::edge_masses(gas.dm, gas.dm_edge);
  // With dark shells the interior masses come from the merge of both components (which also
  // gives the dark accelerations of t^0); without, from the gas alone.
  if (state.dark.size() > 0)
    gravity::interior_masses(state);
  else
    gravity::interior_mass_gas_only(state);
  hydro::equation_of_state(params.gamma, gas.rho, gas.u, gas.p);
  std::fill(gas.q.begin(), gas.q.end(), 0.0);
  if (gas.edges() > 0) gas.v[0] = 0.0;  // the rigid inner wall
  hydro::edge_acceleration(gas, params, gas.accel);
}

void relax(State& state, const Options& opts, double t_relax, double duration) {
  hydro::SchemeParams params = scheme_params(opts);
  params.t_relax = t_relax;
  const hydro::TimestepParams dt_params = timestep_params(opts);
  while (state.t < duration) {
    const double dt = hydro::gas_timestep(state.gas, dt_params).dt;
    hydro::advance(state, params, dt, gravity::interior_mass_gas_only);
  }
  std::fill(state.gas.v.begin(), state.gas.v.end(), 0.0);
  state.t = 0.0;
  state.step = 0;
  state.dt_prev = 0.0;
  complete_state(state, scheme_params(opts));
}

namespace {

void polytrope_profile(const Options& opts, State& state) {
  const PolytropeOptions& po = opts.polytrope;
  if (opts.boundary.r_min != 0.0)
    throw InputError(
        fmt::format("{}: [boundary] r_min = {}: must be 0 for a polytrope, whose "
                    "innermost zone reaches the centre",
                    opts.source_file, opts.boundary.r_min));
  const LaneEmden le(po.index);
  sample_polytrope(le, po.mass, po.radius, static_cast<std::size_t>(opts.initial.n_shells),
                   state.gas);
  state.core_mass = 0.0;
  const hydro::SchemeParams params = scheme_params(opts);
  complete_state(state, params);
  if (po.relax_time > 0.0) relax(state, opts, po.t_relax, po.relax_time);
  if (po.mode > 0) {
    const auto modes = radial_modes(state.gas, params, static_cast<std::size_t>(po.mode));
    apply_mode(modes.back(), po.amplitude * po.radius, opts.gas.gamma, state.gas);
  }
}

void table_profile(const Options& opts, State& state) {
  const bool temperature = opts.table.energy == "T";
  const ProfileTable table = read_profile_table(opts.table.file, temperature);
  if (table.r.front() != opts.boundary.r_min)
    throw InputError(
        fmt::format("{}: [boundary] r_min = {}: must equal the innermost radius of the profile "
                    "table {}, r = {}",
                    opts.source_file, opts.boundary.r_min, opts.table.file, table.r.front()));
  shells_from_table(table, static_cast<std::size_t>(opts.initial.n_shells), temperature,
                    opts.gas.mu, opts.gas.gamma, run_units(opts), state.gas);
  state.core_mass = 0.0;
}

}  // namespace

const std::map<std::string, InitialProfile>& initial_profiles() {
  static const std::map<std::string, InitialProfile> registry = {
      {"polytrope", polytrope_profile}, {"table", table_profile}, {"tophat", tophat_profile},
      {"gaussian", gaussian_profile},   {"peak", peak_profile},
  };
  return registry;
}

State initial_state(const Options& opts) {
  const auto& registry = initial_profiles();
  const auto it = registry.find(opts.initial.profile);
  if (it == registry.end())
    throw InputError(fmt::format("{}: [initial] profile = \"{}\": no such profile",
                                 opts.source_file, opts.initial.profile));
  State state;
  it->second(opts, state);
  complete_state(state, scheme_params(opts));
  return state;
}

std::vector<RadialMode> polytrope_modes(const Options& opts, std::size_t count) {
  Options equilibrium = opts;
  equilibrium.initial.profile = "polytrope";
  equilibrium.polytrope.mode = 0;
  const State state = initial_state(equilibrium);
  return radial_modes(state.gas, scheme_params(equilibrium), count);
}

}  // namespace onion::setup
