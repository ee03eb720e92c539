#pragma once
#include <span>

// The mass a shell's gravity feels over a step of block timesteps in which other shells cross
// it (gas edges and dark shells; gravity/block_shells.hpp finds the crossings, hydro and
// gravity both take steps with it).
//
// The shell moves from r0 to r1. Its interior mass is m_start until the first crossing, then
// jumps by each crossing's dm where the two shells met, at r_x. The kinetic energy gravity gives
// it is the integral of -m dr / r^2 along the way, m_start (1/r1 - 1/r0) + sum dm (1/r1 - 1/r_x);
// written as the difference quotient -m_eff / (r0 r1) over the whole step, each jump weighs
// (1/r_x - 1/r1) / (1/r0 - 1/r1). Both shells of a pair book the same r_x, so the energy one
// gains from the other's pull before they meet and the other from its pull after add up to the
// change of their potential -m_a m_b / max(r_a, r_b): each crossing conserves energy to
// round-off, however well its time and place were found. A weight outside [0, 1] (a shell that
// hardly moves, or met the other off its own path) would turn an error in r_x into a kick; the
// jump then counts by its share of the step's time, and its energy to the error in r_x.
//
// The weights are taken apart as (A - B / r1) / (1/r0 - 1/r1), A = sum dm / r_x and B = sum dm,
// so that the fixed point in r1 of a step costs O(1) a pass however many shells crossed; which
// jumps are on the path is decided once, from a first estimate of r1.
namespace onion {

struct MassJump {
  double at;  // when, in ticks of the block (fractional)
  double r;   // where: the radius the two shells met at, booked to both
  double dm;  // the change of the interior mass then
};

struct CrossedMass {
  double start = 0.0;  // the interior mass at the step's start
  double t0 = 0.0;     // the step's start and length, in ticks
  double length = 1.0;
  std::span<const MassJump> jumps;

  // The mass over a step from r0 to about r1_estimate, as a function of the step's end r1.
  struct OverPath {
    double r0, fixed, a, b;
    [[nodiscard]] bool fixed_mass() const { return b == 0.0 && a == 0.0; }
    [[nodiscard]] double at(double r1) const {
      return fixed_mass() ? fixed : fixed + (a - b / r1) / (1.0 / r0 - 1.0 / r1);
    }
  };
  // The jumps from tick `from` on (all by default: a step's second leg after a bounce takes
  // only its own).
  [[nodiscard]] OverPath over_path(double r0, double r1_estimate, double from = -1.0) const {
    OverPath p{r0, start, 0.0, 0.0};
    const double span = 1.0 / r0 - 1.0 / r1_estimate;
    for (const MassJump& j : jumps) {
      if (j.at < from) continue;
      const double w = (1.0 / j.r - 1.0 / r1_estimate) / span;
      if (w >= 0.0 && w <= 1.0) {
        p.a += j.dm / j.r;
        p.b += j.dm;
      } else {
        p.fixed += j.dm * (1.0 - (j.at - t0) / length);
      }
    }
    return p;
  }
};

}  // namespace onion
