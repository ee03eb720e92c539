#pragma once
#include <cstddef>
#include <vector>

#include "onion/core/dark_shells.hpp"

namespace onion {

// Gas shells as a structure of arrays. Edges i = 0..N carry r, v and the interior mass;
// zones i+1/2 = 0..N-1 (stored at index i) carry dm, rho, u, p, q. Edge 0 is the inner wall.
struct GasState {
  // Edge-centred.
  std::vector<double> r;        // radius at t^n
  std::vector<double> v;        // velocity at t^{n-1/2} before a step, t^{n+1/2} after it
  std::vector<double> m;        // total (gas + dark + core) mass interior to the edge, t^n
  std::vector<double> dm_edge;  // eq (13): half of each neighbouring zone's mass
  std::vector<double> accel;    // dv/dt at t^n from pressure and gravity, eq (9)
  // Zone-centred.
  std::vector<double> dm;   // zone mass (fixed: Lagrangian)
  std::vector<double> rho;  // density at t^n
  std::vector<double> u;    // specific internal energy at t^n
  std::vector<double> p;    // thermal pressure at t^n, eq (4)
  std::vector<double> q;    // artificial viscous pressure, eq (15), from the last step

  [[nodiscard]] std::size_t zones() const { return dm.size(); }
  [[nodiscard]] std::size_t edges() const { return r.size(); }

  // Allocates every array for n zones, zero-filled; n = 0 leaves every array empty (no edge).
  void resize(std::size_t n_zones);

  // Every edge-centred and every zone-centred array with its name, for `gas` a GasState or a
  // const one: the lists behind the checkpoint and the zone registry.
  template <class Gas, class F>
  static void for_each_edge_array(Gas& gas, F&& f) {
    f("r", gas.r);
    f("v", gas.v);
    f("m", gas.m);
    f("dm_edge", gas.dm_edge);
    f("accel", gas.accel);
  }
  template <class Gas, class F>
  static void for_each_zone_array(Gas& gas, F&& f) {
    f("dm", gas.dm);
    f("rho", gas.rho);
    f("u", gas.u);
    f("p", gas.p);
    f("q", gas.q);
  }
};

// The complete evolving state of a run.
struct State {
  double t = 0.0;          // code time at t^n
  long step = 0;           // steps taken
  double dt_prev = 0.0;    // dt^{n-1/2}; zero before the first step, which makes it a half kick
  double core_mass = 0.0;  // mass inside the inner wall that still gravitates
  GasState gas;
  DarkShells dark;

  // The end of a step of length dt: t^{n+1} = t^n + dt, which is dt^{n+1/2} for eq (12).
  void advance_clock(double dt) {
    t += dt;
    dt_prev = dt;
    ++step;
  }
};

}  // namespace onion
