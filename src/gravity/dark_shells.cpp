#include "onion/gravity/dark_shells.hpp"

#include <numeric>

namespace onion {

void DarkShells::resize(std::size_t n) {
  for (auto* a : {&r, &v, &m, &m_int, &accel}) a->assign(n, 0.0);
  order.resize(n);
  std::iota(order.begin(), order.end(), std::uint32_t{0});
  id = order;
}

}  // namespace onion
