#include "onion/hydro/levels.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace onion::hydro {

namespace {
// 2^-k, exactly, for 0 <= k <= 1022: what ldexp gives, without its call.
double inverse_power_of_two(int k) {
  return std::bit_cast<double>(static_cast<std::uint64_t>(1023 - k) << 52);
}
}  // namespace

int level_for(double limit, double delta, int depth) {
  if (delta <= limit) return 0;
  if (!(limit > 0.0)) return depth;  // NaN too
  // From 2^k <= delta / limit < 2^(k + 1), checked as the step delta / 2^k will be taken.
  return level_near(limit, delta, depth, std::ilogb(delta / limit));
}

void limit_neighbours(std::span<int> levels) {
  for (std::size_t i = 1; i < levels.size(); ++i)
    levels[i] = std::max(levels[i], levels[i - 1] - 1);
  for (std::size_t i = levels.size(); i-- > 1;)
    levels[i - 1] = std::max(levels[i - 1], levels[i] - 1);
}

int level_near(double limit, double delta, int depth, int hint) {
  int k = std::clamp(hint, 0, depth);
  while (k > 0 && delta * inverse_power_of_two(k - 1) <= limit) --k;
  while (k < depth && !(delta * inverse_power_of_two(k) <= limit)) ++k;
  return k;
}

int aligned_level(Tick now, const BlockClock& clock) {
  if (now == 0) return 0;
  return std::max(0, clock.depth() - std::countr_zero(static_cast<std::uint64_t>(now)));
}

int next_level(int current, int wanted, Tick now, const BlockClock& clock) {
  if (wanted >= current) return wanted;
  if (current == 0 || now % clock.ticks(current - 1) != 0) return current;
  return current - 1;
}

}  // namespace onion::hydro
