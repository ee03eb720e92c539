#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace onion {

// Scratch space of the dark shells' sort (gravity/shells.cpp), kept between steps so that a
// step allocates nothing; none of it is state (a copy or a restart may start it empty).
struct DarkSortWorkspace {
  std::vector<std::uint64_t> items, items_out;  // (radix key, shell index)
  std::vector<double> swap;
  std::vector<std::uint32_t> swap_id;
  // Steps left on which the radix sort is taken at once: once a step has shown that the
  // shells cross too much for the insertion sort, the next ones will too (the crossing rate
  // changes on a dynamical time, over hundreds of steps). Either sort gives the same order.
  int radix_steps = 0;
};

// Collisionless dark-matter shells as a structure of arrays (§2.1 eqs 7-8, §2.3 eqs 16-17),
// stored in order of increasing radius: the interior masses come from one sequential pass,
// and every other pass reads memory in order. Shells cross each other and the gas freely;
// after each drift gravity::sort_by_radius restores the order, moving r, v, m and id together.
struct DarkShells {
  std::vector<double> r;  // radius at t^n
  // velocity at t^{n-1/2} before a step, t^{n+1/2} after it; at t^n with the compatible update
  std::vector<double> v;
  std::vector<double> m;      // shell mass (fixed)
  std::vector<double> m_int;  // mass interior to the shell at t^n (see gravity/shells.hpp)
  std::vector<double> accel;  // -m_int / r^2 at t^n
  // The shell's index at t = 0: the shells change places as they cross, and those inside an
  // absorbing centre are removed (gravity::absorb_inside), so outputs follow each shell by it.
  std::vector<std::uint32_t> id;
  DarkSortWorkspace sort;

  [[nodiscard]] std::size_t size() const { return r.size(); }
  void resize(std::size_t n);  // zero-filled; id = identity (radii given in increasing order)
};

}  // namespace onion
