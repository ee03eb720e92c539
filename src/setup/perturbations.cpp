#include "onion/setup/perturbations.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/setup/radial_profile.hpp"

namespace onion::setup {

namespace {

CosmologyParams cosmology_params(const Options& opts) {
  CosmologyParams p;
  p.model = opts.cosmology.model;
  p.h0_km_s_Mpc = opts.cosmology.h0;
  return p;
}

// Specific internal energy of gas at temperature T, through [gas] mu (no cooling yet sets it).
double specific_energy(double temperature, const Options& opts, const Units& units) {
  return cgs::k_B * temperature / ((opts.gas.gamma - 1.0) * opts.gas.mu * cgs::m_p) /
         units.specific_energy_cgs();
}

double dark_sphere(const Options& opts, double r_min) {
  return opts.dark.r_c < 0.0 ? r_min : opts.dark.r_c;  // §2.4: r_min = r_c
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

ShellLayout layout_of(const Options& opts, double r_min, double r_outer,
                      const std::string& velocity, double temperature) {
  ShellLayout l;
  l.n_gas = static_cast<std::size_t>(opts.initial.n_shells);
  l.n_dark = static_cast<std::size_t>(opts.dark.n_shells);
  l.r_min = r_min;
  l.r_c = dark_sphere(opts, r_min);
  l.r_outer = r_outer;
  l.omega_b = opts.cosmology.omega_b;
  l.growing_mode = velocity == "growing";
  l.u_gas = specific_energy(temperature, opts, run_units(opts));
  return l;
}

PeakPerturbation peak_perturbation(const Options& opts, const PeakCollapse& pc) {
  const PeakProfile shape(opts.peak.n, opts.peak.nu);
  const std::unique_ptr<Cosmology> cosmology = run_cosmology(opts);
  const Background bg{pc.t_i, cosmology->background_density(pc.t_i), cosmology->hubble(pc.t_i)};
  return PeakPerturbation(shape, opts.peak.delta_p, pc.filter_radius, bg);
}

}  // namespace

Units run_units(const Options& opts) {
  if (opts.units.system != "cosmic")
    return Units::from_cgs(opts.units.length_cm, opts.units.mass_g);
  const double mass = opts.peak.filter_mass * cgs::M_sun;
  // The age in seconds, from the model in any units (here the given ones).
  const Units given = Units::from_cgs(opts.units.length_cm, opts.units.mass_g);
  const double t0 = run_cosmology_in(opts, given)->age() * given.time_s();
  return Units::from_cgs(std::cbrt(cgs::G * mass * t0 * t0), mass);
}

std::unique_ptr<Cosmology> run_cosmology(const Options& opts) {
  return run_cosmology_in(opts, run_units(opts));
}

bool has_redshift(const Options& opts) {
  return opts.initial.profile == "peak";
}

PeakCollapse peak_parameters(const Options& opts) {
  const Units units = run_units(opts);
  const PeakProfile shape(opts.peak.n, opts.peak.nu);
  const double filter_mass = opts.peak.filter_mass * cgs::M_sun / units.mass_g;
  try {
    return peak_collapse(shape, *run_cosmology(opts), filter_mass, opts.peak.z_c,
                         opts.peak.delta_p);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: [peak] z_c = {}, delta_p = {}: {}", opts.source_file,
                                 opts.peak.z_c, opts.peak.delta_p, e.what()));
  }
}

double wall_radius(const Options& opts) {
  if (opts.initial.profile != "peak") return opts.boundary.r_min;
  const PeakCollapse pc = peak_parameters(opts);
  const double total = opts.peak.mass * pc.filter_mass;
  const double n = static_cast<double>(std::max(opts.initial.n_shells, 1L));
  return opts.peak.wall * peak_perturbation(opts, pc).radius_enclosing(total / n);
}

void tophat_profile(const Options& opts, State& state) {
  const TophatOptions& o = opts.tophat;
  const Tophat hat(o.delta_i, o.radius, Background::einstein_de_sitter(o.t_i));
  build_shells(hat, layout_of(opts, opts.boundary.r_min, o.r_outer, o.velocity, o.temperature),
               state);
}

void gaussian_profile(const Options& opts, State& state) {
  const GaussianOptions& o = opts.gaussian;
  const GaussianPerturbation g(o.delta_0, o.radius, Background::einstein_de_sitter(o.t_i));
  build_shells(g, layout_of(opts, opts.boundary.r_min, o.r_outer, o.velocity, o.temperature),
               state);
}

void peak_profile(const Options& opts, State& state) {
  const PeakOptions& o = opts.peak;
  const PeakCollapse pc = peak_parameters(opts);
  const PeakPerturbation peak = peak_perturbation(opts, pc);
  const double r_outer = peak.radius_enclosing(o.mass * pc.filter_mass);
  build_shells(peak, layout_of(opts, wall_radius(opts), r_outer, o.velocity, o.temperature), state);
}

}  // namespace onion::setup
