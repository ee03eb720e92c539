#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

// The levels of block timesteps (Makino 1991; Springel 2005, §5): a block of length delta is
// 2^depth ticks, and an element (gas edge or zone) at level k takes steps of delta / 2^k, that
// is 2^(depth - k) ticks, each starting on a multiple of its length, so that the steps of every
// level end together with those of every finer one.
namespace onion::hydro {

using Tick = std::int64_t;

class BlockClock {
 public:
  BlockClock() = default;
  BlockClock(double start, double length, int depth) : t0(start), delta(length) {
    set_depth(depth);
  }

  double t0 = 0.0;     // the block's start
  double delta = 0.0;  // its length

  [[nodiscard]] int depth() const { return depth_; }  // the finest level
  void set_depth(int depth) {
    depth_ = depth;
    tick_ = std::ldexp(delta, -depth);
  }
  [[nodiscard]] Tick end() const { return Tick{1} << depth_; }
  [[nodiscard]] Tick ticks(int level) const { return Tick{1} << (depth_ - level); }
  // Code time of `count` ticks (half ticks: half_duration): one rounding, and exact for a
  // power of two, so a step of one level is delta / 2^k to the bit.
  [[nodiscard]] double duration(Tick count) const { return static_cast<double>(count) * tick_; }
  [[nodiscard]] double half_duration(Tick half_ticks) const {
    return static_cast<double>(half_ticks) * (0.5 * tick_);
  }
  [[nodiscard]] double time(Tick at) const { return t0 + duration(at); }

 private:
  int depth_ = 0;
  double tick_ = 0.0;
};

// From tick `at` to the next multiple of `ticks`: a whole step where `at` is one, and what is
// left of one after a wake-up.
[[nodiscard]] inline Tick to_next_multiple(Tick at, Tick ticks) {
  return (at / ticks + 1) * ticks - at;
}

// The coarsest level whose step fits in `limit`: the smallest k in [0, depth] with
// delta / 2^k <= limit; depth if none does (NaN too).
inline constexpr int kMaxDepth = 60;  // ticks are 64-bit, and 2^-60 delta a normal double
[[nodiscard]] int level_for(double limit, double delta, int depth);
// The same, searched from `hint` (an element's level so far: levels change by little).
[[nodiscard]] int level_near(double limit, double delta, int depth, int hint);

// The neighbour limiter (Saitoh & Makino 2009) at a block's start: each zone is made fine
// enough that levels of adjacent zones differ by at most one, by refining only.
void limit_neighbours(std::span<int> zone_levels);

// The level of an element whose step ends at tick `now` and whose criteria ask for `wanted`:
// it may fall (refine) to any level, but rise only by one, and only where the coarser step
// would start on a multiple of its own length.
[[nodiscard]] int next_level(int current, int wanted, Tick now, const BlockClock& clock);

// The coarsest level whose steps may start at tick `now` (0 at the block's start).
[[nodiscard]] int aligned_level(Tick now, const BlockClock& clock);

// An edge steps at least as finely as either of its zones, so that each zone's step ends with
// its edges' steps: the larger of its own level and theirs (edge e lies between zones e-1, e).
[[nodiscard]] inline int edge_level(int own, std::span<const int> zone_levels, std::size_t e) {
  int k = own;
  if (e >= 1 && zone_levels[e - 1] > k) k = zone_levels[e - 1];
  if (e < zone_levels.size() && zone_levels[e] > k) k = zone_levels[e];
  return k;
}

}  // namespace onion::hydro
