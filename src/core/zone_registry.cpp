#include "onion/core/zone_registry.hpp"

#include <algorithm>
#include <cstddef>

namespace onion {

void ZoneRegistry::erase_front(std::size_t count) {
  for (auto& entry : arrays_)
    std::visit(
        [count](auto* a) {
          if (!a->empty()) a->erase(a->begin(), a->begin() + static_cast<std::ptrdiff_t>(count));
        },
        entry);
}

void ZoneRegistry::move_to_front(std::size_t j) {
  for (auto& entry : arrays_)
    std::visit(
        [j](auto* a) {
          if (a->empty()) return;
          const auto at = a->begin() + static_cast<std::ptrdiff_t>(j);
          std::rotate(a->begin(), at, at + 1);
        },
        entry);
}

}  // namespace onion
