#pragma once
#include <cstddef>
#include <vector>

#include "onion/core/state.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/input/options.hpp"

// The problem "polytrope" (§3.1): a polytrope relaxed to the scheme's own equilibrium,
// optionally set pulsating in one of its radial modes, whose frequencies radial_modes gives as
// the analytic check.
namespace onion::problems {

// [polytrope]
struct PolytropeOptions {
  double index = 1.5;        // n_p
  double mass = 1.0;         // code mass
  double radius = 1.0;       // code length
  long mode = 0;             // radial mode to excite: 0 none, 1 fundamental, 2 first overtone...
  double amplitude = 0.01;   // displacement of the surface, as a fraction of the radius
  double t_relax = 1.0;      // damping time of the -v/t_relax term, code time
  double relax_time = 60.0;  // how long to relax before the run starts; 0: no relaxation
};

// The Lane-Emden equation theta'' + (2/xi) theta' + theta^n = 0, theta(0) = 1, theta'(0) = 0,
// integrated outwards to its first zero xi_1.
class LaneEmden {
 public:
  explicit LaneEmden(double n);
  [[nodiscard]] double index() const { return n_; }
  [[nodiscard]] double xi1() const { return xi1_; }
  // -xi_1^2 theta'(xi_1): the dimensionless mass of the whole polytrope.
  [[nodiscard]] double mass_coefficient() const { return mass_coefficient_; }
  // theta and the dimensionless interior mass -xi^2 theta' at each xi (ascending, <= xi_1).
  void evaluate(const std::vector<double>& xi, std::vector<double>& theta,
                std::vector<double>& mass) const;

 private:
  double n_;
  double xi1_ = 0.0;
  double mass_coefficient_ = 0.0;
};

// A polytrope of index n, mass M and radius R (G = 1) in n_shells zones equally spaced in
// radius (§3.1): zone masses are the exact Lane-Emden masses between the edges and each zone
// gets p = K rho^gamma with the polytrope's K, gamma = 1 + 1/n. Velocities zero; the
// inner wall is at r = 0.
void sample_polytrope(const LaneEmden& le, double mass, double radius, std::size_t n_shells,
                      GasState& gas);

// A radial adiabatic mode of the discrete scheme: the displacement of every edge (edge 0, the
// wall, does not move) and its angular frequency.
struct RadialMode {
  double omega = 0.0;
  std::vector<double> displacement;  // one per edge; scaled so the surface moves by +1
};

// The first `count` radial modes of the equilibrium `gas`, from the linear adiabatic wave
// equation as the scheme itself discretises it: the Jacobian J of the edge accelerations of
// eq (9) with respect to the edge radii, each zone keeping its entropy (p proportional to
// rho^gamma), so delta r'' = J delta r. Since dm_edge * a = -grad(energy), diag(dm_edge) J is
// symmetric and tridiagonal, and the modes solve -diag(dm_edge) J x = omega^2 diag(dm_edge) x.
std::vector<RadialMode> radial_modes(const GasState& equilibrium, const hydro::SchemeParams& params,
                                     std::size_t count);

// Displaces every edge by amplitude * mode.displacement, then gives each zone the density of
// its new volume and the energy of an adiabatic change, u = u_0 (rho / rho_0)^(gamma - 1).
void apply_mode(const RadialMode& mode, double amplitude, double gamma, GasState& gas);

// Runs the scheme with the damping -v/t_relax for `duration`, then zeroes the velocities and
// restarts the clock: the polytrope's relaxation to the scheme's own equilibrium (§3.1).
void relax(State& state, const Options& opts, double t_relax, double duration);

// The first `count` radial modes of the relaxed polytrope that `opts` describes (its
// [polytrope] mode ignored): the eigenvalues that a pulsating run must reproduce.
std::vector<RadialMode> polytrope_modes(const Options& opts, std::size_t count);

}  // namespace onion::problems
