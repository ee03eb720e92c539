#include <cmath>

#include <doctest/doctest.h>

#include "onion/analysis/virial.hpp"
#include "onion/core/constants.hpp"

using namespace onion;

namespace {
// A sphere of uniform density rho0 out to R in n gas zones: interior mass (4 pi/3) rho0 r^3.
State uniform_sphere(double rho0, double radius, std::size_t n) {
  State s;
  s.gas.resize(n);
  for (std::size_t e = 0; e <= n; ++e) {
    s.gas.r[e] = radius * static_cast<double>(e + 1) / static_cast<double>(n + 1);
    s.gas.m[e] = 4.0 / 3.0 * pi * rho0 * std::pow(s.gas.r[e], 3);
  }
  return s;
}
}  // namespace

TEST_CASE("virial sphere of a uniform core in an r^-2 envelope: r_vir, M_vir and V_c exactly") {
  // rho = rho0 inside r0, rho0 (r0/r)^2 outside: M(r) = (4 pi/3) rho0 r0^3 (3 r/r0 - 2), and
  // rhobar(r) = rho0 (3 r/r0 - 2) (r0/r)^3; rhobar = rho0/8 at the root of 3x - 2 = x^3/8.
  const double rho0 = 2.0, r0 = 1.0;
  State s;
  const std::size_t n = 4000;
  s.gas.resize(n);
  for (std::size_t e = 0; e <= n; ++e) {
    const double r = 0.01 + 10.0 * static_cast<double>(e) / static_cast<double>(n);
    s.gas.r[e] = r;
    s.gas.m[e] = r <= r0 ? 4.0 / 3.0 * pi * rho0 * r * r * r
                         : 4.0 / 3.0 * pi * rho0 * r0 * r0 * r0 * (3.0 * r / r0 - 2.0);
  }
  double x = 4.0;  // Newton on x^3/8 - 3x + 2 = 0 near 4.3
  for (int i = 0; i < 50; ++i) x -= (x * x * x / 8.0 - 3.0 * x + 2.0) / (3.0 * x * x / 8.0 - 3.0);
  const auto v = analysis::virial_sphere(s, rho0 / 8.0);
  REQUIRE(v);
  CHECK(v->r == doctest::Approx(x * r0).epsilon(1e-6));
  CHECK(v->m == doctest::Approx(4.0 / 3.0 * pi * rho0 / 8.0 * std::pow(x * r0, 3)).epsilon(3e-6));
  CHECK(v->v_c == doctest::Approx(std::sqrt(v->m / v->r)).epsilon(1e-15));
}

TEST_CASE("virial sphere: none where nothing or everything is dense enough") {
  const State s = uniform_sphere(1.0, 1.0, 10);
  CHECK(!analysis::virial_sphere(s, 2.0));  // nothing reaches it
  CHECK(!analysis::virial_sphere(s, 0.5));  // the whole sphere is inside its virial radius
}
