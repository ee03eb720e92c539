#pragma once
#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "onion/core/state.hpp"

// The Lagrangian finite-difference scheme of §2.3 (Bowers & Wilson 1991): velocities at the
// edges and at half steps, density, energy and pressures at the zone centres.
namespace onion::hydro {

struct SchemeParams {
  double gamma = 5.0 / 3.0;
  double c_q = 4.0;    // eq (15)
  double p_ext = 0.0;  // pressure outside the outermost edge; 0 is a free surface
  bool gravity = true;
  // Lambda / 3 = Omega_Lambda H0^2 in code units (G = 1): the cosmological constant's outward
  // acceleration lambda r on every shell, beside gravity (0 outside a Lambda background).
  double lambda = 0.0;
  double t_relax = 0.0;     // > 0 adds the damping -v/t_relax to eq (9) (polytrope relaxation)
  bool compatible = false;  // [scheme] energy_update = "compatible": compatible_predict and
                            // compatible_correct, not eq (14)
};

// The indices [begin, end) of the edges or zones a kernel works on (clamped to those there
// are; the default is all): what a block of individual timesteps advances, one run of active
// neighbours at a time. A kernel over a range gives there the bits it gives over all.
struct Range {
  std::size_t begin = 0;
  std::size_t end = std::numeric_limits<std::size_t>::max();

  [[nodiscard]] Range clamped(std::size_t count) const {
    return {std::min(begin, count), std::min(end, count)};
  }
};

// eq (13): each edge carries half of each neighbouring zone's mass.
void edge_masses(std::span<const double> dm, std::span<double> dm_edge);

// eq (4).
void equation_of_state(double gamma, std::span<const double> rho, std::span<const double> u,
                       std::span<double> p);

// The bracket of eq (9), -4 pi r^2 dP/dm - m/r^2 with P = p + q, at the edges of `edges`; zero
// at the inner wall (edge 0), and P = p_ext beyond the outermost edge.
void edge_acceleration(const GasState& gas, const SchemeParams& params, std::span<double> accel,
                       Range edges = {});

// Density, viscosity, energy and pressure of every zone after the edges have moved:
// eqs (11), (15), (14) without its cooling term, and (4), in that order. rho, u, p enter at
// t^n and leave at t^{n+1}; q leaves at t^{n+1} (centred on the step through v^{n+1/2}).
void update_zones(GasState& gas, const SchemeParams& params);

// What an energy integrator needs of a step besides the state: rho^n and the work of eq (14),
// w = -(p^n + q^{n+1}) (1/rho^{n+1} - 1/rho^n), per zone. Kept between steps to reuse its
// memory.
struct ZoneWork {
  std::vector<double> rho_old;
  std::vector<double> work;
  std::vector<double> viscous_work;  // its part from q: -q^{n+1} (1/rho^{n+1} - 1/rho^n)
};

// eqs (11) and (15), and the work of eq (14) into `work`, leaving u (and p) at t^n: rho and q
// leave at t^{n+1}. u^n + w is update_zones' u^{n+1} to the bit. Over the zones of `zones`
// (work holds one value per zone of the gas).
void update_zones_work(GasState& gas, const SchemeParams& params, ZoneWork& work, Range zones = {});

// One step of the gas from t^n to t^{n+1} = t^n + dt_next: kick (eq 9, with the acceleration
// left in gas.accel by the previous step), drift (eq 10), update_zones, then the interior masses
// (supplied by the caller through `interior_mass`, so that dark matter can add its own) and the
// acceleration at t^{n+1} for the next kick.
template <class InteriorMass>
void advance(State& state, const SchemeParams& params, double dt_next,
             InteriorMass&& interior_mass);

// The pieces of advance(); the step loop (sim/simulation.cpp) takes them one by one, with the
// energy between update_zones_work and eq (4).
// Over the edges of `edges`; the wall (edge 0) does not move.
void kick(GasState& gas, double dt_n, double t_relax, Range edges = {});  // eq (9)
void drift(GasState& gas, double dt_next, Range edges = {});              // eq (10)

// What the compatible update keeps between its stages: the edges at t^n and the predictor's
// positions (scratch; sized by it).
struct CompatibleScratch {
  std::vector<double> r0, v0, r_half, v_bar, p_half;
};

// [scheme] energy_update = "compatible": the gas from t^n to t^{n+1} = t^n + dt with r, v and u
// all at t^n, as the midpoint rule (Caramana, Burton, Shashkov & Whalen 1998, J. Comput. Phys.
// 146, 227, on this grid), in two stages between which the caller sets the interior masses of
// t^{n+1/2} (gas-only shells do not cross, so theirs stay as they are).
//
// compatible_predict: r^{n+1/2} = r^n + v^n dt/2, rho and q there (eqs 11, 15), and p^{n+1/2}
// from u^{n+1/2} by eq (14) over the half step.
//
// compatible_correct: the accelerations a^{n+1/2} of eq (9), v^{n+1} = v^n + a^{n+1/2} dt,
// r^{n+1} = r^n + vbar dt with vbar = (v^n + v^{n+1})/2, rho^{n+1} by eq (11), and each zone's
// work as the forces its P^{n+1/2} = p + q exerts on its two edges (those of eq 9) times their
// displacements vbar dt. The kinetic energy changes by sum m a^{n+1/2} vbar dt, the same sum, so
// without gravity, cooling and p_ext the total energy is conserved to round-off; with them, to
// second order in dt. Leaves u and p at t^n (work.work is u's change; the energy integrators
// add it), rho at t^{n+1}, q and accel at t^{n+1/2}.
void compatible_predict(GasState& gas, const SchemeParams& params, double dt, ZoneWork& work,
                        CompatibleScratch& scratch);
void compatible_correct(GasState& gas, const SchemeParams& params, double dt, ZoneWork& work,
                        CompatibleScratch& scratch);

// The compatible update's motion undone: r^n and v^n back (rho^n is in work.rho_old).
void undo_compatible_step(GasState& gas, const CompatibleScratch& scratch);

// drift(dt_next) after kick(dt_n, t_relax) undone: r^n and v^{n-1/2} back from r^{n+1} and
// v^{n+1/2}, to rounding. For a step that fails after the drift, whose last snapshot must show
// the state at t^n.
void undo_kick_drift(GasState& gas, double dt_n, double dt_next, double t_relax);

}  // namespace onion::hydro

#include "onion/hydro/gas_scheme_inl.hpp"
