// The cooling table against the direct evaluation: relative error below 1e-3 everywhere in
// its range (measured on random points, and densely about the 1e4 K edge), a continuous
// derivative d/du, and sane continuations outside the range.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "../src/cooling/fast_math.hpp"
#include "onion/cooling/cooling_table.hpp"
#include "onion/cooling/primordial_gas.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"

using namespace onion;
using namespace onion::cooling;

namespace {

double rho_of(double n_H) {
  return n_H * cgs::m_p / 0.76;
}

struct Errors {
  double cooling = 0.0, heating = 0.0, T = 0.0, net = 0.0, d_net = 0.0, tail = 0.0;
  double cooling_at_T = 0.0, cooling_at_nH = 0.0;
  void keep(const Errors& e) {
    if (e.cooling > cooling) {
      cooling = e.cooling;
      cooling_at_T = e.cooling_at_T;
      cooling_at_nH = e.cooling_at_nH;
    }
    heating = std::max(heating, e.heating);
    T = std::max(T, e.T);
    net = std::max(net, e.net);
    d_net = std::max(d_net, e.d_net);
    tail = std::max(tail, e.tail);
  }
};

// The relative errors at one (n_H, T): of Lambda, of Gamma, of T, of the net rate relative to
// Lambda + Gamma (it crosses zero where they balance), and of d(net)/du relative to
// (Lambda + Gamma) / u, against the direct model at the same redshift.
Errors compare(const CoolingTable& table, const PrimordialGas& gas, double n_H, double T,
               bool derivative) {
  const double rho = rho_of(n_H);
  const double u = gas.specific_energy(rho, T);
  const ThermalState d = gas.at_energy(rho, u);
  const ThermalSummary t = table.evaluate(rho, u);
  Errors e;
  const double c = d.rates.cooling(), h = d.rates.heating();
  e.T = std::abs(t.T / d.T - 1.0);
  e.heating = h > 0.0 ? std::abs(t.heating / h - 1.0) : std::abs(t.heating);
  // Where Lambda / n_H^2 < 1e-60 erg cm^3 s^-1 (neutral gas below ~2000 K without a
  // background) the cooling time exceeds 1e25 Hubble times at every density of the table: the
  // relative error there is reported apart (tail) down to 1e-200, and not at all below, where
  // the direct rate underflows to 0 and the table returns its 1e-300 floor.
  const double per_n2 = (c + h) / (n_H * n_H);
  if (per_n2 < 1e-60) {
    if (per_n2 > 1e-200) e.tail = std::abs(t.cooling / c - 1.0);
    return e;
  }
  e.cooling = std::abs(t.cooling / c - 1.0);
  e.cooling_at_T = T;
  e.cooling_at_nH = n_H;
  e.net = std::abs(t.net.rate - d.net()) / (c + h);
  if (derivative)
    e.d_net = std::abs(t.net.d_rate_du - gas.net_rate(rho, u).d_rate_du) / ((c + h) / u);
  return e;
}

Errors sample(const CoolingTable& table, const PrimordialGas& gas, double lnh_lo, double lnh_hi,
              int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> log_t(1.0, 9.0), log_n(lnh_lo, lnh_hi);
  std::uniform_real_distribution<double> edge(3.8, 4.4);  // the ionization edge, densely
  Errors worst;
  for (int i = 0; i < n; ++i) {
    const double lt = i % 3 == 0 ? edge(rng) : log_t(rng);
    worst.keep(compare(table, gas, std::pow(10.0, log_n(rng)), std::pow(10.0, lt), i % 8 == 0));
  }
  return worst;
}

void report(const std::string& what, const Errors& e) {
  MESSAGE(what, ": max relative error of Lambda ", e.cooling, " (at T = ", e.cooling_at_T,
          " K, n_H = ", e.cooling_at_nH, "), Gamma ", e.heating, ", T ", e.T,
          ", net / (Lambda + Gamma) ", e.net, "; d net/du / ((Lambda + Gamma) / u) ", e.d_net,
          "; Lambda where 1e-200 < Lambda / n_H^2 < 1e-60: ", e.tail);
}

PrimordialGas gas_with(UVBackground uvb, bool compton = false, bool he = false) {
  CoolingPhysics p;
  p.compton = compton;
  p.he_excitation = he;
  return PrimordialGas(p, std::move(uvb));
}

// A TREECOOL-like history: a power law whose amplitude and slope change with redshift, so
// that the ratios of the six rates change too.
UVBackground synthetic_treecool() {
  std::vector<TreecoolRow> rows;
  for (int i = 0; i <= 20; ++i) {
    const double l = 0.05 * i, z = std::pow(10.0, l) - 1.0;
    const double j21 = std::exp(-std::pow((z - 2.5) / 2.0, 2));
    const double alpha = 1.0 + 0.5 * std::sin(z);
    rows.push_back({l, power_law_photo_rates(j21, alpha, CrossSections::osterbrock)});
  }
  return UVBackground::table(rows);
}

// The two backgrounds whose lookups differ: kind 0, one slice (a power law, at z = 0); kind 1,
// two slices blended in z (the table background at z = 2.345, between slices).
CoolingTable table_with_background(int kind) {
  CoolingTable table(
      gas_with(kind == 0 ? UVBackground::power_law(1.0, 1.0, 6.0, CrossSections::osterbrock)
                         : synthetic_treecool()),
      TableGrid{});
  table.set_redshift(kind == 0 ? 0.0 : 2.345);
  return table;
}

}  // namespace

