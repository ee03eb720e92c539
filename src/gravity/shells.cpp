#include "onion/gravity/shells.hpp"

#include <bit>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "onion/core/multiversion.hpp"

namespace onion::gravity {

namespace {

constexpr std::size_t unlimited = std::numeric_limits<std::size_t>::max();

// Insertion sort by radius from the present order, moving r, v, m and id together. Gives up,
// leaving the shells permuted but not yet sorted, once the moves would exceed `budget`.
bool insertion_sort(DarkShells& d, std::size_t budget) {
  double* r = d.r.data();
  double* v = d.v.data();
  double* m = d.m.data();
  std::uint32_t* id = d.id.data();
  const std::size_t n = d.size();
  for (std::size_t k = 1; k < n; ++k) {
    const double rk = r[k];
    if (!(r[k - 1] > rk)) continue;  // in place: the whole cost of a step without crossing
    const double vk = v[k], mk = m[k];
    const std::uint32_t ik = id[k];
    std::size_t at = k;
    do {
      r[at] = r[at - 1];
      v[at] = v[at - 1];
      m[at] = m[at - 1];
      id[at] = id[at - 1];
      --at;
    } while (at > 0 && r[at - 1] > rk);
    r[at] = rk;
    v[at] = vk;
    m[at] = mk;
    id[at] = ik;
    const std::size_t moved = k - at;
    if (moved > budget) return false;
    budget -= moved;
  }
  return true;
}

// LSD radix sort by the upper 32 bits of each radius (sign, exponent and 20 bits of mantissa,
// flipped so that the unsigned keys order like the numbers, negatives included), 11 bits a
// pass, stable: O(N) whatever the disorder, in three passes over 8-byte (key, index) items
// into 2048 buckets, whose write positions stay in the L1 cache. A pass whose digit is the
// same for every key (the high bits, when the radii span less than a factor 2^k) is skipped.
// Shells whose radii agree in those 32 bits (to 1e-6) keep their previous order; the
// insertion sort after this one orders them exactly. Then r, v, m and id are gathered in the
// new order: the permutation moves each shell by a few hundred places at most, so the
// gathers read memory nearly in order.
void radix_sort(DarkShells& d) {
  const std::size_t n = d.size();
  DarkSortWorkspace& w = d.sort;
  w.items.resize(n);
  w.items_out.resize(n);
  constexpr unsigned bits = 11, buckets = 1u << bits, passes = 3;
  std::vector<std::uint32_t> count(passes * buckets, 0);
  const double* r = d.r.data();
  std::uint64_t* items = w.items.data();
  // Each item is the key in the upper half and the shell's index in the lower: one load and
  // one store per shell and pass.
  for (std::size_t k = 0; k < n; ++k) {
    const auto hi = static_cast<std::uint32_t>(std::bit_cast<std::uint64_t>(r[k]) >> 32);
    const std::uint32_t key = hi ^ ((hi >> 31) != 0 ? 0xFFFFFFFFu : 0x80000000u);
    items[k] = (std::uint64_t{key} << 32) | k;
    ++count[key & (buckets - 1)];
    ++count[buckets + ((key >> bits) & (buckets - 1))];
    ++count[2 * buckets + (key >> (2 * bits))];
  }
  for (unsigned pass = 0; pass < passes; ++pass) {
    std::uint32_t* c = count.data() + pass * buckets;
    const unsigned shift = 32 + pass * bits;
    if (c[(w.items[0] >> shift) & (buckets - 1)] == n) continue;
    std::uint32_t sum = 0;
    for (unsigned b = 0; b < buckets; ++b) sum += std::exchange(c[b], sum);
    const std::uint64_t* in = w.items.data();
    std::uint64_t* out = w.items_out.data();
    for (std::size_t k = 0; k < n; ++k) out[c[(in[k] >> shift) & (buckets - 1)]++] = in[k];
    w.items.swap(w.items_out);
  }
  const std::uint64_t* order = w.items.data();
  constexpr std::uint64_t low = 0xFFFFFFFFu;
  for (std::vector<double>* a : {&d.r, &d.v, &d.m}) {
    w.swap.resize(n);
    const double* in = a->data();
    double* out = w.swap.data();
    for (std::size_t k = 0; k < n; ++k) out[k] = in[order[k] & low];
    a->swap(w.swap);
  }
  w.swap_id.resize(n);
  for (std::size_t k = 0; k < n; ++k) w.swap_id[k] = d.id[order[k] & low];
  d.id.swap(w.swap_id);
}

// Whether r is in increasing order: one branch-free pass (a flag set by a select, the reduction
// gcc vectorises; see sim/invariants.cpp).
ONION_MULTIVERSION
bool is_sorted(const double* __restrict r, std::size_t n) {
  double descents = 0.0;
  for (std::size_t k = 1; k < n; ++k) descents = r[k - 1] > r[k] ? 1.0 : descents;
  return descents == 0.0;
}

// a = -m_int / r^2 of every dark shell: one vectorised pass.
ONION_MULTIVERSION
void dark_accelerations(const double* __restrict m_int, const double* __restrict r,
                        double* __restrict a, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) a[j] = -m_int[j] / (r[j] * r[j]);
}

}  // namespace

