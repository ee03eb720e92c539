#include "onion/gravity/shells.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <utility>
#include <vector>

#include <limits>

namespace onion::gravity {

namespace {

// LSD radix sort of `order` by radius, 16 bits a pass: O(N) whatever the disorder. Radii are
// non-negative, so their IEEE-754 bit patterns order like the numbers. Passes in which every
// key has the same digit (the high bits of radii within a few decades) are skipped.
void radix_sort_by_radius(std::span<const double> r, std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  std::vector<std::uint64_t> keys(n), keys_out(n);
  std::vector<std::uint32_t> out(n);
  for (std::size_t k = 0; k < n; ++k) keys[k] = std::bit_cast<std::uint64_t>(r[order[k]]);
  std::vector<std::size_t> count(1u << 16);
  for (unsigned shift = 0; shift < 64; shift += 16) {
    std::fill(count.begin(), count.end(), 0);
    for (const std::uint64_t key : keys) ++count[(key >> shift) & 0xFFFFu];
    if (count[(keys[0] >> shift) & 0xFFFFu] == n) continue;
    std::size_t sum = 0;
    for (std::size_t& c : count) sum += std::exchange(c, sum);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t at = count[(keys[k] >> shift) & 0xFFFFu]++;
      keys_out[at] = keys[k];
      out[at] = order[k];
    }
    keys.swap(keys_out);
    order.swap(out);
  }
}

}  // namespace

void sort_incrementally(std::span<const double> r, std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  // Insertion sort from the previous order costs O(N + inversions), which is O(N) for smooth
  // motion; where many shells cross in one step (a virialised halo of 1e6 shells), the moves
  // exceed this budget and the radix sort, O(N) regardless, takes over from where it stands.
  std::size_t budget = 32 * n + 64;
  for (std::size_t k = 1; k < n; ++k) {
    const std::uint32_t j = order[k];
    const double rj = r[j];
    std::size_t at = k;
    while (at > 0 && r[order[at - 1]] > rj) {
      order[at] = order[at - 1];
      --at;
    }
    order[at] = j;
    const std::size_t moved = k - at;
    if (moved > budget) {
      radix_sort_by_radius(r, order);
      return;
    }
    budget -= moved;
  }
}

void dark_kick_drift(DarkShells& dark, double dt_n, double dt_next, double r_c) {
  double* r = dark.r.data();
  double* v = dark.v.data();
  const double* a = dark.accel.data();
  for (std::size_t j = 0; j < dark.size(); ++j) {
    v[j] += a[j] * dt_n;  // eq (16), with its dt
    double rj = r[j] + v[j] * dt_next;  // eq (17)
    if (rj < r_c) {
      // Elastic reflection off the hard sphere: the path folded back at r_c, speed kept.
      rj = 2.0 * r_c - rj;
      v[j] = -v[j];
    }
    r[j] = rj;
  }
}

std::size_t absorb_inside(State& state, double r_c) {
  DarkShells& d = state.dark;
  const std::size_t n = d.size();
  std::size_t first = 0;
  while (first < n && !(d.r[first] < r_c)) ++first;
  if (first == n) return 0;
  constexpr std::uint32_t gone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> new_index(n, gone);
  std::size_t kept = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (d.r[j] < r_c) {
      state.core_mass += d.m[j];
      continue;
    }
    new_index[j] = static_cast<std::uint32_t>(kept);
    d.r[kept] = d.r[j];
    d.v[kept] = d.v[j];
    d.m[kept] = d.m[j];
    d.m_int[kept] = d.m_int[j];
    d.accel[kept] = d.accel[j];
    d.id[kept] = d.id[j];
    ++kept;
  }
  for (auto* a : {&d.r, &d.v, &d.m, &d.m_int, &d.accel}) a->resize(kept);
  d.id.resize(kept);
  std::size_t k = 0;
  for (const std::uint32_t j : d.order)
    if (new_index[j] != gone) d.order[k++] = new_index[j];
  d.order.resize(kept);
  return n - kept;
}

void dark_step(State& state, double dt_next, const DarkCentre& centre) {
  const double dt_n = 0.5 * (state.dt_prev + dt_next);  // eq (12)
  if (centre.absorbing) {
    // No reflection: a shell that crosses r_c is absorbed instead.
    dark_kick_drift(state.dark, dt_n, dt_next, -std::numeric_limits<double>::infinity());
    absorb_inside(state, centre.r_c);
  } else {
    dark_kick_drift(state.dark, dt_n, dt_next, centre.r_c);
  }
  interior_masses(state);
}

void interior_masses(State& state) {
  GasState& gas = state.gas;
  DarkShells& dark = state.dark;
  sort_incrementally(dark.r, dark.order);
  const std::size_t edges = gas.edges();
  const std::size_t nd = dark.size();
  double zones_inside = 0.0;      // gas zones inside the current gas edge: the paper's m_i
  double gas_edges_inside = 0.0;  // edge masses of gas edges inside the current dark shell
  double dark_inside = 0.0;
  std::size_t i = 0, k = 0;
  // One merge of the two sorted sequences. At equal radii the gas edge counts as inside the
  // dark shell, not the reverse, so every pair is counted once.
  while (i < edges || k < nd) {
    if (k == nd || (i < edges && gas.r[i] <= dark.r[dark.order[k]])) {
      gas.m[i] = state.core_mass + zones_inside + dark_inside;
      gas_edges_inside += gas.dm_edge[i];
      if (i < gas.zones()) zones_inside += gas.dm[i];
      ++i;
    } else {
      const std::uint32_t j = dark.order[k];
      dark.m_int[j] = state.core_mass + gas_edges_inside + dark_inside + 0.5 * dark.m[j];
      dark_inside += dark.m[j];
      ++k;
    }
  }
  for (std::size_t j = 0; j < nd; ++j) dark.accel[j] = -dark.m_int[j] / (dark.r[j] * dark.r[j]);
}

double potential_energy(const State& state) {
  const GasState& gas = state.gas;
  const DarkShells& dark = state.dark;
  double w = 0.0;
  for (std::size_t i = 0; i < gas.edges(); ++i)
    if (gas.r[i] > 0.0) w -= gas.dm_edge[i] * gas.m[i] / gas.r[i];
  for (std::size_t j = 0; j < dark.size(); ++j) w -= dark.m[j] * dark.m_int[j] / dark.r[j];
  return w;
}

}  // namespace onion::gravity
