#pragma once
#include <string>

#include "onion/cooling/cooling_options.hpp"
#include "onion/core/constants.hpp"

// Every input key of a run, grouped by TOML section. Defaults here are the documented
// defaults; the key registry in setup/config.cpp names each key, its unit, its range and its
// meaning, and is the single source of the README's key table (`onion keys`).
namespace onion {

struct RunOptions {
  std::string name = "onion";
  double t_end = 100.0;  // code time at which the run stops
  long max_steps = 0;    // 0: no limit
  bool gravity = true;   // self-gravity on or off
};

struct UnitOptions {
  // "given": length_cm and mass_g below. "cosmic" (profile "peak" only): the mass unit is the
  // filter mass M_f and the time unit the age t0 of the background, so that code time is
  // t/t0 (the paper's Figs 8-10); the length unit follows from G = 1.
  std::string system = "given";
  double length_cm = cgs::R_sun;
  double mass_g = cgs::M_sun;
};

struct GasOptions {
  double gamma = 5.0 / 3.0;
  double mu = 0.59;  // mean molecular weight for T = (gamma - 1) mu m_p u / k_B without cooling
  double preheat_temperature = 0.0;  // K; unshocked gas is held there (§5); 0: off
};

// The safety constants of the paper's scheme (§2.3, §2.4).
struct SchemeOptions {
  double c_q = 4.0;        // artificial viscosity, eq (15)
  double c_dyn = 0.01;     // c_d, eq (19)
  double c_courant = 0.2;  // c_C, eq (20)
  double c_cool = 0.1;     // c_c, eq (21)
  double c_vel = 0.05;     // c_v, eq (22)
  double c_acc = 0.2;      // onion's: hydro::acceleration_timestep
  double dt_max = 0.0;     // upper bound on dt, code time; 0: none
};

struct BoundaryOptions {
  double r_min = 0.0;           // radius of the rigid inner wall, code length
  std::string outer = "free";   // "free" (p = 0 outside) or "pressure"
  double p_ext = 0.0;           // external pressure when outer = "pressure", code pressure
  bool accrete = false;         // the wall absorbs cooled gas that has settled on it
  double accrete_width = 1e-3;  // ... once its zone is thinner than this, in units of r_min
  long cushion = 0;  // cooled gas sinks through at most this many lighter zones at the wall
};

struct InitialOptions {
  std::string profile = "polytrope";  // "polytrope", "table", "tophat", "gaussian" or "peak"
  long n_shells = 500;                // N_g; 0: no gas (a pure dark-matter run)
};

struct PolytropeOptions {
  double index = 1.5;        // n_p
  double mass = 1.0;         // code mass
  double radius = 1.0;       // code length
  long mode = 0;             // radial mode to excite: 0 none, 1 fundamental, 2 first overtone...
  double amplitude = 0.01;   // displacement of the surface, as a fraction of the radius
  double t_relax = 1.0;      // damping time of the -v/t_relax term, code time
  double relax_time = 60.0;  // how long to relax before the run starts; 0: no relaxation
};

struct TableOptions {
  std::string file;          // path, relative to the input file
  std::string energy = "u";  // fourth column: "u" (code specific energy) or "T" (kelvin)
};

// The top hat of eq (35) in an Einstein-de Sitter background at t_i (G = 1): density
// rho_H (1 + delta_i) inside R_i and rho_H outside, rho_H = 1 / (6 pi t_i^2) (eq 26), out to
// r_outer; split between gas and dark shells by [cosmology] omega_b.
struct TophatOptions {
  double delta_i = 0.3;  // delta_i, eq (35)
  double radius = 1.0;   // R_i, code length
  double r_outer = 5.0;  // outer radius of the sphere simulated, code length
  double t_i = 1.0;      // initial time, code time; H_i = 2 / (3 t_i) (eq 24)
  std::string velocity =
      "hubble";              // "hubble" (v = H_i r, eq 24) or "growing" (H_i r (1 - deltabar/3))
  double temperature = 0.0;  // initial gas temperature, K; 0: cold
};

// The Gaussian perturbation of eq (23), delta_i(r) = delta_0 exp(-r^2/R_i^2), in the same
// Einstein-de Sitter background as the top hat: the seed of Bertschinger's self-similar
// collapse (§3.2).
struct GaussianOptions {
  double delta_0 = 0.2;             // delta_i(r = 0), eq (23)
  double radius = 1.0;              // R_i, code length
  double r_outer = 4.5;             // outer radius of the sphere simulated, code length
  double t_i = 1.0;                 // initial time, code time
  std::string velocity = "hubble";  // "hubble" (eq 24) or "growing"
  double temperature = 0.0;         // initial gas temperature, K; 0: cold
};

// The mean profile of a peak of a Gaussian random field (eqs 36-38) with P(k) = A k^n
// exp(-k^2 R_f^2), set by a filter mass and a collapse redshift (eqs 39-41) in the
// [cosmology] background; physical inputs, converted to code units by the run.
struct PeakOptions {
  double n = -2.0;            // spectral index
  double nu = 2.0;            // peak height in units of sigma
  double filter_mass = 1e12;  // M_f, solar masses: the mass inside 2 R_f (eq 39)
  double z_c = 2.0;           // collapse redshift of the 2 R_f shell without pressure
  double delta_p = 0.2;       // initial central contrast, which fixes z_i (eq 41)
  double mass = 32.0;         // total mass simulated, in units of M_f
  double wall = 0.99;  // r_min = wall x the initial outer radius of the innermost shell (§4.2)
  std::string velocity = "growing";  // "growing" (§4.1) or "hubble"
  double temperature = 0.0;          // initial gas temperature, K; 0: cold
};

// Collisionless dark-matter shells (§2.1 eqs 7-8, §2.3 eqs 16-17, §2.4).
struct DarkOptions {
  long n_shells = 0;  // N_d, shells of equal mass
  double r_c = -1.0;  // hard central sphere, code length; < 0: [boundary] r_min (§2.4)
  std::string centre = "reflect";  // "reflect" (§2.4) or "absorb" (the point mass of §3.3)
};

struct CosmologyOptions {
  std::string model = "eds";  // background model; only Einstein-de Sitter so far
  double h0 = 50.0;           // H0, km/s/Mpc
  double omega_b =
      1.0;  // Omega_b: the gas share of each initial mass profile; Omega_d = 1 - Omega_b
};

struct OutputOptions {
  std::string dir = "onion-out";
  double snapshot_every = 1.0;      // code time between snapshots; 0: first and last only
  long history_every = 10;          // steps between history rows
  bool progress = true;             // progress line on stderr
  double checkpoint_every = 600.0;  // wall seconds between checkpoints; 0: none on this clock
  long checkpoint_every_steps = 0;  // steps between checkpoints; 0: none on this count
};

// How the gas's internal energy is advanced over a hydro step with cooling on
// (include/onion/energy/integrator.hpp), and the freezing of §2.4.
struct EnergyOptions {
  std::string integrator = "explicit";  // "explicit" (eq 14), "cvode" or "arkode-imex"
  double rtol = 1e-6;                   // relative tolerance of the stiff solvers
  double atol = 1e-8;                   // absolute tolerance, relative to each zone's u^n
  long max_internal_steps = 20000;      // per zone (cvode) or system (arkode-imex) and step
  std::string freezing = "auto";        // "auto" (on for explicit only), "on" or "off"
  double c_f = 1e-2;                    // freeze where t_cool < c_f t_dyn (§2.4)
  bool freeze_lapse = false;            // a flag lapses if the gas is hot with t_cool > t_dyn
};

struct Options {
  RunOptions run;
  UnitOptions units;
  GasOptions gas;
  SchemeOptions scheme;
  BoundaryOptions boundary;
  InitialOptions initial;
  PolytropeOptions polytrope;
  TableOptions table;
  TophatOptions tophat;
  GaussianOptions gaussian;
  PeakOptions peak;
  DarkOptions dark;
  CosmologyOptions cosmology;
  OutputOptions output;
  CoolingOptions cooling;
  EnergyOptions energy;
  std::string source_file;  // the input file these came from ("" for defaults)
};

}  // namespace onion
