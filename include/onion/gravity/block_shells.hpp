#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "onion/core/crossed_mass.hpp"
#include "onion/core/state.hpp"

// Gravity on block timesteps (hydro/levels.hpp), where gas edges and dark shells each take
// steps of their own and cross one another in between.
//
// ShellOrder keeps every gas edge and dark shell in one list by radius. Each element has a path
// over its step, r + v tau + a tau^2 / 2 from its start with its last acceleration (folded back
// at r_c for a dark shell); where a step ends, the element is moved to its place at that tick
// among the others' paths there, and each pair it passes is booked to both as a MassJump: the
// interior mass of each changes by what the other gives it (gravity/shells.hpp's convention: a
// dark shell gives its mass to every shell outside it, a gas edge its edge mass to the dark
// shells outside it; gas edges never pass each other), at the time and radius their paths meet.
// A shell's gravity over its step is then the CrossedMass of its start and the jumps since.
// Only the elements whose steps end are moved, and those next to where they left or arrived
// that are out of place (a pair that passed while both were within their steps is booked, with
// its time, then): O(steps + crossings) per tick, where re-sorting the whole list at every tick
// would cost O(N) (measured: a 1e12 mixed collapse on block steps took 44 s so, against 20 s).
// Every element whose step ends at a tick must arrive before any takes its step, or a pair
// booked after one of them has stepped is lost to that step (docs/block-timesteps.md).
namespace onion::gravity {

class ShellOrder {
 public:
  // A block starts at tick 0 from `state` as interior_masses left it (the dark shells sorted,
  // gas.m and dark.m_int those of now), each path from the state there; a tick lasts `tick`.
  // Elements are numbered edges first, then dark shells in their present order, which the block
  // keeps.
  void begin(const State& state, double tick, double r_c);
  // Element x's step ends at tick `at`: x moves to its place there along its path, and each
  // pair it passes is booked. Then, once its step is taken, end_step moves it again from its
  // end (which starts its next path) and books what it passes then at `at`.
  void arrive(std::size_t x, double at);
  void end_step(std::size_t x, double at, double r, double v, double a);
  // The mass element x feels over its step, from tick t0 for `length` ticks.
  [[nodiscard]] CrossedMass step_mass(std::size_t x, double t0, double length) const;
  // Element x starts a step now, from its interior mass now; the step's jumps count from there.
  double start_step(std::size_t x);
  // The block's clock gains `levels` finer levels: every tick count scales by 2^levels.
  void deepen(int levels);
  // Pairs booked since begin(): the crossings of this block.
  [[nodiscard]] long crossings() const { return crossings_; }
  // Neighbours in the list the wrong way round at `at` (0 once every element has arrived
  // there), and an element's interior mass now: for the tests.
  [[nodiscard]] long descents(double at) const;
  [[nodiscard]] double mass_now(std::size_t x) const { return now_[x]; }

 private:
  std::size_t edges_ = 0;
  double tick_ = 0.0, r_c_ = 0.0;
  std::vector<std::uint32_t> order_;
  std::vector<std::size_t> where_;  // each element's place in order_
  // Each element's path: its step's start (radius, velocity, acceleration, tick), together, as
  // a radius reads all four.
  struct Path {
    double r, v, a, t0;
  };
  std::vector<Path> path_;
  std::vector<double> gives_;  // what each adds to the interior mass of one outside it
  std::vector<double> now_;    // interior mass now
  std::vector<double> start_;
  std::vector<std::vector<MassJump>> jumps_;  // since each element's step started
  long crossings_ = 0;

  [[nodiscard]] double radius(std::size_t x, double at) const;
  // `inner` has just been found inside `outer` at `at` (their radii there given): the pair is
  // booked at the time their paths crossed since the later of their steps' starts.
  void book(std::uint32_t inner, std::uint32_t outer, double at, double r_inner, double r_outer);
  void move(std::size_t x, double at);
  [[nodiscard]] bool out_of_place(std::size_t i, double at) const;
  void settle(std::size_t x, double at);
  std::vector<std::uint32_t> unsettled_;
};

// A dark shell's step of length dt on block timesteps, taken at its end from its start (r0, v0)
// with the mass it felt over the step: the compatible update's drift-kick-drift (r^{n+1} = r^n +
// vbar dt), gravity as the difference quotient -m / (r^n r^{n+1}) of the potential along the
// path (as an edge's, hydro/block_scheme.cpp), so that without crossings the kinetic energy it
// gains is the potential energy lost to round-off. A shell that reaches r_c within the step
// takes two straight legs, in to r_c and out again with the speed it had there. `lambda`
// (hydro::SchemeParams) adds the cosmological constant's pull, its potential's difference
// quotient lambda (r^n + r^{n+1}) / 2.
struct DarkStepEnd {
  double r, v, a;
};
[[nodiscard]] DarkStepEnd dark_block_step(double r0, double v0, double dt, const CrossedMass& mass,
                                          double r_c, bool gravity, double lambda = 0.0);

}  // namespace onion::gravity
