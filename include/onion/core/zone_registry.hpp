#pragma once
#include <cstddef>
#include <variant>
#include <vector>

// The per-zone arrays of a run, gas and otherwise (zone ids, the step's temperatures, an
// integrator's per-zone state), each registered once by its owner, so that a zone removed at
// the inner wall or moved under a cushion takes all of its values along and none is missed.
// Arrays indexed by a zone's number at t = 0 (shell events, freezing flags) do not move and
// are not registered. An empty array (state not made yet) is left alone; any other must hold
// one value per zone.
namespace onion {

class ZoneRegistry {
 public:
  // The array must outlive the registry (its owner's member, not a temporary).
  void add(std::vector<double>& values) { arrays_.emplace_back(&values); }
  void add(std::vector<std::size_t>& values) { arrays_.emplace_back(&values); }

  // Zones 0 .. count-1 leave: zone i + count becomes zone i.
  void erase_front(std::size_t count);
  // Zone j moves to the front; zones 0 .. j-1 move one place out.
  void move_to_front(std::size_t j);

 private:
  std::vector<std::variant<std::vector<double>*, std::vector<std::size_t>*>> arrays_;
};

}  // namespace onion
