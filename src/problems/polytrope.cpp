#include "onion/problems/polytrope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/problems/problem.hpp"

namespace onion::problems {

namespace {

// theta and its derivative; the right-hand side of the Lane-Emden equation as a first-order
// system. theta can dip below zero inside the last RK stage near xi_1: the power uses |theta|.
struct LaneEmdenPoint {
  double theta, dtheta;
};
LaneEmdenPoint lane_emden_rhs(double n, double xi, const LaneEmdenPoint& y) {
  const double source = std::pow(std::abs(y.theta), n);
  return {y.dtheta, -source - 2.0 * y.dtheta / xi};
}

LaneEmdenPoint rk4_step(double n, double xi, const LaneEmdenPoint& y, double h) {
  auto add = [](const LaneEmdenPoint& a, const LaneEmdenPoint& k, double s) {
    return LaneEmdenPoint{a.theta + s * k.theta, a.dtheta + s * k.dtheta};
  };
  const LaneEmdenPoint k1 = lane_emden_rhs(n, xi, y);
  const LaneEmdenPoint k2 = lane_emden_rhs(n, xi + 0.5 * h, add(y, k1, 0.5 * h));
  const LaneEmdenPoint k3 = lane_emden_rhs(n, xi + 0.5 * h, add(y, k2, 0.5 * h));
  const LaneEmdenPoint k4 = lane_emden_rhs(n, xi + h, add(y, k3, h));
  return {y.theta + h / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta),
          y.dtheta + h / 6.0 * (k1.dtheta + 2.0 * k2.dtheta + 2.0 * k3.dtheta + k4.dtheta)};
}

// The series theta = 1 - xi^2/6 + n xi^4/120 starts the integration off the singular centre.
constexpr double xi_start = 1e-4;
LaneEmdenPoint series_start(double n) {
  const double x = xi_start;
  return {1.0 - x * x / 6.0 + n * x * x * x * x / 120.0, -x / 3.0 + n * x * x * x / 30.0};
}
constexpr double xi_step = 1e-4;  // RK4 error ~ step^4: far below double rounding of the masses

}  // namespace

LaneEmden::LaneEmden(double n) : n_(n) {
  if (!(n >= 0.0 && n < 5.0)) throw std::invalid_argument("Lane-Emden index must be in [0, 5)");
  double xi = xi_start;
  LaneEmdenPoint y = series_start(n);
  while (true) {
    const LaneEmdenPoint next = rk4_step(n, xi, y, xi_step);
    if (next.theta <= 0.0) {
      // The zero lies within this step: Newton iterations on the step length, each from the
      // start of the step, converge quadratically to it.
      double h = xi_step * y.theta / (y.theta - next.theta);
      for (int it = 0; it < 50; ++it) {
        const LaneEmdenPoint at = rk4_step(n, xi, y, h);
        const double dh = at.theta / at.dtheta;
        h -= dh;
        if (std::abs(dh) < 1e-15 * (xi + h)) break;
      }
      const LaneEmdenPoint edge = rk4_step(n, xi, y, h);
      xi1_ = xi + h;
      mass_coefficient_ = -xi1_ * xi1_ * edge.dtheta;
      return;
    }
    y = next;
    xi += xi_step;
  }
}

void LaneEmden::evaluate(const std::vector<double>& xi_out, std::vector<double>& theta,
                         std::vector<double>& mass) const {
  theta.resize(xi_out.size());
  mass.resize(xi_out.size());
  double xi = xi_start;
  LaneEmdenPoint y = series_start(n_);
  for (std::size_t k = 0; k < xi_out.size(); ++k) {
    const double target = std::min(xi_out[k], xi1_);
    if (target <= xi_start) {  // inside the series' range
      const double x = target;
      theta[k] = 1.0 - x * x / 6.0 + n_ * x * x * x * x / 120.0;
      mass[k] = x * x * x / 3.0 - n_ * x * x * x * x * x / 30.0;
      continue;
    }
    while (xi < target) {
      const double h = std::min(xi_step, target - xi);
      y = rk4_step(n_, xi, y, h);
      xi += h;
    }
    theta[k] = std::max(y.theta, 0.0);
    mass[k] = -xi * xi * y.dtheta;
  }
}

