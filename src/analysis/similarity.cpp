#include "onion/analysis/similarity.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"

// The similarity equations, derived here from the equations of spherical gas dynamics
// (Bertschinger 1985 does the same; TW95 eqs 30-34 fix the variables). With
// r_ta ∝ t^alpha (alpha = 8/9), d lambda/dt at fixed r = -alpha lambda / t, and
//   v = (r_ta/t) V,  rho = rho_H D,  p = rho_H (r_ta/t)^2 P,  m = (2/9) (r_ta^3/t^2) M
// ((4 pi/3) rho_H = 2/(9 t^2) for G = 1), each equation loses its t and becomes an ODE in
// lambda. Writing w = V - alpha lambda for the velocity in the frame that moves with the
// similarity variable, and ' = d/dlambda:
//   continuity  d rho/dt + r^-2 d(r^2 rho v)/dr = 0   ->  w D' + D V' = 2 D (1 - V/lambda)
//   momentum    dv/dt + v dv/dr = -p_r/rho - m/r^2    ->  w V' + P'/D
//                                                           = (1 - alpha) V - (2/9) M/lambda^2
//   entropy     (d/dt + v d/dr)(p rho^-gamma) = 0     ->  w (P'/P - gamma D'/D) = -e,
//                                                         e = 2 (gamma + alpha - 2)
//   mass        dm/dr = 4 pi r^2 rho                  ->  M' = 3 lambda^2 D
// Two integrals follow; the tests check them, the integration does not use them:
//   shells keep their mass, (d/dt + v d/dr) m = 0    ->  M = -(9/2) lambda^2 D w
//   shells keep their entropy                        ->  P D^-gamma ∝ M^(3 (gamma + alpha - 2))
// (the second because K(m) = p rho^-gamma ∝ t^e P D^-gamma is fixed per shell while
// m ∝ t^(3 alpha - 2) M). Outside the shock the gas is cold (P = 0) and each shell is a
// cycloid; at the shock the strong-shock Rankine-Hugoniot conditions hold in the frame of the
// shock, which moves at w = 0.
namespace onion::analysis {

namespace {

constexpr double alpha = kTurnaroundExponent;
// M at lambda = 1: the shell turning around now, m = A^3/B^2 for r = A (1 - cos theta),
// t = B (theta - sin theta), with r_ta = 2A and t = pi B: M = (9/2) m t^2 / r_ta^3 = 9 pi^2/16.
constexpr double turnaround_mass = 9.0 * pi * pi / 16.0;

// Integrator tolerances, near round-off: the profile is a reference solution. With them
// lambda_s is converged to about 2e-14 (at 1e-12 it moves by 1.2e-13).
constexpr double rtol = 1e-13;
constexpr double atol = 1e-13;
// Profile and trajectory spacing: nodes start 1e-6 from the shock in ln lambda and grow (by
// 25% outside, as the integrator's steps inside) up to 0.01; 0.01 in ln t along the shell.
constexpr double first_offset = 1e-6;
constexpr double offset_growth = 1.25;
constexpr double max_spacing = 0.01;
constexpr double lambda_min_floor = 1e-6;

// ---- root finding -------------------------------------------------------------------------

// Bisection to the last bit of a bracket [lo, hi] on which below(x) is true left of the root
// and false right of it. Used where the predicate is cheap or is all there is (the shooting
// only knows on which side a trial lambda_s falls).
template <class Below>
double bisect(const Below& below, double lo, double hi, int* iterations = nullptr) {
  for (;;) {
    const double mid = lo + 0.5 * (hi - lo);
    if (mid <= lo || mid >= hi) return mid;
    (below(mid) ? lo : hi) = mid;
    if (iterations) ++*iterations;
  }
}

// ---- Dormand-Prince 5(4) ------------------------------------------------------------------

template <std::size_t N>
using Vec = std::array<double, N>;

// The Butcher tableau of Dormand & Prince (1980): nodes c, stages a (the last row is the
// fifth-order solution, so its stage is the next step's first), and the difference e of the
// fifth- and fourth-order weights.
// clang-format off
constexpr std::array<double, 7> dp_c{0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0};
constexpr std::array<std::array<double, 6>, 7> dp_a{{
    {},
    {1.0 / 5.0},
    {3.0 / 40.0, 9.0 / 40.0},
    {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0},
    {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0},
    {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0},
    {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0}}};
constexpr std::array<double, 7> dp_e{71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0,
                                     -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0};
// clang-format on

// Integrates dy/dx = f(x, y) from x0 to x1 (either direction) with the Dormand-Prince pair and
// error-per-step control, in steps no longer than h_max; after each accepted step stop(x, y)
// may end it early. Returns y where it ended. `h` is the first trial step size on entry and
// the next one on exit, so that consecutive calls continue smoothly.
template <std::size_t N, class Rhs, class Stop>
Vec<N> dormand_prince(const Rhs& f, double x0, double x1, Vec<N> y, double& h, double h_max,
                      const Stop& stop) {
  const double dir = x1 >= x0 ? 1.0 : -1.0;
  double x = x0;
  bool last_rejected = false;
  std::array<Vec<N>, 7> k;
  k[0] = f(x, y);
  while (dir * (x1 - x) > 0.0) {
    const double step = std::min({std::abs(h), h_max, std::abs(x1 - x)});
    const double hs = dir * step;
    Vec<N> y_stage;
    for (std::size_t s = 1; s < 7; ++s) {
      y_stage = y;
      for (std::size_t j = 0; j < s; ++j)
        for (std::size_t i = 0; i < N; ++i) y_stage[i] += hs * dp_a[s][j] * k[j][i];
      k[s] = f(x + dp_c[s] * hs, y_stage);
    }
    double err = 0.0;  // rms of the embedded error estimate over the tolerance
    for (std::size_t i = 0; i < N; ++i) {
      double e = 0.0;
      for (std::size_t j = 0; j < 7; ++j) e += hs * dp_e[j] * k[j][i];
      const double scale = atol + rtol * std::max(std::abs(y[i]), std::abs(y_stage[i]));
      err += (e / scale) * (e / scale);
    }
    err = std::sqrt(err / static_cast<double>(N));
    if (!std::isfinite(err)) err = std::numeric_limits<double>::infinity();
    const double factor = std::clamp(0.9 * std::pow(err, -0.2), 0.2, last_rejected ? 1.0 : 5.0);
    h = step * factor;
    last_rejected = err > 1.0;
    if (!last_rejected) {
      x = (step == std::abs(x1 - x)) ? x1 : x + hs;
      y = y_stage;  // the last stage is the fifth-order solution
      k[0] = k[6];
      if (stop(x, y)) return y;
    }
    if (std::abs(h) < 1e-13 * std::max(1.0, std::abs(x)))
      throw NumericalError(fmt::format("similarity: step size underflow at x = {:.17g}", x));
  }
  return y;
}

template <std::size_t N, class Rhs>
Vec<N> integrate(const Rhs& f, double x0, double x1, const Vec<N>& y, double& h) {
  const auto never = [](double, const Vec<N>&) { return false; };
  return dormand_prince<N>(f, x0, x1, y, h, std::numeric_limits<double>::infinity(), never);
}

// ---- the post-shock ODEs ------------------------------------------------------------------

using State = Vec<4>;  // u = V/lambda, ln D, ln P, ln M

// d/dxi of the state, xi = ln lambda. Eliminating D' and P' from the four equations above
// gives V' = [w ((1-alpha) V - (2/9) M/lambda^2) - 2 c^2 (1 - V/lambda) + e P/D] / (w^2 - c^2),
// c^2 = gamma P/D (singular where the flow is sonic in the similarity frame). Dividing by
// P/D puts every term in the ratios ip = D lambda^2 / P and r = M D / (P lambda), which stay
// finite at the centre (ip -> 0, r -> const), so that the integration can run down to
// lambda ~ 1e-130 without overflow while the shooting decides.
struct PostShockRhs {
  double gamma;
  [[nodiscard]] State operator()(double xi, const State& y) const {
    const double e = 2.0 * (gamma + alpha - 2.0);
    const auto [u, ln_d, ln_p, ln_m] = y;
    const double ip = std::exp(ln_d - ln_p + 2.0 * xi);
    const double r = std::exp(ln_m - ln_p + ln_d - xi);
    const double w = u - alpha;  // w / lambda
    const double dv = (w * ((1.0 - alpha) * u * ip - 2.0 / 9.0 * r) - 2.0 * gamma * (1.0 - u) + e) /
                      (w * w * ip - gamma);
    const double dln_d = (2.0 * (1.0 - u) - dv) / w;
    return {dv - u, dln_d, gamma * dln_d - e / w, 3.0 * std::exp(ln_d + 3.0 * xi - ln_m)};
  }
};

State state_of(const SimilarityPoint& p) {
  return {p.V / p.lambda, std::log(p.D), std::log(p.P), std::log(p.M)};
}

// ---- shooting -----------------------------------------------------------------------------

// Where the post-shock flow of a trial lambda_s ends up when integrated inward. Only the
// right lambda_s brings the gas to rest at the centre; a larger one leaves the inner shells
// stalled in the similarity frame (w -> 0, u -> alpha) with M -> 0 at a finite radius, an
// empty cavity; a smaller one lets the gas fall into a central point mass
// (u = V/lambda -> -infinity) or through a sonic point. The thresholds sit far from the
// regular solution:
// - it keeps alpha - u >= alpha/7: just behind the shock
//   alpha - u = (alpha - u1)(gamma-1)/(gamma+1) with u1 < 0 and gamma > 4/3, and then u rises to 0
//   (checked for 1.3334 <= gamma <= 30); so d ln M/d xi = 3 lambda^3 D/M, which the mass integral
//   makes 2/(3 (alpha - u)), stays below 5.25 and tends to 3/4. M itself is watched as well as u
//   because near a cavity M is the first to lose its accuracy (the mass integral holds only to the
//   integrator's absolute error, which a vanishing M cannot absorb);
// - it stays subsonic, its Mach number squared in the similarity frame at most the
//   (gamma-1)/(2 gamma) < 1/2 behind the shock, and u within [u2, 0] (u2 behind the shock),
//   far from 10 min(u2, -1).
enum class Fate { cavity, infall, regular };

// The cold infall at lambda itself (the phase's cycloid returns it to within an ulp or two).
SimilarityPoint cold_infall_at(double lambda) {
  SimilarityPoint p = cold_infall(cold_infall_phase(lambda));
  p.lambda = lambda;
  return p;
}

// The post-shock flow of the shock at lambda_s, integrated inward to xi_end = ln lambda_end;
// observe(xi, y) sees every accepted step and may stop it. The shooting and the profile take
// this same path, step for step: the regular solution is unstable inward (a growing mode,
// ∝ lambda^-p with p from about 1.5 at gamma = 5/3 to 2.5 at gamma = 5, departs from it), and
// bisecting on lambda_s cancels the growing mode that this path's own truncation errors
// excite, down to where the shooting decided. Integrated along another path, the profile
// would carry its own, uncancelled, and lose digits near the centre.
template <class Observe>
void post_shock_path(double lambda_s, double gamma, double xi_end, const Observe& observe) {
  const SimilarityPoint post = strong_shock(cold_infall_at(lambda_s), gamma);
  double h = first_offset;
  dormand_prince<4>(PostShockRhs{gamma}, std::log(lambda_s), xi_end, state_of(post), h, max_spacing,
                    observe);
}

// Watches a post-shock path for the first sign of its fate.
class FateWatch {
 public:
  FateWatch(double lambda_s, double gamma)
      : gamma_(gamma),
        u_fall_(10.0 * std::min(strong_shock(cold_infall_at(lambda_s), gamma).V / lambda_s, -1.0)) {
  }

