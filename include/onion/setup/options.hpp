#pragma once
#include <string>

// Every input key of a run, grouped by TOML section. Defaults here are the documented
// defaults; the key registry in setup/config.cpp names each key, its unit, its range and its
// meaning, and is the single source of the README's key table (`onion keys`).
namespace onion {

struct RunOptions {
  std::string name = "onion";
  double t_end = 100.0;   // code time at which the run stops
  long max_steps = 0;     // 0: no limit
  bool gravity = true;    // self-gravity on or off
};

struct UnitOptions {
  double length_cm = 6.957e10;  // one solar radius
  double mass_g = 1.98847e33;   // one solar mass
};

struct GasOptions {
  double gamma = 5.0 / 3.0;
  double mu = 0.59;  // mean molecular weight for T = (gamma - 1) mu m_p u / k_B without cooling
};

// The safety constants of the paper's scheme (§2.3, §2.4).
struct SchemeOptions {
  double c_q = 4.0;         // artificial viscosity, eq (15)
  double c_dyn = 0.01;      // c_d, eq (19)
  double c_courant = 0.2;   // c_C, eq (20)
  double c_cool = 0.1;      // c_c, eq (21)
  double c_vel = 0.05;      // c_v, eq (22)
  double dt_max = 0.0;      // upper bound on dt, code time; 0: none
};

struct BoundaryOptions {
  double r_min = 0.0;            // radius of the rigid inner wall, code length
  std::string outer = "free";    // "free" (p = 0 outside) or "pressure"
  double p_ext = 0.0;            // external pressure when outer = "pressure", code pressure
};

struct InitialOptions {
  std::string profile = "polytrope";  // "polytrope" or "table"
  long n_shells = 500;                // N_g
};

struct PolytropeOptions {
  double index = 1.5;          // n_p
  double mass = 1.0;           // code mass
  double radius = 1.0;         // code length
  long mode = 0;               // radial mode to excite: 0 none, 1 fundamental, 2 first overtone...
  double amplitude = 0.01;     // displacement of the surface, as a fraction of the radius
  double t_relax = 1.0;        // damping time of the -v/t_relax term, code time
  double relax_time = 60.0;    // how long to relax before the run starts; 0: no relaxation
};

struct TableOptions {
  std::string file;            // path, relative to the input file
  std::string energy = "u";    // fourth column: "u" (code specific energy) or "T" (kelvin)
};

struct OutputOptions {
  std::string dir = "onion-out";
  double snapshot_every = 1.0;  // code time between snapshots; 0: first and last only
  long history_every = 10;      // steps between history rows
  bool progress = true;         // progress line on stderr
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
  OutputOptions output;
  std::string source_file;  // the input file these came from ("" for defaults)
};

}  // namespace onion
