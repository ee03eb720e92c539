// The cosmological initial profiles: the Gaussian of eq (23), the peak of eqs (36)-(41) as a run
// sets it up (units, wall, masses, velocities), and the errors of inconsistent keys.
#include <cmath>
#include <numeric>

#include <doctest/doctest.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/problems/peak.hpp"
#include "onion/problems/problem.hpp"
#include "onion/problems/radial_profile.hpp"
#include "onion/setup/config.hpp"

using namespace onion;
using namespace onion::problems;

namespace {

// (3/r^3) int_0^r delta(s) s^2 ds by composite Simpson on 20000 intervals.
double mean_by_quadrature(const RadialProfile& p, double r) {
  const int n = 20000;
  const double h = r / n;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double s = k * h;
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w * p.overdensity(s) * s * s;
  }
  return 3.0 / (r * r * r) * sum * h / 3.0;
}

Options peak_options(double filter_mass, double z_c) {
  Options o;
  o.initial.profile = "peak";
  o.initial.n_shells = 1000;
  o.units.system = UnitSystem::cosmic;
  o.problem<problems::PeakOptions>().filter_mass = filter_mass;
  o.problem<problems::PeakOptions>().z_c = z_c;
  o.problem<problems::PeakOptions>().mass = 8.0;
  validate_options(o);
  return o;
}

double sum(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0);
}

}  // namespace

TEST_CASE("eq (23): the Gaussian's interior mean is its quadrature, on both sides of x = 1") {
  const GaussianPerturbation g(0.2, 1.3, Background::einstein_de_sitter(1.0));
  CHECK(g.mean_overdensity(0.0) == 0.2);
  for (double r : {1e-6, 0.01, 0.5, 1.2999, 1.3001, 2.0, 4.0, 10.0}) {
    CAPTURE(r);
    CHECK(g.mean_overdensity(r) == doctest::Approx(mean_by_quadrature(g, r)).epsilon(1e-12));
  }
  // Far out the mass excess is that of the whole Gaussian, delta_0 pi^(3/2) R^3.
  const double r = 20.0;
  CHECK(g.mean_overdensity(r) * 4.0 * pi / 3.0 * r * r * r ==
        doctest::Approx(0.2 * std::pow(pi, 1.5) * std::pow(1.3, 3)).epsilon(1e-14));
}

TEST_CASE("radius_enclosing inverts enclosed_mass for every profile") {
  const Background bg = Background::einstein_de_sitter(0.7);
  const Tophat hat(0.3, 1.0, bg);
  const GaussianPerturbation g(0.5, 1.0, bg);
  const PeakPerturbation peak(PeakProfile(-2.0, 2.0), 0.2, 0.8, bg);
  for (const RadialProfile* p :
       {static_cast<const RadialProfile*>(&hat), static_cast<const RadialProfile*>(&g),
        static_cast<const RadialProfile*>(&peak)}) {
    for (double r : {1e-4, 0.3, 1.0, 2.5, 40.0}) {
      CAPTURE(r);
      CHECK(p->radius_enclosing(p->enclosed_mass(r)) == doctest::Approx(r).epsilon(1e-14));
    }
    CHECK(p->radius_enclosing(0.0) == 0.0);
  }
  // The generic inverse agrees with the top hat's closed form.
  CHECK(hat.RadialProfile::radius_enclosing(hat.enclosed_mass(1.7)) ==
        doctest::Approx(1.7).epsilon(1e-14));
}

TEST_CASE("a peak run in cosmic units: t/t0, M_f, the wall of §4.2 and the growing mode") {
  const Options o = peak_options(1e12, 2.0);
  const Units units = run_units(o);
  const auto cosmology = run_cosmology(o);
  // Code mass M_f and code time t0.
  CHECK(units.mass_g == doctest::Approx(1e12 * cgs::M_sun).epsilon(1e-14));
  CHECK(cosmology->age() == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(units.time_s() / cgs::yr ==
        doctest::Approx(2.0 / 3.0 / (50.0 * cgs::km / cgs::Mpc) / cgs::yr).epsilon(1e-14));
  const PeakCollapse pc = peak_parameters(o);
  CHECK(pc.filter_mass == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(pc.z_i == doctest::Approx(36.25076751).epsilon(1e-9));

  const State s = initial_state(o);
  CHECK(s.t == doctest::Approx(pc.t_i).epsilon(1e-15));
  CHECK(cosmology->redshift_of_time(s.t) == doctest::Approx(pc.z_i).epsilon(1e-12));
  // Total mass 8 M_f in equal gas zones plus the core inside the wall.
  CHECK(sum(s.gas.dm) + s.core_mass == doctest::Approx(8.0).epsilon(1e-13));
  // The mass inside 2 R_f is M_f (eq 39).
  const PeakPerturbation peak(
      PeakProfile(), 0.2, pc.filter_radius,
      Background{pc.t_i, cosmology->background_density(pc.t_i), cosmology->hubble(pc.t_i)});
  CHECK(peak.enclosed_mass(2.0 * pc.filter_radius) == doctest::Approx(1.0).epsilon(1e-13));
  // §4.2: "r_c = 0.4 R_f" at N_g = 1000 (0.99 of the innermost shell's radius), to the paper's
  // one digit.
  const double wall = wall_radius(o);
  CHECK(s.gas.r.front() == wall);
  CHECK(std::abs(wall / pc.filter_radius - 0.4) < 0.05);
  CHECK(dark_centre(o).r_c == wall);
  // Growing-mode velocities at an edge.
  const std::size_t i = 300;
  CHECK(s.gas.v[i] == doctest::Approx(cosmology->hubble(pc.t_i) * s.gas.r[i] *
                                      (1.0 - peak.mean_overdensity(s.gas.r[i]) / 3.0))
                          .epsilon(1e-13));
}

TEST_CASE("no preferred scale: peak runs of any M_f and z_c are one run in scaled units") {
  // §4.2: r ~ M_f^(1/3) (1+z_c)^-1 and t ~ (1+z_c)^-3/2. In cosmic units (mass M_f, time t0)
  // the scaled initial states r/R_f and t/t_c coincide.
  const Options a = peak_options(1e9, 2.0), b = peak_options(1e15, 1.0);
  const PeakCollapse pa = peak_parameters(a), pb = peak_parameters(b);
  const State sa = initial_state(a), sb = initial_state(b);
  for (std::size_t i : {std::size_t{0}, std::size_t{1}, std::size_t{500}, std::size_t{1000}}) {
    CAPTURE(i);
    CHECK(sa.gas.r[i] / pa.filter_radius ==
          doctest::Approx(sb.gas.r[i] / pb.filter_radius).epsilon(1e-12));
    CHECK(sa.gas.v[i] * pa.t_c / pa.filter_radius ==
          doctest::Approx(sb.gas.v[i] * pb.t_c / pb.filter_radius).epsilon(1e-12));
  }
  CHECK(sa.t / pa.t_c == doctest::Approx(sb.t / pb.t_c).epsilon(1e-12));
}

TEST_CASE("inconsistent peak keys are refused with one line") {
  auto message = [](auto&& change) {
    Options o = peak_options(1e12, 2.0);
    change(o);
    try {
      validate_options(o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(message([](Options& o) { o.boundary.r_min = 0.1; }).find("[peak] wall") !=
        std::string::npos);
  CHECK(message([](Options& o) {
          o.initial.profile = "tophat";
        }).find("[units] system = \"cosmic\" needs [initial] profile = \"peak\"") !=
        std::string::npos);
}