void sample_polytrope(const LaneEmden& le, double mass, double radius, std::size_t n_shells,
                      GasState& gas) {
  const double n = le.index();
  const double gamma = 1.0 + 1.0 / n;
  const double alpha = radius / le.xi1();
  const double rho_c = mass / (4.0 * pi * alpha * alpha * alpha * le.mass_coefficient());
  // alpha^2 = (n + 1) K rho_c^(1/n - 1) / (4 pi G), with G = 1.
  const double K = 4.0 * pi * alpha * alpha * std::pow(rho_c, 1.0 - 1.0 / n) / (n + 1.0);

  std::vector<double> xi(n_shells + 1), theta, m_dimless;
  for (std::size_t i = 0; i <= n_shells; ++i)
    xi[i] = le.xi1() * static_cast<double>(i) / static_cast<double>(n_shells);
  le.evaluate(xi, theta, m_dimless);

  gas.resize(n_shells);
  const double mass_unit = 4.0 * pi * rho_c * alpha * alpha * alpha;
  for (std::size_t i = 0; i <= n_shells; ++i) gas.r[i] = alpha * xi[i];
  gas.r[n_shells] = radius;
  for (std::size_t i = 0; i < n_shells; ++i) {
    const double r0 = gas.r[i], r1 = gas.r[i + 1];
    const double dm = mass_unit * (m_dimless[i + 1] - m_dimless[i]);
    gas.dm[i] = dm;
    gas.rho[i] = dm / (4.0 * pi / 3.0 * (r1 * r1 * r1 - r0 * r0 * r0));
    gas.u[i] = K * std::pow(gas.rho[i], gamma - 1.0) / (gamma - 1.0);
  }
}

namespace {

// Edge accelerations of a displaced configuration in which every zone keeps its entropy.
void adiabatic_acceleration(const GasState& equilibrium, const hydro::SchemeParams& params,
                            const std::vector<double>& r, GasState& work) {
  const double gamma = params.gamma;
  work.r = r;
  for (std::size_t i = 0; i < work.zones(); ++i) {
    const double vol = 4.0 * pi / 3.0 * (r[i + 1] * r[i + 1] * r[i + 1] - r[i] * r[i] * r[i]);
    const double rho = work.dm[i] / vol;
    work.p[i] = equilibrium.p[i] * std::pow(rho / equilibrium.rho[i], gamma);
  }
  hydro::edge_acceleration(work, params, work.accel);
}

}  // namespace

std::vector<RadialMode> radial_modes(const GasState& equilibrium, const hydro::SchemeParams& params,
                                     std::size_t count) {
  const std::size_t n = equilibrium.zones();  // unknowns: edges 1..n
  hydro::SchemeParams linear = params;
  linear.t_relax = 0.0;
  GasState work = equilibrium;
  std::fill(work.q.begin(), work.q.end(), 0.0);

  // Central differences of the accelerations, one edge at a time: a perturbation of edge j
  // changes a_{j-1}, a_j, a_{j+1} only, so M J is tridiagonal.
  Eigen::VectorXd diag(n), off(n > 1 ? n - 1 : 0), mass(n);
  std::vector<double> r = equilibrium.r;
  std::vector<double> a_plus(n + 1), a_minus(n + 1);
  for (std::size_t j = 1; j <= n; ++j) {
    const double h = 1e-6 * (equilibrium.r[j] - equilibrium.r[j - 1]);
    r[j] = equilibrium.r[j] + h;
    adiabatic_acceleration(equilibrium, linear, r, work);
    a_plus = work.accel;
    r[j] = equilibrium.r[j] - h;
    adiabatic_acceleration(equilibrium, linear, r, work);
    a_minus = work.accel;
    r[j] = equilibrium.r[j];
    const auto k = static_cast<Eigen::Index>(j - 1);
    mass(k) = equilibrium.dm_edge[j];
    // H = -M J, symmetric: average the two finite-difference estimates of each off-diagonal.
    diag(k) = -mass(k) * (a_plus[j] - a_minus[j]) / (2.0 * h);
    if (j > 1) {
      const double below =
          -equilibrium.dm_edge[j - 1] * (a_plus[j - 1] - a_minus[j - 1]) / (2.0 * h);
      off(k - 1) = 0.5 * (off(k - 1) + below);
    }
    if (j < n) off(k) = -equilibrium.dm_edge[j + 1] * (a_plus[j + 1] - a_minus[j + 1]) / (2.0 * h);
  }
  // With y = M^{1/2} x the problem is the standard symmetric tridiagonal one
  // M^{-1/2} H M^{-1/2} y = omega^2 y.
  const Eigen::VectorXd s = mass.cwiseSqrt().cwiseInverse();
  Eigen::VectorXd d = diag.cwiseProduct(s).cwiseProduct(s);
  Eigen::VectorXd e(off.size());
  for (Eigen::Index k = 0; k < off.size(); ++k) e(k) = off(k) * s(k) * s(k + 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
  solver.computeFromTridiagonal(d, e, Eigen::ComputeEigenvectors);
  if (solver.info() != Eigen::Success) throw std::runtime_error("radial_modes: eigensolver failed");

  std::vector<RadialMode> modes;
  for (std::size_t k = 0; k < std::min(count, n); ++k) {
    const auto col = static_cast<Eigen::Index>(k);
    const double omega2 = solver.eigenvalues()(col);
    if (!(omega2 > 0.0)) throw std::runtime_error("radial_modes: the equilibrium is not stable");
    RadialMode mode;
    mode.omega = std::sqrt(omega2);
    mode.displacement.assign(n + 1, 0.0);
    const Eigen::VectorXd x = solver.eigenvectors().col(col).cwiseProduct(s);
    const double surface = x(static_cast<Eigen::Index>(n - 1));
    for (std::size_t j = 1; j <= n; ++j)
      mode.displacement[j] = x(static_cast<Eigen::Index>(j - 1)) / surface;
    modes.push_back(std::move(mode));
  }
  return modes;
}

void apply_mode(const RadialMode& mode, double amplitude, double gamma, GasState& gas) {
  for (std::size_t i = 0; i < gas.edges(); ++i) gas.r[i] += amplitude * mode.displacement[i];
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    const double r0 = gas.r[i], r1 = gas.r[i + 1];
    const double rho = gas.dm[i] / (4.0 * pi / 3.0 * (r1 * r1 * r1 - r0 * r0 * r0));
    gas.u[i] *= std::pow(rho / gas.rho[i], gamma - 1.0);
    gas.rho[i] = rho;
  }
}

