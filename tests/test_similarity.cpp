#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include "onion/analysis/similarity.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"

using namespace onion;
using namespace onion::analysis;

namespace {

constexpr double alpha = 8.0 / 9.0;

const SimilaritySolution& solution_5_3() {
  static const SimilaritySolution s{SimilarityOptions{}};
  return s;
}

SimilaritySolution solve(double gamma) {
  SimilarityOptions o;
  o.gamma = gamma;
  return SimilaritySolution(o);
}

double rel(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

// Shock-frame fluxes of mass, momentum and energy (the similarity frame moves the shock at
// alpha lambda_s).
struct Fluxes {
  double mass, momentum, energy;
};
Fluxes fluxes(const SimilarityPoint& p, double gamma) {
  const double w = p.V - alpha * p.lambda;
  return {p.D * w, p.D * w * w + p.P, p.D * w * (0.5 * w * w + gamma / (gamma - 1.0) * p.P / p.D)};
}

// Centred differences in lambda of a solution's V, D, P, M.
struct Slopes {
  double V, D, P, M;
};
Slopes slopes(const SimilaritySolution& s, double lambda, double h) {
  const SimilarityPoint a = s.at(lambda * (1.0 - h)), b = s.at(lambda * (1.0 + h));
  const double dl = 2.0 * h * lambda;
  return {(b.V - a.V) / dl, (b.D - a.D) / dl, (b.P - a.P) / dl, (b.M - a.M) / dl};
}

}  // namespace

TEST_CASE("cold infall: the cycloid of each shell, in the variables of TW95 eqs (30)-(34)") {
  // The shell turning around now: lambda = 1, V = 0, M = 9 pi^2/16, and from the mass
  // integral D = M/4.
  const SimilarityPoint ta = cold_infall(pi);
  CHECK(ta.lambda == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(std::abs(ta.V) < 1e-15);
  CHECK(ta.M == doctest::Approx(9.0 * pi * pi / 16.0).epsilon(1e-15));
  CHECK(ta.D == doctest::Approx(9.0 * pi * pi / 64.0).epsilon(1e-15));
  CHECK(ta.P == 0.0);

  // Independently, in physical units: the shell r = 1 - cos theta, t = theta - sin theta
  // (A = B = 1, so m = A^3/B^2 = 1, r'_ta = 2, t_ta = pi) at time t, where the shell turning
  // around has r_ta = 2 (t/pi)^(8/9) and rho_H = 1/(6 pi t^2).
  for (double theta : {0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.0}) {
    CAPTURE(theta);
    const double r = 1.0 - std::cos(theta), t = theta - std::sin(theta);
    const double v = std::sin(theta) / (1.0 - std::cos(theta));
    const double r_ta = 2.0 * std::pow(t / pi, alpha);
    const double rho_h = 1.0 / (6.0 * pi * t * t);
    const SimilarityPoint p = cold_infall(theta);
    CHECK(p.lambda == doctest::Approx(r / r_ta).epsilon(1e-13));
    CHECK(p.V == doctest::Approx(v * t / r_ta).epsilon(1e-13));
    CHECK(p.M ==
          doctest::Approx(1.0 / (4.0 * pi / 3.0 * rho_h * r_ta * r_ta * r_ta)).epsilon(1e-13));
    CHECK(cold_infall_phase(p.lambda) == doctest::Approx(theta).epsilon(1e-13));

    // D against dM/dlambda = 3 lambda^2 D, and the pressureless momentum equation
    // (alpha - 1) V + (V - alpha lambda) V' = -(2/9) M / lambda^2, by differences in theta.
    const double h = 1e-5;
    const SimilarityPoint a = cold_infall(theta - h), b = cold_infall(theta + h);
    const double dl = b.lambda - a.lambda;
    CHECK((b.M - a.M) / dl / (3.0 * p.lambda * p.lambda) == doctest::Approx(p.D).epsilon(1e-8));
    const double dv = (b.V - a.V) / dl;
    const double gravity = 2.0 / 9.0 * p.M / (p.lambda * p.lambda);
    CHECK(std::abs((alpha - 1.0) * p.V + (p.V - alpha * p.lambda) * dv + gravity) < 1e-8 * gravity);
  }
}

TEST_CASE("shock: mass, momentum and energy fluxes continuous in the shock frame") {
  for (double gamma : {1.4, 5.0 / 3.0, 2.0, 3.0}) {
    CAPTURE(gamma);
    const SimilaritySolution s = gamma == 5.0 / 3.0 ? solution_5_3() : solve(gamma);
    const SimilarityPoint& pre = s.pre_shock();
    const SimilarityPoint& post = s.post_shock();
    CHECK(pre.lambda == s.shock_radius());
    CHECK(post.lambda == s.shock_radius());
    CHECK(pre.P == 0.0);
    CHECK(post.M == pre.M);
    // The pre-shock side is the cold infall.
    const SimilarityPoint cold = cold_infall(cold_infall_phase(s.shock_radius()));
    CHECK(pre.V == doctest::Approx(cold.V).epsilon(1e-14));
    CHECK(pre.D == doctest::Approx(cold.D).epsilon(1e-14));
    const Fluxes f1 = fluxes(pre, gamma), f2 = fluxes(post, gamma);
    CHECK(rel(f1.mass, f2.mass) < 1e-12);
    CHECK(rel(f1.momentum, f2.momentum) < 1e-12);
    CHECK(rel(f1.energy, f2.energy) < 1e-12);
    CHECK(post.D / pre.D == doctest::Approx((gamma + 1.0) / (gamma - 1.0)).epsilon(1e-14));
  }
}

TEST_CASE("lambda_s for gamma = 5/3 is Bertschinger's 0.339") {
  const SimilaritySolution& s = solution_5_3();
  MESSAGE(fmt::format("lambda_s = {:.17g} after {} bisections", s.shock_radius(),
                      s.shooting_iterations()));
  CHECK(std::abs(s.shock_radius() - 0.339) < 5e-4);
  // Regression of the digits Bertschinger does not give (converged: the integrator's
  // tolerance and the bracket move them by < 1e-13).
  CHECK(s.shock_radius() == doctest::Approx(0.33897638613790).epsilon(1e-12));
}

TEST_CASE("shooting converges: different first brackets give the same lambda_s") {
  const double reference = solution_5_3().shock_radius();
  // Enclosing brackets, narrow and wide, and ones on one side that must be widened.
  const std::vector<std::array<double, 2>> brackets{
      {0.3, 0.4}, {0.338, 0.34}, {0.01, 0.99}, {0.1, 0.2}, {0.5, 0.9}};
  for (const auto& b : brackets) {
    CAPTURE(b[0]);
    CAPTURE(b[1]);
    SimilarityOptions o;
    o.bracket = b;
    CHECK(SimilaritySolution(o).shock_radius() == doctest::Approx(reference).epsilon(1e-13));
  }
}

TEST_CASE("post-shock solution satisfies the similarity ODEs and their two integrals") {
  for (double gamma : {5.0 / 3.0, 1.4, 2.5}) {
    CAPTURE(gamma);
    const SimilaritySolution s = gamma == 5.0 / 3.0 ? solution_5_3() : solve(gamma);
    const double e = 2.0 * (gamma + alpha - 2.0);
    const double beta = 3.0 * (gamma + alpha - 2.0);
    const SimilarityPoint& post = s.post_shock();
    const double entropy_s = post.P * std::pow(post.D, -gamma) * std::pow(post.M, -beta);
    for (double lambda = 0.995 * s.shock_radius(); lambda > 1.1e-4; lambda *= 0.7) {
      CAPTURE(lambda);
      const SimilarityPoint p = s.at(lambda);
      const Slopes d = slopes(s, lambda, 1e-4);
      const double w = p.V - alpha * p.lambda;
      // continuity, momentum, entropy, mass: each residual against its largest term
      const double c_terms[] = {w * d.D, p.D * d.V, -2.0 * p.D * (1.0 - p.V / lambda)};
      const double m_terms[] = {w * d.V, d.P / p.D, -(1.0 - alpha) * p.V,
                                2.0 / 9.0 * p.M / (lambda * lambda)};
      const double s_terms[] = {w * d.P / p.P, -gamma * w * d.D / p.D, e};
      const auto residual = [](const auto& terms) {
        double sum = 0.0, big = 0.0;
        for (double t : terms) {
          sum += t;
          big = std::max(big, std::abs(t));
        }
        return std::abs(sum) / big;
      };
      CHECK(residual(c_terms) < 1e-6);
      CHECK(residual(m_terms) < 1e-6);
      CHECK(residual(s_terms) < 1e-6);
      CHECK(d.M == doctest::Approx(3.0 * lambda * lambda * p.D).epsilon(1e-6));
      // Shells keep their mass and their entropy.
      CHECK(p.M == doctest::Approx(-4.5 * lambda * lambda * p.D * w).epsilon(1e-9));
      CHECK(p.P * std::pow(p.D, -gamma) * std::pow(p.M, -beta) ==
            doctest::Approx(entropy_s).epsilon(1e-9));
    }
  }
}

TEST_CASE("centre: the gas comes to rest, M -> 0, D ∝ lambda^-9/4, M ∝ lambda^3/4") {
  for (double gamma : {5.0 / 3.0, 2.0}) {
    CAPTURE(gamma);
    const SimilaritySolution s = gamma == 5.0 / 3.0 ? solution_5_3() : solve(gamma);
    const double lo = 1e-4, hi = 2e-4;
    const SimilarityPoint a = s.at(lo), b = s.at(hi);
    const double dl = std::log(hi / lo);
    CHECK(std::log(b.D / a.D) / dl == doctest::Approx(-9.0 / 4.0).epsilon(1e-2));
    CHECK(std::log(b.M / a.M) / dl == doctest::Approx(3.0 / 4.0).epsilon(1e-2));
    CHECK(std::log(b.P / a.P) / dl == doctest::Approx(-5.0 / 2.0).epsilon(1e-2));
    CHECK(a.M < 0.01 * s.post_shock().M);
    // At rest: V / lambda, the expansion rate of the shell in units of 1/t, falls to zero
    // (V ∝ lambda^2); the similarity frame itself moves at alpha.
    CHECK(std::abs(a.V / a.lambda) < 1e-3 * alpha);
    CHECK(a.V < 0.0);
  }
  // For gamma = 5/3, V / lambda ∝ lambda.
  const SimilarityPoint a = solution_5_3().at(1e-4), b = solution_5_3().at(2e-4);
  CHECK((a.V / a.lambda) / (b.V / b.lambda) == doctest::Approx(0.5).epsilon(0.02));
}

TEST_CASE("profile: ascending lambda from lambda_min to 1, both sides of the shock, dense there") {
  const SimilaritySolution& s = solution_5_3();
  const std::vector<SimilarityPoint> p = s.profile();
  REQUIRE(p.size() > 100);
  CHECK(p.front().lambda == doctest::Approx(1e-4).epsilon(1e-12));
  CHECK(p.back().lambda == 1.0);
  CHECK(std::abs(p.back().V) < 1e-14);
  const auto shock =
      std::find_if(p.begin(), p.end(), [&](const auto& q) { return q.lambda == s.shock_radius(); });
  REQUIRE(shock != p.end());
  REQUIRE(shock + 2 < p.end());
  CHECK(shock->D == s.post_shock().D);
  CHECK((shock + 1)->lambda == s.shock_radius());
  CHECK((shock + 1)->D == s.pre_shock().D);
  CHECK(std::log(shock->lambda / (shock - 1)->lambda) < 1e-5);
  CHECK(std::log((shock + 2)->lambda / (shock + 1)->lambda) < 1e-5);
  for (std::size_t i = 1; i < p.size(); ++i) {
    CHECK(p[i].lambda >= p[i - 1].lambda);
    CHECK(std::log(p[i].lambda / p[i - 1].lambda) <= 0.015);  // 0.01, the last gap up to 1.5x
  }
  // The nodes are what at() gives.
  for (std::size_t i = 0; i < p.size(); i += 37) {
    if (p[i].lambda == s.shock_radius()) continue;
    const SimilarityPoint q = s.at(p[i].lambda);
    CHECK(q.D == doctest::Approx(p[i].D).epsilon(1e-11));
    CHECK(q.M == doctest::Approx(p[i].M).epsilon(1e-11));
  }
  std::ostringstream csv;
  write_similarity_profile(csv, s);
  CHECK(csv.str().rfind("lambda,V,D,P,M\n", 0) == 0);
}

TEST_CASE("shell trajectory: the cycloid to the shock, then settling (TW95 Fig 3)") {
  const SimilaritySolution& s = solution_5_3();
  const std::vector<ShellPoint>& tr = s.trajectory();
  REQUIRE(tr.size() > 100);
  CHECK(tr.front().t_over_tta == doctest::Approx(0.1).epsilon(1e-12));
  CHECK(tr.back().t_over_tta == doctest::Approx(20.0).epsilon(1e-12));
  const double theta_s = cold_infall_phase(s.shock_radius());
  const double t_s = (theta_s - std::sin(theta_s)) / pi;
  double r_max = 0.0;
  for (std::size_t i = 1; i < tr.size(); ++i) {
    const ShellPoint& q = tr[i];
    CHECK(q.t_over_tta > tr[i - 1].t_over_tta);
    r_max = std::max(r_max, q.r_over_rta);
    if (q.t_over_tta <= t_s) continue;
    CHECK(q.r_over_rta < tr[i - 1].r_over_rta);  // settles monotonically after the shock
    // The shell moves with the flow: d ln lambda / d ln t = V/lambda - 8/9.
    if (i + 1 == tr.size() || tr[i - 1].t_over_tta < t_s) continue;
    const auto lambda_of = [](const ShellPoint& x) {
      return x.r_over_rta / std::pow(x.t_over_tta, alpha);
    };
    const double slope = std::log(lambda_of(tr[i + 1]) / lambda_of(tr[i - 1])) /
                         std::log(tr[i + 1].t_over_tta / tr[i - 1].t_over_tta);
    const SimilarityPoint p = s.at(lambda_of(q));
    CHECK(slope == doctest::Approx(p.V / p.lambda - alpha).epsilon(1e-4));
  }
  CHECK(r_max == doctest::Approx(1.0).epsilon(1e-4));  // turnaround at t = t_ta
  // The shock: on the cycloid and at lambda_s, about halfway back in (TW95 §3.2).
  const auto at_shock =
      std::find_if(tr.begin(), tr.end(), [&](const auto& q) { return q.t_over_tta >= t_s; });
  REQUIRE(at_shock != tr.end());
  CHECK(at_shock->t_over_tta == doctest::Approx(t_s).epsilon(1e-12));
  CHECK(at_shock->r_over_rta ==
        doctest::Approx(s.shock_radius() * std::pow(t_s, alpha)).epsilon(1e-12));
  CHECK(at_shock->r_over_rta == doctest::Approx(0.5 * (1.0 - std::cos(theta_s))).epsilon(1e-12));
  CHECK(at_shock->r_over_rta > 0.4);
  CHECK(at_shock->r_over_rta < 0.6);
  // Nearly at rest late on.
  const auto near = [&](double t) {
    return *std::min_element(tr.begin(), tr.end(), [t](const auto& x, const auto& y) {
      return std::abs(x.t_over_tta - t) < std::abs(y.t_over_tta - t);
    });
  };
  CHECK(near(20.0).r_over_rta / near(10.0).r_over_rta > 0.97);
  std::ostringstream csv;
  write_shell_trajectory(csv, s);
  CHECK(csv.str().rfind("t_over_tta,r_over_rta\n", 0) == 0);
}

TEST_CASE(
    "bad input: gamma <= 4/3 or > 100, lambda_min, brackets, t range; lambda below lambda_min") {
  for (double gamma : {0.5, 1.0, 1.2, 4.0 / 3.0, 100.5, 1e300, std::nan("")}) {
    CAPTURE(gamma);
    SimilarityOptions o;
    o.gamma = gamma;
    CHECK_THROWS_AS(SimilaritySolution{o}, InputError);
  }
  SimilarityOptions o;
  o.lambda_min = 0.0;
  CHECK_THROWS_AS(SimilaritySolution{o}, InputError);
  o = {};
  o.lambda_min = 0.5;  // outside the shock
  CHECK_THROWS_AS(SimilaritySolution{o}, InputError);
  o = {};
  o.bracket = {0.4, 0.3};
  CHECK_THROWS_AS(SimilaritySolution{o}, InputError);
  o = {};
  o.t_min = 0.0;
  CHECK_THROWS_AS(SimilaritySolution{o}, InputError);
  // Deeper than the last bit of lambda_s lets the flow be followed (about 4e-6 for gamma = 30).
  o = {};
  o.gamma = 30.0;
  o.lambda_min = 1e-6;
  CHECK_THROWS_AS(SimilaritySolution{o}, NumericalError);
  CHECK_THROWS_AS((void)solution_5_3().at(1e-5), std::domain_error);
  CHECK_THROWS_AS((void)cold_infall_phase(0.0), std::domain_error);
}