TEST_CASE("no UV background: one row, error below 1e-3 from 10 to 1e9 K") {
  const PrimordialGas gas = gas_with(UVBackground{});
  const CoolingTable table(gas, TableGrid{});
  const Errors e = sample(table, gas, -6.0, 4.0, 20000, 1);
  report("no UVB", e);
  CHECK(e.cooling < 1e-3);
  CHECK(e.T < 1e-3);
  CHECK(e.net < 1e-3);
  CHECK(e.d_net < 1e-2);
}

TEST_CASE("power-law UV background: 2D table, error below 1e-3 over 1e-9..1e4 cm^-3") {
  const PrimordialGas gas =
      gas_with(UVBackground::power_law(1.0, 1.0, 6.0, CrossSections::osterbrock));
  const CoolingTable table(gas, TableGrid{});
  const Errors e = sample(table, gas, -9.0, 4.0, 40000, 2);
  report("power law J21 = 1", e);
  CHECK(e.cooling < 1e-3);
  CHECK(e.heating < 1e-3);
  CHECK(e.T < 1e-3);
  CHECK(e.net < 1e-3);
  CHECK(e.d_net < 1e-2);
  MESSAGE("slices ", table.slices_built(), ", nodes ", table.nodes_built(), ", ",
          table.build_seconds(), " s");
}

TEST_CASE("Compton cooling and He excitation in the table") {
  PrimordialGas gas =
      gas_with(UVBackground::power_law(1.0, 1.0, 6.0, CrossSections::osterbrock), true, true);
  CoolingTable table(gas, TableGrid{});
  for (const double z : {0.0, 3.0}) {
    gas.set_redshift(z);
    table.set_redshift(z);
    const Errors e = sample(table, gas, -9.0, 4.0, 6000, 3);
    report(z == 0.0 ? "Compton and He excitation, z = 0" : "Compton and He excitation, z = 3", e);
    CHECK(e.cooling < 1e-3);
    CHECK(e.net < 1e-3);
  }
  // Above z_reion the table switches to its no-background row.
  gas.set_redshift(8.0);
  table.set_redshift(8.0);
  const Errors e = sample(table, gas, -6.0, 4.0, 3000, 4);
  CHECK(e.cooling < 1e-3);
  CHECK(e.heating == 0.0);
}

TEST_CASE("table UV background: slices in redshift, blended, error below 1e-3") {
  PrimordialGas gas = gas_with(synthetic_treecool());
  CoolingTable table(gas, TableGrid{});
  Errors worst;
  for (const double z : {0.0, 0.7, 2.345, 5.0, 9.0}) {
    gas.set_redshift(z);
    table.set_redshift(z);
    worst.keep(sample(table, gas, -9.0, 4.0, 3000, 5));
  }
  report("TREECOOL-like table, z = 0 ... 9", worst);
  CHECK(worst.cooling < 1e-3);
  CHECK(worst.heating < 1e-3);
  CHECK(worst.net < 1e-3);
  MESSAGE("slices built ", table.slices_built(), " in ", table.build_seconds(), " s");
  // Beyond the last row (z = 9) the background is off.
  gas.set_redshift(9.5);
  table.set_redshift(9.5);
  CHECK(table.evaluate(rho_of(1.0), 1e12).heating == 0.0);
}

