#include "onion/core/dark_shells.hpp"

#include <numeric>

namespace onion {

void DarkShells::resize(std::size_t n) {
  for (auto* a : {&r, &v, &m, &m_int, &accel}) a->assign(n, 0.0);
  id.resize(n);
  std::iota(id.begin(), id.end(), std::uint32_t{0});
}

}  // namespace onion
