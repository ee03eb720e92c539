#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "onion/core/state.hpp"

// The global timestep of §2.4, eqs (18)-(22).
namespace onion::hydro {

// dark_dynamical is eq (19) over the dark shells, kept apart from the gas edges' so that the
// limiter's shell index says which kind of shell it is.
enum class Limiter : int {
  dynamical = 0,
  courant = 1,
  cooling = 2,
  velocity = 3,
  maximum = 4,
  dark_dynamical = 5,
  acceleration = 6
};
inline constexpr std::array<std::string_view, 7> limiter_names = {"dyn", "courant",  "cool", "vel",
                                                                  "max", "dyn_dark", "acc"};

struct TimestepParams {
  double c_dyn = 0.01;     // c_d, eq (19)
  double c_courant = 0.2;  // c_C, eq (20)
  double c_cool = 0.1;     // c_c, eq (21)
  double c_vel = 0.05;     // c_v, eq (22)
  double c_acc = 0.2;      // onion's: of the time for the edges' acceleration to close a zone
  double gamma = 5.0 / 3.0;
  double dt_max = std::numeric_limits<double>::infinity();
  bool gravity = true;
};

struct Timestep {
  double dt = std::numeric_limits<double>::infinity();
  Limiter limiter = Limiter::maximum;
  std::size_t index =
      0;  // the edge (dyn), zone (courant, cool, vel) or dark shell (dyn_dark: its id)
};

// Each criterion alone, over all gas edges or zones; infinity where it does not bind.
// eq (19) over the gas edges that move: edges 1..N, not the rigid wall at edge 0.
Timestep dynamical_timestep(const GasState& gas, double c_dyn);
Timestep courant_timestep(const GasState& gas, double c_courant, double gamma);  // eq (20)
Timestep velocity_timestep(const GasState& gas, double c_vel);                   // eq (22)
// Onion's addition to eqs (19)-(22): c_acc (dr / -(a_{k+1} - a_k))^(1/2) over the zones whose
// edges' accelerations close them (gas.accel, the a^n of the next kick). Eq (22) sees only the
// edges' velocities, so that a zone at rest between very different pressures (a hot zone under
// a cold sheet that has just sunk through it at the wall) is crushed within one step that eq
// (20) allows from its own sound speed. In a shock it binds only below c_acc ~ 0.08.
Timestep acceleration_timestep(const GasState& gas, double c_acc);
// eq (21) over the listed zones (ascending; in a cooling collapse the warm few) from the net
// heating rate (Gamma - Lambda) per unit volume of each zone.
Timestep cooling_timestep(const GasState& gas, std::span<const double> net_heating,
                          std::span<const std::size_t> zones, double c_cool);
// Its entry for zone i alone.
[[nodiscard]] inline double zone_cooling_limit(const GasState& gas,
                                               std::span<const double> net_heating, std::size_t i,
                                               double c_cool) {
  return c_cool * std::abs(gas.u[i] * gas.rho[i] / net_heating[i]);  // eq (21)
}

// eq (19) over the dark shells, with each shell's interior mass m_int (always > 0: it holds
// half of the shell itself). A plain loop, about 1 ns a shell (bench_dark_step).
Timestep dark_timestep(const DarkShells& dark, double c_dyn);

// eq (18) without the cooling criterion, which the energy integrator adds when it needs it.
Timestep gas_timestep(const GasState& gas, const TimestepParams& params);

// Each gas edge's and zone's own limit, for individual timesteps: what gas_timestep takes the
// smallest of, place by place. Edge k >= 1: its dynamical time, eq (19) (infinity at the wall,
// edge 0, where m = 0, and without gravity); zone i: the smallest of eqs (20), (22) and the
// acceleration criterion there; dt_max bounds both. The smallest of all is gas_timestep's dt,
// to the bit (c sqrt(x) is monotone in x under rounding).
struct TimestepLimits {
  std::vector<double> edge;  // one per edge
  std::vector<double> zone;  // one per zone
};
void timestep_limits(const GasState& gas, const TimestepParams& params, TimestepLimits& limits);
// timestep_limits' entry of one edge (k >= 1) or one zone.
[[nodiscard]] double edge_limit(const GasState& gas, const TimestepParams& params, std::size_t k);
[[nodiscard]] double zone_limit(const GasState& gas, const TimestepParams& params, std::size_t i);
// dark_timestep's entry of dark shell j, bounded by dt_max (which dark_timestep leaves to
// choose_timestep): eq (19) with its interior mass; dt_max without gravity.
[[nodiscard]] double dark_limit(const DarkShells& dark, const TimestepParams& params,
                                std::size_t j);

// The smaller of two candidates, keeping the limiter of the one that binds.
inline Timestep min(const Timestep& a, const Timestep& b) {
  return b.dt < a.dt ? b : a;
}

}  // namespace onion::hydro