  // True once the fate is decided.
  bool operator()(double xi, const State& y) {
    const auto [u, ln_d, ln_p, ln_m] = y;
    const double dln_m = 3.0 * std::exp(ln_d + 3.0 * xi - ln_m);
    const double mach2 = (u - alpha) * (u - alpha) * std::exp(ln_d - ln_p + 2.0 * xi) / gamma_;
    if (alpha - u < 0.05 * alpha || dln_m > 20.0)
      fate_ = Fate::cavity;
    else if (u < u_fall_ || mach2 > 0.99)
      fate_ = Fate::infall;
    return fate_ != Fate::regular;
  }
  [[nodiscard]] Fate fate() const { return fate_; }

 private:
  double gamma_;
  double u_fall_;
  Fate fate_ = Fate::regular;
};

Fate fate(double lambda_s, double gamma) {
  constexpr double xi_floor = -300.0;  // lambda ~ 1e-130: undecided this deep counts as regular
  FateWatch watch(lambda_s, gamma);
  post_shock_path(lambda_s, gamma, xi_floor,
                  [&watch](double xi, const State& y) { return watch(xi, y); });
  return watch.fate();
}

// Widens [lo, hi] until lo falls short and hi overshoots, then bisects to the last bit.
double shoot(double gamma, double lo, double hi, int* iterations) {
  const auto falls_short = [gamma](double lambda_s) {
    return fate(lambda_s, gamma) != Fate::cavity;
  };
  while (!falls_short(lo)) {
    lo *= 0.5;
    if (lo < 1e-8)
      throw NumericalError(
          fmt::format("similarity: gamma = {}: no shock radius found above 1e-8", gamma));
  }
  while (falls_short(hi)) {
    hi = 0.5 * (1.0 + hi);
    if (1.0 - hi < 1e-8)
      throw NumericalError(
          fmt::format("similarity: gamma = {}: no shock radius found below 1", gamma));
  }
  return bisect(falls_short, lo, hi, iterations);
}

// ---- sampling -----------------------------------------------------------------------------

// Offsets 0 = d_0 < d_1 < ... < d_n = span: first_offset, growing by offset_growth up to
// max_spacing, then evenly spaced; the last one is span itself.
std::vector<double> offsets(double span) {
  std::vector<double> d{0.0};
  double step = first_offset;
  while (d.back() + 1.5 * step < span) {
    d.push_back(d.back() + step);
    step = std::min(step * offset_growth, max_spacing);
  }
  d.push_back(span);
  return d;
}

void check(bool ok, const std::string& what) {
  if (!ok) throw InputError("similarity: " + what);
}

void validate(const SimilarityOptions& o) {
  // No ideal gas has gamma > 3 (gamma = 1 + 2/f with f >= 1 degrees of freedom), but the
  // solution is well defined beyond: it is found at 100 (lambda_s = 0.97) and the integration
  // of the post-shock flow fails at 1e10.
  check(
      o.gamma > 4.0 / 3.0 && o.gamma <= 100.0,
      fmt::format("gamma = {}: must be in (4/3, 100] (for gamma <= 4/3 no self-similar flow comes "
                  "to rest at the centre: the gas falls into a central point mass, Bertschinger "
                  "1985)",
                  o.gamma));
  check(o.lambda_min >= lambda_min_floor && o.lambda_min < 1.0,
        fmt::format("lambda_min = {}: must be in [1e-6, 1)", o.lambda_min));
  check(o.bracket[0] > 0.0 && o.bracket[0] < o.bracket[1] && o.bracket[1] < 1.0,
        fmt::format("bracket [{}, {}]: need 0 < low < high < 1", o.bracket[0], o.bracket[1]));
  check(o.t_min > 0.0 && o.t_min < o.t_max && std::isfinite(o.t_max),
        fmt::format("t_min = {}, t_max = {}: need 0 < t_min < t_max", o.t_min, o.t_max));
}

}  // namespace

// ---- the cold infall ----------------------------------------------------------------------

// The shell at phase theta of r = A (1 - cos theta), t = B (theta - sin theta) turned around at
// t_ta = pi B with r'_ta = 2A; the shell turning around now has r_ta = r'_ta (t/t_ta)^alpha.
// So lambda = r/r_ta = (1 - cos theta)/2 (t_ta/t)^alpha with t_ta/t = pi/(theta - sin theta);
// V = v t / r_ta = lambda (v t/r) with v t/r = sin theta (theta - sin theta)/(1 - cos theta)^2;
// M ∝ m / (r_ta^3 / t^2) ∝ (t_ta/t)^(3 alpha - 2) = (t_ta/t)^(2/3), M(1) = 9 pi^2/16. The
// shells do not cross, so the mass integral gives D = 2M / (9 lambda^2 (alpha lambda - V)).
SimilarityPoint cold_infall(double theta) {
  const double s = theta - std::sin(theta);
  const double c = 1.0 - std::cos(theta);
  SimilarityPoint p;
  p.lambda = 0.5 * c * std::pow(pi / s, alpha);
  p.V = p.lambda * std::sin(theta) * s / (c * c);
  p.M = turnaround_mass * std::pow(pi / s, 2.0 / 3.0);
  p.D = 2.0 * p.M / (9.0 * p.lambda * p.lambda * (alpha * p.lambda - p.V));
  p.P = 0.0;
  return p;
}

// lambda(theta) falls monotonically from infinity (theta -> 0) through 1 (theta = pi) to 0
// (theta -> 2 pi).
double cold_infall_phase(double lambda) {
  if (!(lambda > 0.0))
    throw std::domain_error(fmt::format("similarity: lambda = {}: must be > 0", lambda));
  const auto below = [lambda](double theta) { return cold_infall(theta).lambda > lambda; };
  return lambda < 1.0 ? bisect(below, pi, 2.0 * pi) : bisect(below, 0.0, pi);
}

// In the shock's frame the cold gas arrives at w1 = V1 - alpha lambda_s (the shock moves at
// alpha lambda_s in units of r_ta/t). Mass, momentum and energy fluxes
//   D w,  D w^2 + P,  D w (w^2/2 + gamma/(gamma-1) P/D)
// are continuous; with P1 = 0 (infinite Mach number) the solution is
//   D2 = D1 (gamma+1)/(gamma-1),  w2 = w1 (gamma-1)/(gamma+1),  P2 = 2 D1 w1^2/(gamma+1),
// and M is continuous.
SimilarityPoint strong_shock(const SimilarityPoint& pre, double gamma) {
  const double w1 = pre.V - alpha * pre.lambda;
  SimilarityPoint post = pre;
  post.D = pre.D * (gamma + 1.0) / (gamma - 1.0);
  post.V = alpha * pre.lambda + w1 * (gamma - 1.0) / (gamma + 1.0);
  post.P = 2.0 * pre.D * w1 * w1 / (gamma + 1.0);
  return post;
}

// ---- the solution -------------------------------------------------------------------------

SimilaritySolution::SimilaritySolution(const SimilarityOptions& options) : options_(options) {
  validate(options_);
  lambda_s_ = shoot(options_.gamma, options_.bracket[0], options_.bracket[1], &iterations_);
  check(options_.lambda_min < lambda_s_,
        fmt::format("lambda_min = {}: must be below the shock radius {}", options_.lambda_min,
                    lambda_s_));
  pre_ = cold_infall_at(lambda_s_);
  post_ = strong_shock(pre_, options_.gamma);
  tabulate_post_shock();
  trace_shell();
}

// The profile is the shooting's last path. That path too departs from the regular solution
// at last, where the last bit of lambda_s has grown to order one (lambda ~ 1e-11 for
// gamma = 5/3, a few 1e-6 for gamma >= 5); a lambda_min that deep is refused.
void SimilaritySolution::tabulate_post_shock() {
  lambda_.push_back(lambda_s_);
  xi_.push_back(std::log(lambda_s_));
  state_.push_back(state_of(post_));
  const double xi_min = std::log(options_.lambda_min);
  FateWatch watch(lambda_s_, options_.gamma);
  post_shock_path(lambda_s_, options_.gamma, xi_min, [&](double xi, const State& y) {
    if (watch(xi, y))
      throw NumericalError(
          fmt::format("similarity: gamma = {}: the solution cannot be followed inward of "
                      "lambda = {:.3g}, where round-off in lambda_s takes over; lambda_min = {} "
                      "must be larger",
                      options_.gamma, std::exp(xi), options_.lambda_min));
    lambda_.push_back(xi == xi_min ? options_.lambda_min : std::exp(xi));
    xi_.push_back(xi);
    state_.push_back(y);
    return false;
  });
}

SimilarityPoint SimilaritySolution::point(double lambda, const State& y) {
  return {lambda, y[0] * lambda, std::exp(y[1]), std::exp(y[2]), std::exp(y[3])};
}

SimilaritySolution::State SimilaritySolution::post_shock_state_at(double xi) const {
  // The node just outside xi (nodes descend), integrated inward to xi: at most one node spacing.
  const auto it = std::lower_bound(xi_.begin(), xi_.end(), xi, std::greater<>());
  const std::size_t k = it == xi_.begin() ? 0 : static_cast<std::size_t>(it - xi_.begin()) - 1;
  double h = first_offset;
  return integrate<4>(PostShockRhs{options_.gamma}, xi_[k], xi, state_[k], h);
}

SimilarityPoint SimilaritySolution::at(double lambda) const {
  if (!(lambda >= options_.lambda_min))
    throw std::domain_error(
        fmt::format("similarity: lambda = {}: below lambda_min = {}", lambda, options_.lambda_min));
  if (lambda > lambda_s_) return cold_infall_at(lambda);
  const double xi = std::max(std::log(lambda), xi_.back());  // log may round below the last node
  return point(lambda, post_shock_state_at(xi));
}

std::vector<SimilarityPoint> SimilaritySolution::profile() const {
  std::vector<SimilarityPoint> out;
  for (std::size_t k = xi_.size(); k-- > 1;) out.push_back(point(lambda_[k], state_[k]));
  out.push_back(post_);  // node 0, with the jump's values exactly
  const double span = -std::log(lambda_s_);
  for (const double d : offsets(span)) {
    const double lambda = d == span ? 1.0 : lambda_s_ * std::exp(d);
    out.push_back(d == 0.0 ? pre_ : cold_infall_at(lambda));
  }
  return out;
}

// Before its shock a shell is on its cycloid, r/r'_ta = (1 - cos theta)/2 at
// t/t_ta = (theta - sin theta)/pi. After it, lambda follows the flow,
// d ln lambda / d ln t = V/lambda - alpha = u - alpha, and r/r'_ta = lambda (t/t_ta)^alpha.
void SimilaritySolution::trace_shell() {
  const double theta_s = cold_infall_phase(lambda_s_);
  const double t_s = (theta_s - std::sin(theta_s)) / pi;
  if (options_.t_min < t_s) trace_cycloid(std::min(options_.t_max, t_s));
  if (options_.t_max > t_s) trace_shocked_shell(t_s);
}

// Evenly in theta from t_min to t_end <= t_s (the shock itself included when t_end = t_s).
void SimilaritySolution::trace_cycloid(double t_end) {
  const auto phase_of_time = [](double t) {
    return bisect([t](double theta) { return theta - std::sin(theta) < pi * t; }, 0.0, 2.0 * pi);
  };
  const double theta_0 = phase_of_time(options_.t_min);
  const double theta_1 = phase_of_time(t_end);
  const int n = std::max(2, static_cast<int>(std::ceil((theta_1 - theta_0) / max_spacing)));
  for (int i = 0; i <= n; ++i) {
    const double theta = theta_0 + (theta_1 - theta_0) * i / n;
    trajectory_.push_back({(theta - std::sin(theta)) / pi, 0.5 * (1.0 - std::cos(theta))});
  }
}

// Evenly in ln t from max(t_min, t_s) to t_max. The shell's xi = ln lambda is integrated with
// the post-shock state, in tau = ln(t/t_s), from the shock: dxi/dtau = u - alpha and
// dy/dtau = (u - alpha) dy/dxi.
void SimilaritySolution::trace_shocked_shell(double t_s) {
  using ShellState = Vec<5>;
  const PostShockRhs rhs{options_.gamma};
  const auto along_shell = [&rhs](double, const ShellState& z) {
    const State dy = rhs(z[0], {z[1], z[2], z[3], z[4]});
    const double dxi_dtau = z[1] - alpha;
    return ShellState{dxi_dtau, dy[0] * dxi_dtau, dy[1] * dxi_dtau, dy[2] * dxi_dtau,
                      dy[3] * dxi_dtau};
  };
  const State y_s = state_of(post_);
  ShellState z{std::log(lambda_s_), y_s[0], y_s[1], y_s[2], y_s[3]};
  const double tau_0 = std::log(std::max(options_.t_min, t_s) / t_s);
  const double tau_1 = std::log(options_.t_max / t_s);
  const int n = std::max(2, static_cast<int>(std::ceil((tau_1 - tau_0) / max_spacing)));
  double h = first_offset;
  double tau_prev = 0.0;
  // When the cycloid was traced up to the shock, its last point is this one's first.
  for (int i = trajectory_.empty() ? 0 : 1; i <= n; ++i) {
    const double tau = tau_0 + (tau_1 - tau_0) * i / n;
    z = integrate<5>(along_shell, tau_prev, tau, z, h);
    tau_prev = tau;
    const double t = t_s * std::exp(tau);
    trajectory_.push_back({t, std::exp(z[0]) * std::pow(t, alpha)});
  }
}

// ---- CSV ----------------------------------------------------------------------------------

void write_similarity_profile(std::ostream& out, const SimilaritySolution& solution) {
  out << "lambda,V,D,P,M\n";
  for (const SimilarityPoint& p : solution.profile())
    out << fmt::format("{:.15g},{:.15g},{:.15g},{:.15g},{:.15g}\n", p.lambda, p.V, p.D, p.P, p.M);
}

void write_shell_trajectory(std::ostream& out, const SimilaritySolution& solution) {
  out << "t_over_tta,r_over_rta\n";
  for (const ShellPoint& p : solution.trajectory())
    out << fmt::format("{:.15g},{:.15g}\n", p.t_over_tta, p.r_over_rta);
}

}  // namespace onion::analysis
