#pragma once
#include <span>

// The mass a shell's gravity feels over a step of block timesteps in which other shells cross
// it (gas edges and dark shells; gravity/block_shells.hpp finds the crossings, hydro and
// gravity both take steps with it).
//
// The shell moves from r0 to r1 along r0 + (r1 - r0) s, s the fraction of the step. Its interior
// mass is m_start until the first crossing, then jumps by each crossing's dm at its s. The
// kinetic energy gravity gives it is the integral of -m dr / r^2 along that path, piecewise
// m (1/r1 - 1/r0); written as the difference quotient -m_eff / (r0 r1) over the whole path, each
// jump weighs (1/r_x - 1/r1) / (1/r0 - 1/r1) = (1 - s) r0 / r_x, with r_x its radius on the path.
// That weight counts the jump by the share of the path in 1/r after it, not of the time: a shell
// at rest that another passes gains no energy from the jump, which is right, since the pair's
// potential -m_a m_b / max(r_a, r_b) is continuous at the crossing and the moving shell does the
// work. So the energy of each crossing balances to the difference between the crossing radius
// the two shells' paths meet at and the one each books (second order in the step).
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

  [[nodiscard]] double over(double r0, double r1) const {
    double m = start;
    const double span = 1.0 / r0 - 1.0 / r1;
    for (const MassJump& j : jumps) {
      const double w = (1.0 / j.r - 1.0 / r1) / span;
      // A shell that hardly moves, or met the other off its own path: by its share of the time.
      m += j.dm * (w >= 0.0 && w <= 1.0 ? w : 1.0 - (j.at - t0) / length);
    }
    return m;
  }
};

}  // namespace onion
