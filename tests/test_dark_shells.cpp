#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <doctest/doctest.h>

#include "onion/gravity/shells.hpp"
#include "onion/hydro/gas_scheme.hpp"

using namespace onion;

namespace {

// A few gas zones and many dark shells scattered through and around them.
State mixed(std::size_t n_dark, unsigned seed) {
  State s;
  s.core_mass = 0.25;
  s.gas.resize(5);
  s.gas.r = {0.1, 0.3, 0.4, 0.7, 0.9, 1.3};
  s.gas.dm = {1.0, 2.0, 0.5, 1.5, 3.0};
  hydro::edge_masses(s.gas.dm, s.gas.dm_edge);
  s.dark.resize(n_dark);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> radius(0.05, 1.6), mass(0.1, 1.0);
  for (std::size_t j = 0; j < n_dark; ++j) {
    s.dark.r[j] = radius(rng);
    s.dark.m[j] = mass(rng);
  }
  return s;
}

}  // namespace

TEST_CASE("incremental sort agrees with std::sort after random perturbations") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> kick(0.0, 1e-3);
  std::vector<double> r(5000);
  for (auto& x : r) x = uni(rng);
  std::vector<std::uint32_t> order(r.size());
  std::iota(order.begin(), order.end(), 0u);
  gravity::sort_incrementally(r, order);
  for (int step = 0; step < 20; ++step) {
    for (auto& x : r) x += kick(rng);
    gravity::sort_incrementally(r, order);
    std::vector<std::uint32_t> expected(r.size());
    std::iota(expected.begin(), expected.end(), 0u);
    std::sort(expected.begin(), expected.end(), [&](auto a, auto b) { return r[a] < r[b]; });
    for (std::size_t k = 0; k < r.size(); ++k) REQUIRE(r[order[k]] == r[expected[k]]);
  }
}

TEST_CASE("interior masses with crossing shells against a brute-force count") {
  for (unsigned seed : {1u, 2u, 3u}) {
    State s = mixed(200, seed);
    gravity::interior_masses(s);
    // Gas edge: core + every gas zone inside the edge + every dark shell inside.
    for (std::size_t i = 0; i < s.gas.edges(); ++i) {
      double m = s.core_mass;
      for (std::size_t z = 0; z < i; ++z) m += s.gas.dm[z];
      for (std::size_t j = 0; j < s.dark.size(); ++j)
        if (s.dark.r[j] < s.gas.r[i]) m += s.dark.m[j];
      CHECK(s.gas.m[i] == doctest::Approx(m).epsilon(1e-13));
    }
    // Dark shell: core + edge masses of gas edges inside + dark shells inside + half itself.
    for (std::size_t j = 0; j < s.dark.size(); ++j) {
      double m = s.core_mass + 0.5 * s.dark.m[j];
      for (std::size_t i = 0; i < s.gas.edges(); ++i)
        if (s.gas.r[i] <= s.dark.r[j]) m += s.gas.dm_edge[i];
      for (std::size_t k = 0; k < s.dark.size(); ++k)
        if (s.dark.r[k] < s.dark.r[j]) m += s.dark.m[k];
      CHECK(s.dark.m_int[j] == doctest::Approx(m).epsilon(1e-13));
      CHECK(s.dark.accel[j] == doctest::Approx(-m / (s.dark.r[j] * s.dark.r[j])).epsilon(1e-13));
    }
  }
}

TEST_CASE("the potential energy is the sum of pair energies -m_a m_b / max(r_a, r_b)") {
  State s = mixed(50, 11);
  s.core_mass = 0.0;
  gravity::interior_masses(s);
  // Gas-gas by the scheme's own sum; every pair with a dark shell by the thin-shell formula.
  double w = 0.0;
  for (std::size_t i = 0; i < s.gas.edges(); ++i) {
    double gas_inside = 0.0;
    for (std::size_t z = 0; z < i; ++z) gas_inside += s.gas.dm[z];
    w -= s.gas.dm_edge[i] * gas_inside / s.gas.r[i];
    for (std::size_t j = 0; j < s.dark.size(); ++j)
      w -= s.gas.dm_edge[i] * s.dark.m[j] / std::max(s.gas.r[i], s.dark.r[j]);
  }
  for (std::size_t j = 0; j < s.dark.size(); ++j) {
    w -= 0.5 * s.dark.m[j] * s.dark.m[j] / s.dark.r[j];
    for (std::size_t k = j + 1; k < s.dark.size(); ++k)
      w -= s.dark.m[j] * s.dark.m[k] / std::max(s.dark.r[j], s.dark.r[k]);
  }
  CHECK(gravity::potential_energy(s) == doctest::Approx(w).epsilon(1e-12));
}

TEST_CASE("reflection at the hard sphere keeps the speed") {
  State s;
  s.dark.resize(2);
  s.dark.r = {0.15, 0.5};
  s.dark.v = {-1.0, -1.0};
  s.dark.accel = {0.0, 0.0};
  gravity::dark_kick_drift(s.dark, 0.0, 0.1, 0.1);
  CHECK(s.dark.r[0] == doctest::Approx(0.15));  // 0.15 - 0.1 = 0.05, folded back to 0.15
  CHECK(s.dark.v[0] == 1.0);
  CHECK(s.dark.r[1] == doctest::Approx(0.4));
  CHECK(s.dark.v[1] == -1.0);
}

TEST_CASE("a thorough shuffle hands over to the radix sort and still sorts exactly") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> uni(1e-3, 50.0);
  for (const std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{1000}, std::size_t{20000}}) {
    std::vector<double> r(n);
    for (auto& x : r) x = uni(rng);
    if (n > 0) r.front() = 0.0;  // the centre itself must order first
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), rng);  // far beyond the insertion budget
    gravity::sort_incrementally(r, order);
    bool sorted = true;
    for (std::size_t k = 1; k < n; ++k) sorted = sorted && r[order[k - 1]] <= r[order[k]];
    CHECK(sorted);
    std::vector<std::uint32_t> seen(order);
    std::sort(seen.begin(), seen.end());
    for (std::size_t k = 0; k < n; ++k) REQUIRE(seen[k] == k);
  }
}