void sort_by_radius(DarkShells& dark) {
  const std::size_t n = dark.size();
  DarkSortWorkspace& w = dark.sort;
  // Break-even between the sorts, measured with bench_dark_step: the radix sort costs about
  // 10 ns a shell (more at 1e6 shells, out of cache), the insertion sort about 6 ns per shell
  // out of place (a mispredicted branch each), so from a fraction of a move per shell on the
  // radix sort is as cheap. A step that runs out of this budget has cost little more than the
  // radix sort, and the next 32 steps go straight to it.
  constexpr std::size_t shells_per_move = 4;
  constexpr int radix_run = 32;
  if (w.radix_steps > 0) {
    --w.radix_steps;
    if (is_sorted(dark.r.data(), n)) return;  // e.g. the interior masses again after a freeze
  } else if (insertion_sort(dark, n / shells_per_move + 64)) {
    return;
  } else {
    w.radix_steps = radix_run;
  }
  radix_sort(dark);
  insertion_sort(dark, unlimited);
}

void dark_kick_drift(DarkShells& dark, double dt_n, double dt_next, double r_c) {
  double* r = dark.r.data();
  double* v = dark.v.data();
  const double* a = dark.accel.data();
  for (std::size_t j = 0; j < dark.size(); ++j) {
    v[j] += a[j] * dt_n;                // eq (16), with its dt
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
  std::size_t kept = first;
  for (std::size_t j = first; j < n; ++j) {
    if (d.r[j] < r_c) {
      state.core_mass += d.m[j];
      continue;
    }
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
  return n - kept;
}

void dark_step(State& state, double dt_n, double dt_next, const DarkCentre& centre, double lambda) {
  if (centre.absorbing) {
    // No reflection: a shell that crosses r_c is absorbed instead.
    dark_kick_drift(state.dark, dt_n, dt_next, -std::numeric_limits<double>::infinity());
    absorb_inside(state, centre.r_c);
  } else {
    dark_kick_drift(state.dark, dt_n, dt_next, centre.r_c);
  }
  interior_masses(state, lambda);
}

void interior_masses(State& state, double lambda) {
  GasState& gas = state.gas;
  DarkShells& dark = state.dark;
  sort_by_radius(dark);
  const std::size_t edges = gas.edges();
  const std::size_t nd = dark.size();
  const double* rd = dark.r.data();
  const double* md = dark.m.data();
  double* m_int = dark.m_int.data();
  const double core = state.core_mass;
  double zones_inside = 0.0;      // gas zones inside the current gas edge: the paper's m_i
  double gas_edges_inside = 0.0;  // edge masses of gas edges inside the current dark shell
  double dark_inside = 0.0;
  std::size_t k = 0;
  // One merge of the two sorted sequences. At equal radii the gas edge counts as inside the
  // dark shell, not the reverse, so every pair is counted once.
  for (std::size_t i = 0; i < edges; ++i) {
    const double rg = gas.r[i];
    for (; k < nd && rd[k] < rg; ++k) {
      m_int[k] = core + gas_edges_inside + dark_inside + 0.5 * md[k];
      dark_inside += md[k];
    }
    gas.m[i] = core + zones_inside + dark_inside;
    gas_edges_inside += gas.dm_edge[i];
    if (i < gas.zones()) zones_inside += gas.dm[i];
  }
  for (; k < nd; ++k) {
    m_int[k] = core + gas_edges_inside + dark_inside + 0.5 * md[k];
    dark_inside += md[k];
  }
  dark_accelerations(m_int, rd, dark.accel.data(), nd);
  if (lambda != 0.0)
    for (std::size_t j = 0; j < nd; ++j) dark.accel[j] += lambda * rd[j];
}

double potential_energy(const State& state, double lambda) {
  const GasState& gas = state.gas;
  const DarkShells& dark = state.dark;
  double w = 0.0;
  for (std::size_t i = 0; i < gas.edges(); ++i)
    if (gas.r[i] > 0.0) w -= gas.dm_edge[i] * gas.m[i] / gas.r[i];
  for (std::size_t j = 0; j < dark.size(); ++j) w -= dark.m[j] * dark.m_int[j] / dark.r[j];
  if (lambda != 0.0) {
    double moment = 0.0;  // sum m r^2
    for (std::size_t i = 0; i < gas.edges(); ++i) moment += gas.dm_edge[i] * gas.r[i] * gas.r[i];
    for (std::size_t j = 0; j < dark.size(); ++j) moment += dark.m[j] * dark.r[j] * dark.r[j];
    w -= 0.5 * lambda * moment;
  }
  return w;
}

}  // namespace onion::gravity
