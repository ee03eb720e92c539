#include "onion/problems/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/gravity/interior_mass.hpp"

namespace onion::problems {

namespace {

CosmologyParams cosmology_params(const Options& opts) {
  CosmologyParams p;
  p.model = opts.cosmology.model;
  p.h0_km_s_Mpc = opts.cosmology.h0;
  p.omega_m = opts.cosmology.omega_m;
  p.omega_lambda = opts.cosmology.omega_lambda;
  return p;
}

// The [cosmology] model in the given units.
std::unique_ptr<Cosmology> run_cosmology_in(const Options& opts, const Units& units) {
  try {
    return make_cosmology(cosmology_params(opts), units);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: [cosmology] model = \"{}\": {}", opts.source_file,
                                 opts.cosmology.model, e.what()));
  }
}

}  // namespace

std::vector<std::string_view> names() {
  std::vector<std::string_view> out;
  for (const Problem* p : registry()) out.push_back(p->name());
  return out;
}

const Problem& of(const Options& opts) {
  for (const Problem* p : registry())
    if (p->name() == opts.initial.profile) return *p;
  throw InputError(fmt::format("{}: [initial] profile = \"{}\": no such profile", opts.source_file,
                               opts.initial.profile));
}

Units run_units(const Options& opts) {
  const Units given = Units::from_cgs(opts.units.length_cm, opts.units.mass_g);
  if (opts.units.system != UnitSystem::cosmic) return given;
  const auto mass = of(opts).cosmic_mass_g(opts);
  if (!mass)
    throw InputError(fmt::format("{}: [units] system = \"cosmic\": profile \"{}\" has no mass unit",
                                 opts.source_file, opts.initial.profile));
  // The age in seconds, from the model in any units (here the given ones).
  const double t0 = run_cosmology_in(opts, given)->age() * given.time_s();
  return Units::from_cgs(std::cbrt(cgs::G * *mass * t0 * t0), *mass);
}

std::unique_ptr<Cosmology> run_cosmology(const Options& opts) {
  return run_cosmology_in(opts, run_units(opts));
}

bool has_redshift(const Options& opts) {
  return of(opts).has_redshift();
}

double wall_radius(const Options& opts) {
  return of(opts).wall_radius(opts);
}

double specific_energy(double temperature, const Options& opts) {
  return cgs::k_B * temperature / ((opts.gas.gamma - 1.0) * opts.gas.mu * cgs::m_p) /
         run_units(opts).specific_energy_cgs();
}

hydro::SchemeParams scheme_params(const Options& opts) {
  hydro::SchemeParams p;
  p.gamma = opts.gas.gamma;
  p.c_q = opts.scheme.c_q;
  p.p_ext = opts.boundary.outer == OuterBoundary::pressure ? opts.boundary.p_ext : 0.0;
  p.gravity = opts.run.gravity;
  p.compatible = opts.scheme.energy_update == EnergyUpdate::compatible;
  if (has_redshift(opts) && opts.run.gravity) {
    const std::unique_ptr<Cosmology> c = run_cosmology(opts);
    p.lambda = c->omega_lambda() * c->hubble0() * c->hubble0();
  }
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
  c.absorbing = opts.dark.centre == CentreRule::absorb;
  return c;
}

void complete_state(State& state, const hydro::SchemeParams& params) {
  GasState& gas = state.gas;
  hydro::edge_masses(gas.dm, gas.dm_edge);
  // With dark shells the interior masses come from the merge of both components (which also
  // gives the dark accelerations of t^0); without, from the gas alone.
  if (state.dark.size() > 0)
    gravity::interior_masses(state, params.lambda);
  else
    gravity::interior_mass_gas_only(state);
  hydro::equation_of_state(params.gamma, gas.rho, gas.u, gas.p);
  std::fill(gas.q.begin(), gas.q.end(), 0.0);
  if (gas.edges() > 0) gas.v[0] = 0.0;  // the rigid inner wall
  hydro::edge_acceleration(gas, params, gas.accel);
}

State initial_state(const Options& opts) {
  State state;
  of(opts).build(opts, state);
  complete_state(state, scheme_params(opts));
  return state;
}

void check_centred_test(const Options& opts, const std::string& origin, std::string_view profile,
                        std::string_view at_centre) {
  if (opts.run.gravity)
    throw InputError(fmt::format(
        "{}: [initial] profile = \"{}\" is a test without gravity: set [run] gravity = false",
        origin, profile));
  if (opts.boundary.r_min != 0.0)
    throw InputError(
        fmt::format("{}: [initial] profile = \"{}\" {}: [boundary] r_min = {} must be 0", origin,
                    profile, at_centre, keys::format_real(opts.boundary.r_min)));
}

}  // namespace onion::problems
