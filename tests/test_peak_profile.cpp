#include <cmath>
#include <stdexcept>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"
#include "onion/core/cosmology.hpp"
#include "onion/core/units.hpp"
#include "onion/problems/peak_profile.hpp"

using namespace onion;
using namespace onion::problems;

// Reference values below were computed independently with mpmath (30 digits) from eqs
// (36)-(38) and mpmath.hyp1f1, with beta = sqrt((n+3)/(n+5)) and nabla^2 in units of R_*.

TEST_CASE("kummer_m against mpmath hyp1f1") {
  struct Case {
    double a, b, z, ref;
  };
  const Case cases[] = {
      {0.5, 1.5, -3.0, 0.50434356023143881},      {1.5, 2.5, -80.0, 0.0018578096707528177},
      {1.0, 1.5, -10.0, 0.053037580992901645},    {2.0, 1.5, -70.0, -5.3332639039883304e-5},
      {1.25, 2.5, -100.0, 0.0046232151985671168}, {0.75, 1.5, -0.3, 0.86458600659542527},
      {2.5, 1.5, -45.0, -8.3013038835932416e-19}, {0.5, 2.5, 5.0, 6.0720864614519677},
  };
  for (const auto& c : cases) {
    CAPTURE(c.a);
    CAPTURE(c.b);
    CAPTURE(c.z);
    CHECK(kummer_m(c.a, c.b, c.z) == doctest::Approx(c.ref).epsilon(1e-12));
  }
  CHECK(kummer_m(1.5, 1.5, -7.0) == doctest::Approx(std::exp(-7.0)).epsilon(1e-15));
  // Continuity across the switch to the asymptotic series at |z| = 60.
  CHECK(kummer_m(1.25, 2.5, -60.0 * (1.0 - 1e-12)) ==
        doctest::Approx(kummer_m(1.25, 2.5, -60.0 * (1.0 + 1e-12))).epsilon(1e-12));
}

TEST_CASE("n = -2: the erf closed forms agree with the numerical 1F1 series") {
  const PeakProfile p(-2.0, 2.0);
  for (double s = 0.0; s <= 30.0; s += 0.37) {
    CAPTURE(s);
    const double x = -s * s / 4.0;
    CHECK(p.psi(s) == doctest::Approx(kummer_m(0.5, 1.5, x)).epsilon(1e-13));
    CHECK(p.laplacian_psi(s) == doctest::Approx(-0.5 * kummer_m(1.5, 1.5, x)).epsilon(1e-13));
    CHECK(p.mean_psi(s) == doctest::Approx(kummer_m(0.5, 2.5, x)).epsilon(1e-12));
    CHECK(p.mean_laplacian_psi(s) == doctest::Approx(-0.5 * kummer_m(1.5, 2.5, x)).epsilon(1e-12));
  }
}

