#pragma once
#include <array>
#include <ostream>
#include <vector>

// Bertschinger's (1985, ApJS 58, 39) self-similar secondary infall of a collisional,
// non-radiative gamma-law gas onto a seed in an Einstein-de Sitter universe: the analytic
// solution against which Thoul & Weinberg (1995) test their code (§3.2, Figs 3 and 4).
//
// The turnaround radius grows as r_ta ∝ t^(8/9). Outside the shock the gas is cold and falls
// in on cycloids; at lambda_s it crosses a strong shock; inside, it settles adiabatically and
// comes to rest at the centre. Everything is in the variables of TW95 eqs (30)-(34), G = 1,
// rho_H = 1/(6 pi G t^2):
//   lambda = r / r_ta,   V = v t / r_ta,   M = m / ((4 pi/3) rho_H r_ta^3),
//   D = rho / rho_H,     P = p t^2 / (rho_H r_ta^2),
// with r_ta the radius of the shell turning around now (V(1) = 0).
namespace onion::analysis {

// r_ta ∝ t^alpha: the growth of the turnaround radius around a point-like seed (mass excess
// constant, so bound mass ∝ t^(2/3) and r_ta^3 ∝ m t^2).
inline constexpr double kTurnaroundExponent = 8.0 / 9.0;

struct SimilarityPoint {
  double lambda = 0.0;
  double V = 0.0;
  double D = 0.0;
  double P = 0.0;
  double M = 0.0;
};

// One point of a shell's path: time in units of its own turnaround time t_ta, radius in units
// of its own turnaround radius r'_ta (TW95 Fig 3).
struct ShellPoint {
  double t_over_tta = 0.0;
  double r_over_rta = 0.0;
};

struct SimilarityOptions {
  double gamma = 5.0 / 3.0;  // in (4/3, 100]: softer gas never comes to rest (SimilaritySolution)
  // Innermost profile point, >= 1e-6. The regular solution is unstable to inward
  // integration, so the last bit of lambda_s grows inward into the profile, as lambda^-p with
  // p ≈ 1.5 (gamma = 5/3) to 2.5 (gamma = 5): at 1e-4, D, P, M and V/lambda (against 8/9)
  // are good to about 1e-9 for gamma = 5/3, 1e-7 for gamma = 3, 1e-6 for gamma = 5.
  double lambda_min = 1e-4;
  // First bracket on lambda_s; widened towards 0 and 1 if it does not enclose the root.
  std::array<double, 2> bracket{0.02, 0.98};
  // Time span of the shell trajectory, in t_ta.
  double t_min = 0.1;
  double t_max = 20.0;
};

// Solved on construction: shoots on lambda_s (bisection to the last bit) so that the
// post-shock flow, integrated inward with adaptive Dormand-Prince steps, neither empties a
// cavity (too large a lambda_s) nor falls into a central point mass (too small), i.e. comes
// to rest at the centre with V -> 0, M -> 0 (there D ∝ lambda^(-9/4), M ∝ lambda^(3/4)).
// Throws InputError for gamma <= 4/3 (no such flow exists: softer gas falls into a central
// point mass, Bertschinger 1985; below 4/3 every trial lambda_s here leaves a cavity) or
// options out of range, NumericalError if the integration fails or lambda_min is too deep
// (see lambda_min).
class SimilaritySolution {
 public:
  explicit SimilaritySolution(const SimilarityOptions& options = {});

  [[nodiscard]] double gamma() const { return options_.gamma; }
  [[nodiscard]] double shock_radius() const { return lambda_s_; }  // lambda_s
  // The two sides of the shock at lambda_s: the cold infall (P = 0) and the shocked gas.
  [[nodiscard]] const SimilarityPoint& pre_shock() const { return pre_; }
  [[nodiscard]] const SimilarityPoint& post_shock() const { return post_; }
  [[nodiscard]] int shooting_iterations() const { return iterations_; }

  // lambda ascending from lambda_min to 1, dense on both sides of the shock; lambda_s appears
  // twice, first with the post-shock and then with the pre-shock values.
  [[nodiscard]] std::vector<SimilarityPoint> profile() const;
  // The solution at any lambda >= lambda_min: the cycloid for lambda > lambda_s (above 1 the
  // still expanding shells), the shocked gas for lambda <= lambda_s (integrated from the
  // nearest profile node, to the integrator's tolerance). Throws std::domain_error below
  // lambda_min.
  [[nodiscard]] SimilarityPoint at(double lambda) const;
  // One shell from t_min to t_max: the cycloid up to its shock, then the post-shock flow,
  // following d ln lambda / d ln t = V / lambda - 8/9.
  [[nodiscard]] const std::vector<ShellPoint>& trajectory() const { return trajectory_; }

 private:
  // The post-shock state (u = V/lambda, ln D, ln P, ln M) at xi = ln lambda.
  using State = std::array<double, 4>;

  [[nodiscard]] State post_shock_state_at(double xi) const;
  [[nodiscard]] static SimilarityPoint point(double lambda, const State& y);
  void tabulate_post_shock();
  void trace_shell();
  void trace_cycloid(double t_end);
  void trace_shocked_shell(double t_s);

  SimilarityOptions options_;
  double lambda_s_ = 0.0;
  int iterations_ = 0;
  SimilarityPoint pre_, post_;
  // Post-shock nodes, descending from lambda_s to lambda_min: lambda, ln lambda, the state.
  std::vector<double> lambda_, xi_;
  std::vector<State> state_;
  std::vector<ShellPoint> trajectory_;
};

// The cold, pressureless infall outside the shock for the shell at phase theta in (0, 2 pi)
// of its cycloid r = A (1 - cos theta), t = B (theta - sin theta) (turnaround at theta = pi,
// lambda = 1; lambda -> 0 as theta -> 2 pi).
[[nodiscard]] SimilarityPoint cold_infall(double theta);
// The phase theta of the cold shell at lambda > 0 (in (pi, 2 pi) for lambda < 1).
[[nodiscard]] double cold_infall_phase(double lambda);
// The post-shock side of a strong (cold upstream) shock at lambda_s, moving at
// d r_s/dt = (8/9) r_s / t in the similarity frame: the Rankine-Hugoniot conditions.
[[nodiscard]] SimilarityPoint strong_shock(const SimilarityPoint& pre, double gamma);

// CSV: header `lambda,V,D,P,M`, then one row per profile point.
void write_similarity_profile(std::ostream& out, const SimilaritySolution& solution);
// CSV: header `t_over_tta,r_over_rta`, then one row per trajectory point.
void write_shell_trajectory(std::ostream& out, const SimilaritySolution& solution);

}  // namespace onion::analysis
