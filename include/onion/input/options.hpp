#pragma once
#include <any>
#include <map>
#include <set>
#include <string>
#include <typeindex>

#include "onion/cooling/cooling_options.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/enum_names.hpp"

// Every input key of a run, grouped by TOML section. Defaults here are the documented
// defaults; the key registry in setup/config.cpp names each key, its unit, its range and its
// meaning, and is the single source of the key table in docs/input.md (`onion keys`). The sections
// of the problems (the initial profiles) are defined by the problems themselves (problems/).
namespace onion {

// The inputs of each problem's own section, each a struct that its problem's file defines
// (problems/), held by type: adding a problem adds no member here.
class ProblemInputs {
 public:
  template <class Inputs>
  [[nodiscard]] const Inputs& get() const {
    const auto it = groups_.find(typeid(Inputs));
    if (it != groups_.end()) return std::any_cast<const Inputs&>(it->second);
    static const Inputs defaults{};
    return defaults;
  }
  template <class Inputs>
  [[nodiscard]] Inputs& get() {
    const auto it = groups_.try_emplace(typeid(Inputs), std::in_place_type<Inputs>).first;
    return std::any_cast<Inputs&>(it->second);
  }

 private:
  std::map<std::type_index, std::any> groups_;
};

struct RunOptions {
  std::string name = "onion";
  double t_end = 100.0;  // code time at which the run stops
  long max_steps = 0;    // 0: no limit
  bool gravity = true;   // self-gravity on or off
};

// given: length_cm and mass_g below. cosmic (profile "peak" only): the mass unit is the filter
// mass M_f and the time unit the age t0 of the background, so that code time is t/t0 (the
// paper's Figs 8-10); the length unit follows from G = 1.
enum class UnitSystem { given, cosmic };
inline constexpr EnumNames<UnitSystem, 2> unit_system_names{{"given", "cosmic"}};

struct UnitOptions {
  UnitSystem system = UnitSystem::given;
  double length_cm = cgs::R_sun;
  double mass_g = cgs::M_sun;
};

struct GasOptions {
  double gamma = 5.0 / 3.0;
  double mu = 0.59;  // mean molecular weight for T = (gamma - 1) mu m_p u / k_B without cooling
  double preheat_temperature = 0.0;  // K; unshocked gas is held there (§5); 0: off
};

// The gas's energy update: eq (14) as printed, or the total-energy-conserving one built from the
// forces and displacements of the momentum update (hydro::compatible_step).
enum class EnergyUpdate { paper, compatible };
inline constexpr EnumNames<EnergyUpdate, 2> energy_update_names{{"paper", "compatible"}};

// One step for every shell (§2.4's scheme), or hierarchical power-of-two steps per gas edge
// and zone (sim/block_step.cpp).
enum class Timesteps { global, block };
inline constexpr EnumNames<Timesteps, 2> timesteps_names{{"global", "block"}};

// The safety constants of the paper's scheme (§2.3, §2.4), and its energy update.
struct SchemeOptions {
  double c_q = 4.0;        // artificial viscosity, eq (15)
  double c_dyn = 0.01;     // c_d, eq (19)
  double c_courant = 0.2;  // c_C, eq (20)
  double c_cool = 0.1;     // c_c, eq (21)
  double c_vel = 0.05;     // c_v, eq (22)
  double c_acc = 0.2;      // onion's: hydro::acceleration_timestep
  double dt_max = 0.0;     // upper bound on dt, code time; 0: none
  EnergyUpdate energy_update = EnergyUpdate::compatible;
  Timesteps timesteps = Timesteps::global;
  long block_levels = 6;      // a block's longest step over its shortest, as a power of two
  double block_safety = 0.5;  // the fraction of its own limit a block step may take
};

// The gas's outer boundary: a free surface (p = 0 outside) or an external pressure p_ext.
enum class OuterBoundary { free, pressure };
inline constexpr EnumNames<OuterBoundary, 2> outer_boundary_names{{"free", "pressure"}};

struct BoundaryOptions {
  double r_min = 0.0;  // radius of the rigid inner wall, code length
  OuterBoundary outer = OuterBoundary::free;
  double p_ext = 0.0;           // external pressure when outer = "pressure", code pressure
  bool accrete = false;         // the wall absorbs cooled gas that has settled on it
  double accrete_width = 1e-3;  // ... once its zone is thinner than this, in units of r_min
  long cushion = 0;  // cooled gas sinks through at most this many lighter zones at the wall
};

struct InitialOptions {
  std::string profile = "polytrope";  // the problem: a name in problems/registry.cpp
  long n_shells = 500;                // N_g; 0: no gas (a pure dark-matter run)
};

// What a dark shell reaching r_c meets: a hard sphere it bounces off (§2.4), or the central
// point mass of §3.3 that absorbs it.
enum class CentreRule { reflect, absorb };
inline constexpr EnumNames<CentreRule, 2> centre_rule_names{{"reflect", "absorb"}};

// Collisionless dark-matter shells (§2.1 eqs 7-8, §2.3 eqs 16-17, §2.4).
struct DarkOptions {
  long n_shells = 0;  // N_d, shells of equal mass
  double r_c = -1.0;  // hard central sphere, code length; < 0: [boundary] r_min (§2.4)
  CentreRule centre = CentreRule::reflect;
};

// Einstein-de Sitter's values are the defaults; keys an input leaves unset take the model's own
// (cosmology_defaults in core/cosmology.hpp, applied by the input's loader).
struct CosmologyOptions {
  std::string model = "eds";  // background model
  double h0 = 50.0;           // H0, km/s/Mpc
  double omega_m = 1.0;       // Omega_m
  double omega_lambda = 0.0;  // Omega_Lambda
  double omega_b = 1.0;       // Omega_b: the gas share of the matter is Omega_b / Omega_m
};

struct OutputOptions {
  std::string dir = "onion-out";
  double snapshot_every = 1.0;      // code time between snapshots; 0: first and last only
  long history_every = 10;          // steps between history rows
  bool progress = true;             // progress line on stderr
  double checkpoint_every = 600.0;  // wall seconds between checkpoints; 0: none on this clock
  long checkpoint_every_steps = 0;  // steps between checkpoints; 0: none on this count
};

// The freezing of §2.4: on for the explicit integrator only (auto), on, or off.
enum class Freezing { automatic, on, off };
inline constexpr EnumNames<Freezing, 3> freezing_names{{"auto", "on", "off"}};

// How the gas's internal energy is advanced over a hydro step with cooling on
// (include/onion/energy/integrator.hpp), and the freezing of §2.4.
struct EnergyOptions {
  std::string integrator = "explicit";  // "explicit" (eq 14), "cvode" or "arkode-imex"
  double rtol = 1e-6;                   // relative tolerance of the stiff solvers
  double atol = 1e-8;                   // absolute tolerance, relative to each zone's u^n
  long max_internal_steps = 20000;      // per zone and step
  Freezing freezing = Freezing::automatic;
  double c_f = 1e-2;          // freeze where t_cool < c_f t_dyn (§2.4)
  bool freeze_lapse = false;  // a flag lapses if the gas is hot with t_cool > t_dyn
};

struct Options {
  RunOptions run;
  UnitOptions units;
  GasOptions gas;
  SchemeOptions scheme;
  BoundaryOptions boundary;
  InitialOptions initial;
  DarkOptions dark;
  CosmologyOptions cosmology;
  OutputOptions output;
  CoolingOptions cooling;
  EnergyOptions energy;
  ProblemInputs problems;            // [polytrope], [table], [tophat], [gaussian], [peak], ...
  std::string source_file;           // the input file these came from ("" for defaults)
  std::set<std::string> given_keys;  // "section.key" of each key the input or an override set

  // The keys of one problem's own section (problems/): its defaults until a key is set.
  template <class Inputs>
  [[nodiscard]] const Inputs& problem() const {
    return problems.get<Inputs>();
  }
  template <class Inputs>
  [[nodiscard]] Inputs& problem() {
    return problems.get<Inputs>();
  }
};

}  // namespace onion
