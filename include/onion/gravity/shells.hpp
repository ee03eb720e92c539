#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "onion/core/state.hpp"

// Gravity of the whole shell system: gas edges and dark shells together.
//
// Convention (the one that makes the potential energy exact for the forces used): every mass
// is a thin shell — a gas edge carries its edge mass dm_edge (eq 13), a dark shell its mass.
// A thin shell feels all the mass strictly inside it plus half of its own mass (the mean of
// the field just inside and just outside a thin shell). For gas edges the gas part of the
// interior mass stays the paper's m_i (every gas zone inside the edge); what is added is the
// core and every dark shell inside. A dark shell feels the core, the edge masses of every gas
// edge inside it, every dark shell inside it and half of itself. Each pair of shells then
// interacts through -m_a m_b / max(r_a, r_b), and the total potential energy is
// W = -sum over all shells of (mass x interior mass / r), the same sum for both components.
namespace onion::gravity {

// Restores increasing radius by permuting r, v, m and id together (m_int and accel are left
// for interior_masses to recompute). Shells that keep their order cost one check; while a
// step's inversions stay below about a quarter per shell, the insertion sort from the previous
// order, O(N + inversions); beyond (a virialised halo of many shells, where a shell passes a
// number of neighbours per step that grows with N), an LSD radix sort on the upper 32 bits of
// the radii, O(N) whatever the disorder, then the insertion sort to order the few shells those
// bits cannot tell apart. Either way the result is the stable sort by radius of the previous
// order, so which sort ran never changes a result.
void sort_by_radius(DarkShells& dark);

// eqs (16)-(17): kick with the accelerations of t^n over dt_n (eq 16 misses its dt), drift over
// dt_next; a shell that would pass inside r_c is reflected off the hard sphere there with its
// speed kept (§2.4).
void dark_kick_drift(DarkShells& dark, double dt_n, double dt_next, double r_c);

// The centre of the dark shells (§2.4, §3.3): a hard sphere of radius r_c that reflects them
// (the paper's choice for mixed collapses), or one that absorbs them, for the test of §3.3
// (cold collapse onto a point mass, where the mass interior to every shell stays constant).
struct DarkCentre {
  double r_c = 0.0;
  bool absorbing = false;
};

// Absorbing centre: every dark shell with r < r_c is removed and its mass added to
// State::core_mass, which keeps gravitating at the centre (so nothing outside r_c feels the
// difference). The survivors keep their relative order and their `id`. O(N) scan;
// the arrays are compacted only on a step that absorbs something. Returns how many went.
std::size_t absorb_inside(State& state, double r_c);

// The dark part of a step: kick over dt_n with the accelerations there are, drift over dt_next
// (eqs 16-17), reflection at or absorption inside r_c, then the interior masses of everything
// (interior_masses) at the new positions, whose gas edges must already be there. The paper's
// step is dark_step(state, dt^n, dt^{n+1/2}) after the gas drift, dt^n = (dt^{n-1/2} +
// dt^{n+1/2}) / 2 (eq 12). The compatible update's, with velocities at t^n, is drift-kick-drift
// (r^{n+1} = r^n + vbar dt is the drift of v^{n+1} over the second half): dark_step(state, 0,
// dt/2) with the gas at t^{n+1/2}, for the interior masses there, and dark_step(state, dt,
// dt/2) with the gas at t^{n+1}.
void dark_step(State& state, double dt_n, double dt_next, const DarkCentre& centre,
               double lambda = 0.0);

// Interior masses of every gas edge (gas.m) and every dark shell (dark.m_int) by one merge of
// the sorted gas edges with the sorted dark shells, then the dark accelerations. Sorts the
// dark shells first (sort_by_radius).
// `lambda` (hydro::SchemeParams) adds the cosmological constant's lambda r to the dark
// accelerations.
void interior_masses(State& state, double lambda = 0.0);

// The potential energy of the whole system, consistent with the forces (see above).
// With the cosmological constant's -lambda r^2 / 2 per unit mass of every edge and shell.
double potential_energy(const State& state, double lambda = 0.0);

}  // namespace onion::gravity
