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

// Shells whose v, m and id say which shell they are, so that a sort that moved one array
// without the others is seen.
DarkShells tagged(const std::vector<double>& r) {
  DarkShells d;
  d.resize(r.size());
  d.r = r;
  for (std::size_t j = 0; j < r.size(); ++j) {
    d.v[j] = -static_cast<double>(j);
    d.m[j] = 1.0 + static_cast<double>(j);
  }
  return d;
}

// sort_by_radius must give the stable sort by radius of the order it was given (ties keep
// their order, whichever sort ran), with every shell's r, v, m and id still together.
void check_stable_sort(DarkShells& d) {
  const DarkShells before = d;
  std::vector<std::size_t> expected(d.size());
  std::iota(expected.begin(), expected.end(), std::size_t{0});
  std::stable_sort(expected.begin(), expected.end(),
                   [&](std::size_t a, std::size_t b) { return before.r[a] < before.r[b]; });
  gravity::sort_by_radius(d);
  REQUIRE(d.size() == before.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    const std::size_t j = expected[k];
    REQUIRE(d.id[k] == before.id[j]);
    REQUIRE(d.r[k] == before.r[j]);
    REQUIRE(d.v[k] == before.v[j]);
    REQUIRE(d.m[k] == before.m[j]);
  }
}

}  // namespace

TEST_CASE("the incremental sort is the stable sort after small random moves") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> kick(0.0, 1e-3);
  std::vector<double> r(5000);
  for (auto& x : r) x = uni(rng);
  DarkShells d = tagged(r);
  check_stable_sort(d);
  for (int step = 0; step < 20; ++step) {
    for (auto& x : d.r) x += kick(rng);
    // A few exact ties, which must keep their order.
    for (std::size_t k = 10; k < d.size(); k += 500) d.r[k] = d.r[k - 7];
    check_stable_sort(d);
  }
}

TEST_CASE("a thorough shuffle hands over to the radix sort and still sorts exactly") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> uni(1e-3, 50.0);
  for (const std::size_t n :
       {std::size_t{1}, std::size_t{2}, std::size_t{1000}, std::size_t{20000}}) {
    std::vector<double> r(n);
    for (auto& x : r) x = uni(rng);
    if (n > 0) r.front() = 0.0;  // the centre itself must order first
    // Radii that agree in their upper 32 bits (the radix sort's keys), and exact ties: only
    // the insertion sort after the radix sort tells the first apart, and neither may swap ties.
    for (std::size_t k = 1; k + 2 < n; k += 50) {
      r[k + 1] = std::nextafter(r[k], 100.0);
      r[k + 2] = r[k];
    }
    std::shuffle(r.begin(), r.end(), rng);  // far beyond the insertion budget
    DarkShells d = tagged(r);
    check_stable_sort(d);
    // The next steps take the radix sort at once (hysteresis), with the same result.
    std::shuffle(d.r.begin(), d.r.end(), rng);
    check_stable_sort(d);
    std::normal_distribution<double> kick(0.0, 1e-6);
    for (auto& x : d.r) x = std::abs(x + kick(rng));
    check_stable_sort(d);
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
