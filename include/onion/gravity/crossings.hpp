#pragma once
#include <cstdint>
#include <vector>

#include "onion/core/state.hpp"

// Shells that cross inside a step, for the midpoint step of the compatible update.
//
// Two shells a and b interact through -m_a m_b / max(r_a, r_b) (gravity/shells.hpp): the outer
// one feels the inner one's mass, the inner one nothing of it. When they cross at a fraction f
// of the step, that force jumps, and the interior masses of mid-step count it on one side for
// the whole step: an error in the kick, and in the energy, of order dt for every crossing, so
// that mixed runs converged only at first order in dt. Here each crossing's time comes from the
// straight paths r^n + v^n t (the drift of the midpoint step's first half, to O(dt^2) its
// second), and the mid-step interior mass of both shells is corrected by the mass the other
// gives it for the part of the step it lies outside: the kick is then the force integrated
// piecewise in time, and the work it does matches the change of -m_a m_b / max(r_a, r_b) to
// O(dt^2) per crossing, which makes the error second order again.
//
// Pairs are the gas edge and dark shell, or two dark shells (gas edges never cross). A dark shell
// whose straight path ends inside r_c (reflected or absorbed there within the step) is left out
// of them: its path is not straight.
//
// A reflection off the hard sphere at r_c is the same kind of jump: along the path unfolded
// through r_c the pull of gravity changes sign at the bounce, and the midpoint samples one side
// of it. Its velocity is corrected by the impulse of the other side, 2 a tau for a bounce at tau
// after the midpoint kick's sample and 2 a (dt - tau) before, from the same straight paths.
#include "onion/gravity/shells.hpp"

namespace onion::gravity {

class CrossingKicks {
 public:
  // At t^n, before anything moves: the pairs whose straight paths over dt cross, and when, and
  // the dark shells that the first half drift reflects off r_c.
  void find(const State& state, double dt, const DarkCentre& centre);
  // At t^{n+1/2}, once the interior masses of mid-step are there (dark_step), before the kick:
  // each crossing shell's share of the other, as counted there, replaced by its share over the
  // step (gas.m of the edges, which the gas's kick reads, and the dark shells' accelerations
  // change), and the accelerations of the dark shells that bounce within the step corrected.
  void correct(State& state);
  [[nodiscard]] std::size_t crossings() const { return pairs_.size(); }

 private:
  // A shell of the merged list: bit 31 set for a dark shell (then the rest is its id, else the
  // gas edge's index), bit 30 for a dark shell whose straight path ends inside r_c.
  static constexpr std::uint32_t dark_bit = 1u << 31;
  static constexpr std::uint32_t bent_bit = 1u << 30;
  static constexpr std::uint32_t ref_mask = bent_bit - 1;
  struct Pair {
    std::uint32_t outer, inner;  // tags, by which was outside at t^n
    double f;                    // when they cross, as a fraction of the step
  };
  struct Bounce {
    std::uint32_t id;
    double tau;  // when, from t^n
  };
  double dt_ = 0.0;
  DarkCentre centre_;
  // The merged list, sorted by r0 and then, in place, by r1.
  std::vector<double> r0_, r1_;
  std::vector<std::uint32_t> tag_;
  std::vector<Pair> pairs_;
  std::vector<Bounce> early_bounces_;      // in the first half drift
  std::vector<std::uint32_t> dark_index_;  // by id, at mid-step
};

}  // namespace onion::gravity