void relax(State& state, const Options& opts, double t_relax, double duration) {
  hydro::SchemeParams params = scheme_params(opts);
  params.t_relax = t_relax;
  const hydro::TimestepParams dt_params = timestep_params(opts);
  while (state.t < duration) {
    const double dt = hydro::gas_timestep(state.gas, dt_params).dt;
    hydro::advance(state, params, dt, gravity::interior_mass_gas_only);
  }
  std::fill(state.gas.v.begin(), state.gas.v.end(), 0.0);
  state.t = 0.0;
  state.step = 0;
  state.dt_prev = 0.0;
  complete_state(state, scheme_params(opts));
}

namespace {

// The sampled polytrope is in equilibrium for a gas of gamma = 1 + 1/n only; another gas holds
// (gamma - 1) n of the pressure it needs. Its modes need that equilibrium; the relaxation
// finds the gas's own one, shrinking the star about as many times as that fraction is below 1,
// with the Courant step shrinking faster still: far below 1 it never ends.
void check_equilibrium(const PolytropeOptions& po, double gamma, const std::string& origin) {
  const double gamma_n = 1.0 + 1.0 / po.index;
  if (std::abs(gamma - gamma_n) <= 1e-12 * gamma_n) return;
  const std::string which = fmt::format("[polytrope] index = {} with [gas] gamma = {}",
                                        keys::format_real(po.index), keys::format_real(gamma));
  if (po.relax_time == 0.0 && po.mode > 0)
    throw InputError(fmt::format(
        "{}: {}, relax_time = 0 and mode = {}: the modes need the sampled equilibrium, which "
        "holds for gamma = 1 + 1/index = {:.6g} only; set that gamma, or relax_time > 0",
        origin, which, po.mode, gamma_n));
  const double pressure_fraction = (gamma - 1.0) * po.index;
  if (po.relax_time > 0.0 && pressure_fraction < 0.1)
    throw InputError(fmt::format(
        "{}: {}: the gas holds {:.3g} of the pressure the polytrope needs, and relaxing would "
        "shrink it about {:.3g}-fold (at most 10); use gamma = 1 + 1/index = {:.6g}",
        origin, which, pressure_fraction, 1.0 / pressure_fraction, gamma_n));
}

// A mode of large amplitude on few shells can move an edge past its neighbour (the
// displacement inside a high overtone is many times the surface's).
void check_mode_applied(const PolytropeOptions& po, long n_shells, const GasState& gas,
                        const std::string& origin) {
  for (std::size_t i = 0; i < gas.zones(); ++i)
    if (!(gas.r[i + 1] > gas.r[i]) || !(gas.rho[i] > 0.0))
      throw InputError(fmt::format(
          "{}: [polytrope] mode = {} with amplitude = {} on [initial] n_shells = {}: the mode "
          "moves edge {} past its neighbour; lower the amplitude or use more shells",
          origin, po.mode, keys::format_real(po.amplitude), n_shells, i + 1));
}

// radial_modes of the input's polytrope; where it has none (the eigensolver fails, or the
// relaxed state is not a stable equilibrium), the message names the keys that made it.
std::vector<RadialMode> modes_of_input(const GasState& equilibrium,
                                       const hydro::SchemeParams& params, const Options& opts,
                                       std::size_t count) {
  try {
    return radial_modes(equilibrium, params, count);
  } catch (const std::runtime_error& e) {
    const PolytropeOptions& po = opts.problem<PolytropeOptions>();
    throw InputError(fmt::format(
        "{}: [polytrope] index = {}, relax_time = {} with [gas] gamma = {}: no radial modes "
        "({})",
        opts.source_file, keys::format_real(po.index), keys::format_real(po.relax_time),
        keys::format_real(opts.gas.gamma), e.what()));
  }
}

class Polytrope final : public Problem {
 public:
  [[nodiscard]] std::string_view name() const override { return "polytrope"; }

