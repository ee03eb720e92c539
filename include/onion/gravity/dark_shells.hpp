#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace onion {

// Collisionless dark-matter shells as a structure of arrays (§2.1 eqs 7-8, §2.3 eqs 16-17).
// Shells cross each other and the gas freely; `order` lists them by increasing radius and is
// kept sorted incrementally, since shells move little relative to one another in one step.
struct DarkShells {
  std::vector<double> r;      // radius at t^n
  std::vector<double> v;      // velocity at t^{n-1/2} before a step, t^{n+1/2} after it
  std::vector<double> m;      // shell mass (fixed)
  std::vector<double> m_int;  // mass interior to the shell at t^n (see gravity/shells.hpp)
  std::vector<double> accel;  // -m_int / r^2 at t^n
  std::vector<std::uint32_t> order;  // indices by increasing r
  // The shell's index at t = 0, kept when shells inside an absorbing centre are removed
  // (gravity::absorb_inside), so that outputs can follow each shell.
  std::vector<std::uint32_t> id;

  [[nodiscard]] std::size_t size() const { return r.size(); }
  void resize(std::size_t n);  // zero-filled; order and id = identity
};

}  // namespace onion