TEST_CASE("the derivative d/du is continuous across nodes") {
  // One slice (a power law) and two blended in z (the table background between slices).
  for (const int kind : {0, 1}) {
    CoolingTable table = table_with_background(kind);
    const double rho = rho_of(0.3);
    double worst = 0.0;
    for (std::size_t i = 1; i + 1 < table.nx(); i += 7) {
      const double x = table.x0() + static_cast<double>(i) * table.dx();
      const double eps = 1e-9;
      const NetRate left = table.net_rate(rho, std::exp(x - eps));
      const NetRate right = table.net_rate(rho, std::exp(x + eps));
      const double scale = std::max(std::abs(left.d_rate_du), 1e-300);
      worst = std::max(worst, std::abs(right.d_rate_du - left.d_rate_du) / scale);
    }
    MESSAGE(std::string(kind == 0 ? "one slice" : "two slices"),
            ": largest jump of d net/du across a node, relative: ", worst);
    CHECK(worst < 1e-6);
  }
}

TEST_CASE(
    "with a background: continuous where log2_poly's reduction switches, and d/du the "
    "derivative of the rate") {
  // The lookups take log2 u and log2 n_H from log2_poly, whose argument is reduced to
  // [sqrt(1/2), sqrt(2)) by its exponent: at u = 2^k sqrt(2) the rate and d/du must not jump.
  // And d/du (from the cubic's slope, times 1 / u) against a central difference of the rate.
  for (const int kind : {0, 1}) {
    CoolingTable table = table_with_background(kind);
    double jump = 0.0, jump_d = 0.0;
    for (const double n_H : {1e-6, 0.3, 1e3})
      for (int k = 30; k <= 60; ++k) {
        const double at = std::ldexp(std::sqrt(2.0), k);
        const NetRate below = table.net_rate(rho_of(n_H), std::nextafter(at, 0.0));
        const NetRate above = table.net_rate(rho_of(n_H), at);
        const double scale = std::abs(below.rate) + 1e-300;
        jump = std::max(jump, std::abs(above.rate - below.rate) / scale);
        jump_d = std::max(jump_d, std::abs(above.d_rate_du - below.d_rate_du) /
                                      (std::abs(below.d_rate_du) + scale / at));
      }
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> log_t(1.5, 8.5), log_n(-8.0, 3.0);
    double worst = 0.0;
    for (int i = 0; i < 3000; ++i) {
      const double rho = rho_of(std::pow(10.0, log_n(rng)));
      const double u = table.gas().specific_energy(rho, std::pow(10.0, log_t(rng)));
      const double h = 1e-5;
      const NetRate mid = table.net_rate(rho, u);
      const double fd =
          (table.net_rate(rho, u * (1 + h)).rate - table.net_rate(rho, u * (1 - h)).rate) /
          (2 * h * u);
      const ThermalSummary s = table.evaluate(rho, u);
      worst = std::max(worst, std::abs(mid.d_rate_du - fd) / ((s.heating + s.cooling) / u));
    }
    MESSAGE(std::string(kind == 0 ? "one slice" : "two slices"),
            ": at u = 2^k sqrt(2), jumps of the rate ", jump, ", of d/du ", jump_d,
            "; d/du against a central difference, relative to "
            "(Lambda + Gamma) / u: ",
            worst);
    CHECK(jump < 1e-12);
    CHECK(jump_d < 1e-12);
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("outside the table: continued from its edges, finite") {
  const PrimordialGas gas = gas_with(UVBackground{});
  const CoolingTable table(gas, TableGrid{});
  const double rho = rho_of(1.0);
  // Hotter than 1e9 K: bremsstrahlung, Lambda ~ T^0.5 (the Gaunt factor tends to 1.1).
  const double u9 = gas.specific_energy(rho, 1e9), u10 = gas.specific_energy(rho, 1e10);
  const double ratio = table.evaluate(rho, u10).cooling / table.evaluate(rho, u9).cooling;
  const double direct =
      gas.at_energy(rho, u10).rates.cooling() / gas.at_energy(rho, u9).rates.cooling();
  CHECK(ratio == doctest::Approx(direct).epsilon(0.02));
  CHECK(table.temperature(rho, u10) == doctest::Approx(1e10).epsilon(1e-3));
  // Colder than 10 K: no cooling to speak of, finite.
  const ThermalSummary cold = table.evaluate(rho, gas.specific_energy(rho, 2.0));
  CHECK(std::isfinite(cold.net.rate));
  CHECK(cold.cooling < 1e-280);
  CHECK(cold.T == doctest::Approx(2.0).epsilon(1e-6));
  // Densities outside [nh_min, nh_max] with a background: finite, positive rates.
  const PrimordialGas uv =
      gas_with(UVBackground::power_law(1.0, 1.0, 6.0, CrossSections::osterbrock));
  const CoolingTable uv_table(uv, TableGrid{});
  for (const double n_H : {1e-11, 1e6}) {
    const ThermalSummary s = uv_table.evaluate(rho_of(n_H), 1e13);
    CHECK(std::isfinite(s.net.rate));
    CHECK(s.cooling > 0.0);
    CHECK(s.heating > 0.0);
    const ThermalState d = uv.at_energy(rho_of(n_H), 1e13);
    MESSAGE("n_H = ", n_H, " (outside): Lambda off by ", s.cooling / d.rates.cooling() - 1.0,
            ", Gamma by ", s.heating / d.rates.heating() - 1.0);
  }
}

TEST_CASE("the cell-coefficient lookups give the interpolation of the general path") {
  // net_rate with a background reads per-cell cubic coefficients (one slice, or a pair of
  // slices interleaved), at log2_poly(u) and log2_poly(n_H), through exp2_poly; evaluate()
  // takes Lambda and Gamma from the Hermite form of the general path, with fast_log and
  // fast_exp. Both are the same interpolant: they differ by the polynomials' errors (1.6e-10
  // in log2 u and log2 n_H, times the slopes d ln rate / d ln u and d ln n_H, ~10 at most,
  // and 4e-11 in the exponential) and rounding.
  for (const int kind : {0, 1}) {
    CoolingTable table = table_with_background(kind);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> log_t(1.0, 9.5), log_n(-10.0, 5.0);
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
      const double rho = rho_of(std::pow(10.0, log_n(rng)));
      const double u = table.gas().specific_energy(rho, std::pow(10.0, log_t(rng)));
      const ThermalSummary s = table.evaluate(rho, u);
      worst =
          std::max(worst, std::abs(s.net.rate - (s.heating - s.cooling)) / (s.heating + s.cooling));
    }
    MESSAGE(std::string(kind == 0 ? "one slice" : "two slices"),
            ": largest |net - (Gamma - Lambda)| / "
            "(Lambda + Gamma) ",
            worst);
    CHECK(worst < 1e-7);
  }
}

TEST_CASE("the batch interface gives the same rates") {
  for (const int uv : {0, 1, 2}) {
    PrimordialGas gas =
        gas_with(uv == 1   ? UVBackground::power_law(1.0, 1.0, 6.0, CrossSections::osterbrock)
                 : uv == 2 ? synthetic_treecool()
                           : UVBackground{});
    CoolingTable table(gas, TableGrid{});
    if (uv == 2) table.set_redshift(2.345);
    std::vector<double> rho, u;
    for (int i = 0; i < 100; ++i) {
      rho.push_back(rho_of(std::pow(10.0, -6.0 + 0.08 * i)));
      u.push_back(std::pow(10.0, 10.0 + 0.07 * i));
    }
    // Beyond the table in u (below 10 K, above 1e9 K) and in n_H, and a subnormal u (whose
    // block the batch hands to single calls).
    for (const double n_H : {1e-12, 1e-3, 1e7})
      for (const double e : {1e7, 1e9, 1e13, 1e18, 1e20}) {
        rho.push_back(rho_of(n_H));
        u.push_back(e);
      }
    rho.push_back(rho_of(1.0));
    u.push_back(1e-310);
    std::vector<NetRate> out(rho.size());
    table.net_rates(rho, u, out);
    for (std::size_t i = 0; i < rho.size(); ++i) {
      const NetRate one = table.net_rate(rho[i], u[i]);
      CHECK(out[i].rate == one.rate);
      CHECK(out[i].d_rate_du == one.d_rate_du);
    }
    u.back() = std::nan("");
    CHECK_THROWS_AS(table.net_rates(rho, u, out), onion::NumericalError);
    rho.push_back(1.0);
    CHECK_THROWS_AS(table.net_rates(rho, u, out), std::invalid_argument);
  }
}

TEST_CASE("the inlined exp and log agree with std::exp and std::log to a few ulp") {
  double worst_exp = 0.0, worst_log = 0.0;
  for (double x = -708.0; x <= 709.0; x += 0.0137) {
    worst_exp =
        std::max(worst_exp, std::abs(onion::cooling::detail::fast_exp(x) / std::exp(x) - 1.0));
  }
  for (double lx = -300.0; lx <= 300.0; lx += 0.00731) {
    const double x = std::pow(10.0, lx);
    worst_log = std::max(worst_log, std::abs(onion::cooling::detail::fast_log(x) - std::log(x)) /
                                        std::max(1.0, std::abs(std::log(x))));
  }
  MESSAGE("largest relative difference: exp ", worst_exp, ", log ", worst_log);
  CHECK(worst_exp < 1e-15);
  CHECK(worst_log < 1e-15);
}

TEST_CASE(
    "log2_poly and exp2_poly: their minimax errors, continuous where the reduction "
    "switches") {
  using onion::cooling::detail::exp2_poly;
  using onion::cooling::detail::log2_poly;
  double worst_log = 0.0, worst_exp = 0.0, jump_log = 0.0, jump_exp = 0.0;
  for (double lx = -307.0; lx <= 308.0; lx += 0.000731) {
    const double x = std::pow(10.0, lx);
    worst_log = std::max(worst_log, std::abs(log2_poly(x) - std::log2(x)));
  }
  for (double y = -1021.0; y <= 1023.0; y += 0.000137)
    worst_exp = std::max(worst_exp, std::abs(exp2_poly(y) / std::exp2(y) - 1.0));
  for (int k = -1000; k <= 1000; k += 3) {
    const double at = std::ldexp(std::sqrt(2.0), k), below = std::nextafter(at, 0.0);
    jump_log = std::max(jump_log, std::abs((log2_poly(at) - log2_poly(below)) -
                                           (std::log2(at) - std::log2(below))) /
                                      std::max(1.0, std::abs(k + 0.5)));  // in ulp of log2
    const double half = k + 0.5;
    const double lo = std::nextafter(half, -2000.0), hi = std::nextafter(half, 2000.0);
    jump_exp = std::max(jump_exp, std::abs(exp2_poly(hi) / exp2_poly(lo) - std::exp2(hi - lo)));
  }
  MESSAGE("log2_poly: largest absolute error ", worst_log, ", jump at 2^k sqrt(2) (relative) ",
          jump_log, "; exp2_poly: largest relative error ", worst_exp, ", jump at n + 1/2 ",
          jump_exp);
  CHECK(worst_log < 1.7e-10);  // the fit's minimax error, 1.60e-10 (tools/fit_fast_math.py)
  CHECK(worst_exp < 4.1e-11);  // 4.02e-11
  CHECK(jump_log < 1e-15);
  CHECK(jump_exp < 1e-15);
  // Subnormals count as 2^-1022; beyond [-1021, 1023] the exponent is clamped, finite.
  CHECK(log2_poly(1e-310) == doctest::Approx(-1022.0).epsilon(1e-11));
  CHECK(exp2_poly(-5000.0) == doctest::Approx(std::exp2(-1021.0)).epsilon(1e-10));
  CHECK(std::isfinite(exp2_poly(5000.0)));
}