  [[nodiscard]] std::vector<KeySpec> keys() const override {
    using namespace keys;
    using P = PolytropeOptions;
    const auto s = problem_section<P>("polytrope");
    // clang-format off
    return {
      s.key(&P::index, "index", between(excl(0), excl(5)), "-", "n_p", "polytropic index"),
      s.key(&P::mass, "mass", above(0), "code mass", "", "total mass"),
      s.key(&P::radius, "radius", above(0), "code length", "", "outer radius"),
      s.key(&P::mode, "mode", between(incl(0), incl(20)), "-", "", "radial mode to excite: 0 none, 1 fundamental, 2 first overtone, ..."),
      s.key(&P::amplitude, "amplitude", between(incl(0), incl(0.5)), "-", "", "displacement of the surface by the mode, as a fraction of the radius"),
      s.key(&P::t_relax, "t_relax", above(0), "code time", "", "damping time of the -v/t_relax term that relaxes the polytrope"),
      s.key(&P::relax_time, "relax_time", at_least(0), "code time", "", "how long to relax before the run starts; 0: no relaxation"),
    };
    // clang-format on
  }

  void check(const Options& opts, const std::string& origin) const override {
    const PolytropeOptions& po = opts.problem<PolytropeOptions>();
    if (opts.boundary.r_min >= po.radius)
      throw InputError(fmt::format("{}: [boundary] r_min = {} must be < [polytrope] radius = {}",
                                   origin, keys::format_real(opts.boundary.r_min),
                                   keys::format_real(po.radius)));
    check_equilibrium(po, opts.gas.gamma, origin);
  }

  void build(const Options& opts, State& state) const override {
    const PolytropeOptions& po = opts.problem<PolytropeOptions>();
    if (opts.boundary.r_min != 0.0)
      throw InputError(
          fmt::format("{}: [boundary] r_min = {}: must be 0 for a polytrope, whose "
                      "innermost zone reaches the centre",
                      opts.source_file, opts.boundary.r_min));
    const LaneEmden le(po.index);
    sample_polytrope(le, po.mass, po.radius, static_cast<std::size_t>(opts.initial.n_shells),
                     state.gas);
    state.core_mass = 0.0;
    const hydro::SchemeParams params = scheme_params(opts);
    complete_state(state, params);
    if (po.relax_time > 0.0) relax(state, opts, po.t_relax, po.relax_time);
    if (po.mode > 0) {
      const auto modes = modes_of_input(state.gas, params, opts, static_cast<std::size_t>(po.mode));
      apply_mode(modes.back(), po.amplitude * po.radius, opts.gas.gamma, state.gas);
      check_mode_applied(po, opts.initial.n_shells, state.gas, opts.source_file);
    }
  }
};

}  // namespace

const Problem& polytrope_problem() {
  static const Polytrope problem;
  return problem;
}

std::vector<RadialMode> polytrope_modes(const Options& opts, std::size_t count) {
  Options equilibrium = opts;
  equilibrium.initial.profile = "polytrope";
  equilibrium.problem<PolytropeOptions>().mode = 0;
  const State state = initial_state(equilibrium);
  return modes_of_input(state.gas, scheme_params(equilibrium), equilibrium, count);
}

}  // namespace onion::problems