TEST_CASE("beta and <x>: the erratum, and F(0) = nu sigma") {
  const PeakProfile p(-2.0, 2.0);
  // beta = sqrt((n+3)/(n+5)) = 1/sqrt(3) for n = -2, not the printed 1/3 (design.md).
  CHECK(p.beta() == doctest::Approx(1.0 / std::sqrt(3.0)).epsilon(1e-15));
  CHECK(p.rstar_sq() == doctest::Approx(2.0).epsilon(1e-15));
  CHECK(p.mean_curvature() == doctest::Approx(2.4966610980062816).epsilon(1e-13));
  CHECK(p.f_over_sigma(0.0) == doctest::Approx(2.0).epsilon(1e-14));
  CHECK(p.delta(0.0) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(p.mean_delta(0.0) == doctest::Approx(1.0).epsilon(1e-15));
}

TEST_CASE("deltabar(2 R_f)/delta_p = 0.6805 (section 4.1)") {
  const PeakProfile p;
  // To the paper's 4 digits, and to onion's 30-digit reference 0.680522891...
  CHECK(std::round(p.filter_ratio() * 1e4) / 1e4 == doctest::Approx(0.6805).epsilon(1e-12));
  CHECK(p.filter_ratio() == doctest::Approx(0.68052289100284691).epsilon(1e-13));
  // The printed beta = 1/3 would give 0.673872, not 0.6805 (header of peak_profile.hpp).
}

TEST_CASE("Fig 6 values: F/sigma and Fbar/sigma of a 2 sigma peak, n = -2") {
  const PeakProfile p;
  struct Row {
    double s, f, fbar;
  };
  const Row rows[] = {
      {0.5, 1.9124552755862792, 1.9470415922205964},
      {1.0, 1.6780487590159117, 1.8005325395534851},
      {2.0, 1.0532493798877746, 1.3610457820056938},
      {3.0, 0.60071779725491994, 0.94794336700809877},
      {4.0, 0.39080219366838389, 0.67209706043705558},
      {6.0, 0.24763988585278725, 0.40782277364029679},
      {10.0, 0.14850115794544167, 0.23065607889052925},
  };
  for (const auto& r : rows) {
    CAPTURE(r.s);
    CHECK(p.f_over_sigma(r.s) == doctest::Approx(r.f).epsilon(1e-13));
    CHECK(p.mean_f_over_sigma(r.s) == doctest::Approx(r.fbar).epsilon(1e-13));
  }
  // The profile falls monotonically and stays positive (Fig 6), and the mean lies above it.
  double prev = p.delta(0.0);
  for (double s = 0.1; s <= 20.0; s += 0.1) {
    CHECK(p.delta(s) < prev);
    CHECK(p.delta(s) > 0.0);
    CHECK(p.mean_delta(s) > p.delta(s));
    prev = p.delta(s);
  }
}

namespace {
// Eq (28) by quadrature: (3/s^3) int_0^s delta(s') s'^2 ds', composite Gauss-Legendre
// (5 points, 200 panels): independent of the exact term-by-term means.
double mean_by_quadrature(const PeakProfile& p, double s) {
  const double xg[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                        0.9061798459386640};
  const double wg[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                        0.2369268850561891, 0.2369268850561891};
  const int panels = 200;
  const double h = s / panels;
  double sum = 0.0;
  for (int i = 0; i < panels; ++i) {
    const double mid = (i + 0.5) * h;
    for (int k = 0; k < 5; ++k) {
      const double r = mid + 0.5 * h * xg[k];
      sum += 0.5 * h * wg[k] * p.delta(r) * r * r;
    }
  }
  return 3.0 * sum / (s * s * s);
}
}  // namespace

TEST_CASE("the exact interior mean equals eq (28) by quadrature, several n") {
  for (double n : {-2.0, -1.0, 0.0, 1.0}) {
    const PeakProfile p(n, 2.0);
    for (double s : {0.3, 1.0, 2.0, 4.0, 8.0}) {
      CAPTURE(n);
      CAPTURE(s);
      CHECK(p.mean_delta(s) == doctest::Approx(mean_by_quadrature(p, s)).epsilon(1e-12));
    }
  }
}

TEST_CASE("other n through the general series, against mpmath") {
  struct Case {
    double n, d1, d2, d5, mean2;
  };
  const Case cases[] = {
      {-1.0, 0.74977399231764622, 0.3153636386088978, 0.015028976211149798, 0.52449326573287669},
      {0.0, 0.67343098366819596, 0.16878676554301824, -0.0045991863544123316, 0.40562362415327336},
      {1.0, 0.60450434710549611, 0.062854857726472131, 0.00031385298090605713, 0.31003540900557816},
  };
  for (const auto& c : cases) {
    CAPTURE(c.n);
    const PeakProfile p(c.n, 2.0);
    CHECK(p.delta(0.0) == doctest::Approx(1.0).epsilon(1e-14));
    CHECK(p.delta(1.0) == doctest::Approx(c.d1).epsilon(1e-12));
    CHECK(p.delta(2.0) == doctest::Approx(c.d2).epsilon(1e-12));
    CHECK(p.delta(5.0) == doctest::Approx(c.d5).epsilon(1e-10));
    CHECK(p.filter_ratio() == doctest::Approx(c.mean2).epsilon(1e-12));
  }
  CHECK_THROWS_AS(PeakProfile(-3.0, 2.0), std::invalid_argument);
  CHECK_THROWS_AS(PeakProfile(-2.0, 0.0), std::invalid_argument);
}

TEST_CASE("eqs (39)-(41): z_i = 36 for z_c = 2 and 24 for z_c = 1") {
  const Units units = Units::from_cgs(cgs::kpc, 1e10 * cgs::M_sun);
  const EinsteinDeSitter eds(hubble_to_code(50.0, units));
  const PeakProfile p;
  const double m_f = 1e12 * cgs::M_sun / units.mass_g;
  // The paper says "z_i ~ 36" and "~ 24": onion gets 36.2508 and 23.8338 (1.69 and onion's
  // ratio 0.680523), so the tolerance is the paper's rounding to an integer, |dz| < 0.5.
  const PeakCollapse c2 = peak_collapse(p, eds, m_f, 2.0);
  const PeakCollapse c1 = peak_collapse(p, eds, m_f, 1.0);
  CHECK(std::abs(c2.z_i - 36.0) < 0.5);
  CHECK(std::abs(c1.z_i - 24.0) < 0.5);
  CHECK(c2.z_i == doctest::Approx(36.25076751).epsilon(1e-9));
  CHECK(c1.z_i == doctest::Approx(23.83384501).epsilon(1e-9));

  for (const PeakCollapse& c : {c1, c2}) {
    // Eq (41) round trip.
    CHECK(c.delta_p ==
          doctest::Approx(1.69 * (1.0 + c.z_c) / (1.0 + c.z_i) / c.filter_ratio).epsilon(1e-14));
    CHECK(c.t_i == doctest::Approx(eds.age() * std::pow(1.0 + c.z_i, -1.5)).epsilon(1e-14));
    CHECK(c.t_c == doctest::Approx(eds.age() * std::pow(1.0 + c.z_c, -1.5)).epsilon(1e-14));
    // Eq (40) round trip: M_f = 2/(9 t_i^2) (2 R_f)^3 (1 + 0.6805 delta_p).
    const double two_rf = 2.0 * c.filter_radius;
    CHECK(2.0 / (9.0 * c.t_i * c.t_i) * two_rf * two_rf * two_rf *
              (1.0 + c.filter_ratio * c.delta_p) ==
          doctest::Approx(m_f).epsilon(1e-13));
  }
  // Scaling of §4.2: R_f ~ M_f^(1/3) (1+z_i)^-1 at fixed delta_p.
  const PeakCollapse c8 = peak_collapse(p, eds, 8.0 * m_f, 2.0);
  CHECK(c8.filter_radius == doctest::Approx(2.0 * c2.filter_radius).epsilon(1e-13));
  CHECK(c1.filter_radius * (1.0 + c1.z_i) ==
        doctest::Approx(c2.filter_radius * (1.0 + c2.z_i)).epsilon(1e-13));
  // Physical units (code length = 1 kpc): 1e12 Msun collapsing at z_c = 2 has R_f = 19.42
  // proper kpc at z_i (and t_i = 57.3 Myr), i.e. 2 R_f = 1.45 comoving Mpc, the usual
  // Lagrangian size of a galaxy halo for h = 0.5.
  CHECK(c2.filter_radius == doctest::Approx(19.42).epsilon(1e-3));
  CHECK(c2.t_i * units.time_s() / (1e6 * cgs::yr) == doctest::Approx(57.34).epsilon(1e-3));

  CHECK_THROWS_AS((void)peak_collapse(p, eds, m_f, 2.0, 3.0), std::invalid_argument);
  CHECK_THROWS_AS((void)peak_collapse(p, eds, -1.0, 2.0), std::invalid_argument);
}
