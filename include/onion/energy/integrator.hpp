#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "onion/cooling/cooling_model.hpp"
#include "onion/core/state.hpp"
#include "onion/core/zone_registry.hpp"
#include "onion/energy/rate_memo.hpp"
#include "onion/hydro/timestep.hpp"

// The energy integrators (design.md §1): each advances the specific internal energy of every
// active gas zone over one hydro step, adding radiative cooling and heating (§2.2) to the
// adiabatic and viscous work of the step. Over the step t^n -> t^n + dt each zone obeys
//
//   du/dt = w/dt + (Gamma - Lambda)(rho(t), u) / rho(t),                              (*)
//
// with w = -(p^n + q^{n+1}) (1/rho^{n+1} - 1/rho^n) the work of eq (14), done at the uniform
// rate w/dt, and 1/rho linear in t from 1/rho^n to 1/rho^{n+1}. Linear in 1/rho rather than
// in rho because that is what a uniform work rate means: -P d(1/rho)/dt = w/dt is constant
// exactly when 1/rho moves linearly (zone_equation.hpp). Three integrators, by name:
//
//   "explicit"     eq (14) as printed, u^{n+1} = u^n + w + (Gamma - Lambda)(rho^n, u^n)/rho^{n+1}
//   dt:
//                  first order, stable only with the cooling timestep of eq (21) in dt.
//   "cvode"        (*) zone by zone with CVODE (BDF, Newton, analytic 1x1 Jacobian), one solver
//                  reused across zones; each zone's first step size is kept for its next
//                  hydro step.
//   "arkode-imex"  (*) zone by zone with ARKStep (additive Runge-Kutta, the work explicit and
//                  the cooling implicit, Newton with the analytic 1x1 Jacobian), one solver
//                  reused across zones; each zone's last step size is kept for its next
//                  hydro step.
//
// Tolerances, per zone and hydro step: the stiff solvers hold each zone's local errors to
// rtol_i |u| + atol_i, with
//
//   rtol_i = rtol phi_i,  atol_i = atol_rel u_i^n phi_i,  phi_i = min(1, c_i / u_i),
//
// c_i = dt max(|(Gamma - Lambda)/rho|) at the two ends of the zone's path, the change that
// cooling makes over the step, and u_i the smaller of u at the two ends: for a solved zone the
// path from (rho^n, u^n) to the adiabatic (rho^{n+1}, u^n + w), for a zone that the explicit
// step below advances its own, to (rho^{n+1}, u^{n+1}). So rtol is the relative accuracy of
// what cooling does to the zone, and the errors of many short steps add up to rtol of the
// total change, not to rtol per step: restarting at first order every hydro step, as
// CVodeReInit does, CVODE held to a plain rtol |u| accepted one backward-Euler step per hydro
// step with an error just below it, and the error grew with the number of steps (2e-4 after
// 1300 steps at rtol = 1e-6, measured in validation/energy/isochoric.py). Where a zone cools
// by more than its energy in a step (phi = 1) this is the usual rtol |u|. The absolute part,
// atol_rel u^n, is per zone because energies span many decades between zones; scaled with u^n
// it floors the relative accuracy once a zone has cooled to atol_rel/rtol of its starting
// energy, where the solvers would otherwise chase digits the cold gas no longer carries.
// rtol_i is kept above 100 machine epsilons.
//
// Positivity: the stiff solvers integrate u itself (so that without cooling (*) is integrated
// exactly, and the work stays the explicit, u-independent term of the IMEX split). Gas with
// no thermal energy does not radiate, so the cooling term is continued by zero to u <= 0
// (continuous for any model whose cooling vanishes as T -> 0, as primordial gas's does below
// 1e4 K): the exact solution of (*) cannot cross zero while w >= 0, and Newton iterates and
// Runge-Kutta stages that dip below zero do not fail the solve. A zone that cools to nothing
// (faster than the step, towards u = 0) ends within the solver's error of zero, on either
// side: a result u^{n+1} <= 0 within the solver's error bound (its internal steps times the
// zone's absolute tolerance atol_i, each step's local error being held below that) is set to
// atol_i, the least energy the solver tells from none. A result further below
// zero means that expansion (w < 0) removed more energy than the cooling left, and throws.
// (Constraints, CVodeSetConstraints and ARKStepSetConstraints, were tried: rejecting every
// step that ends below zero makes the solvers grind at steps of the cooling time when a zone
// cools to nothing, since BDF of order > 1 and Runge-Kutta stages do not preserve positivity.)
// The explicit update cannot be floored without departing from eq (14): its positivity
// comes from the cooling timestep (eq 21 with c_c <= 1 bounds the cooling of a step by
// c_c u^n), and a step that drives u <= 0 throws.
//
// Slow cooling: most warm zones of a collapse cool on times far longer than the hydro step
// (which the dynamical time and the Courant condition of the zones next to the wall set), and
// a stiff solve of them is wasted work: CVODE held to rtol of the cooling change restarts at
// first order each hydro step and needed about 9 internal steps and 13 rate evaluations per
// zone there (the 1e12 collapse of examples/collapse.toml, measured). So before a
// solve each zone tries one step of the explicit Bogacki-Shampine 3(2) pair (ARKODE's
// Bogacki-Shampine-4-2-3) over the whole hydro step, and keeps its 3rd-order result if the
// pair's error estimate, the local error of the 2nd-order solution to leading order, is within
// the zone's tolerance above, rtol_i min(u^n, u^{n+1}) + atol_i: the test that CVODE and
// ARKODE apply to each of their own steps, with the same tolerances, so the errors add up over
// the steps as theirs do (to rtol of the total cooling change). Why the estimate bounds the
// error of the kept result: on du/dt = lambda u, z = lambda dt, the 3rd-order result is off
// by z^4/24 + O(z^5) and the estimate is z^3 (1 + z)/48, so the error is below the estimate
// by the factor 2|z|/(1 - |z|) <= 2/3 for |z| <= 1/4 (and the estimate vanishes at z = -1,
// where it says nothing). So the trial is made only where dt |d/du (Gamma - Lambda)/rho| <= 1/4
// at both ends of the step; a stiffer zone goes to the solver. Cost: four rate evaluations
// (and one more, at the adiabatic end, for a zone that fails). Only the zones that fail go to
// the solver, which solves them one by one.
// Without cooling the step returns u^n + w bit for bit.
//
// Cold gas: a zone with u^n = 0 exactly (cold initial conditions) has nothing to radiate and
// takes u^n + w, the viscous heating of a shock or nothing; it cools from its next step on.
//
// Heating from cold: the stiff solvers start each hydro step with a step size carried over
// (cvode: the zone's first step of its last hydro step; arkode-imex: the zone's last step),
// cut to the heating time u^n / ((Gamma - Lambda)/rho) of a zone that is being heated
// (first_step_limit). Gas far below its equilibrium temperature, such as cold gas that a shock
// has just warmed to a fraction of a kelvin under a UV background, gains many times its energy
// within a step much longer than that, and Newton's iterations, whose matrix is formed at u^n
// where the photoheating falls most steeply with u, do not reach the stage's solution at any
// step the solver tries after its cuts (measured in src/energy/arkode_imex_integrator.cpp,
// first_step). Within one heating time a stage's solution stays below 2 u^n, and error
// control grows the step from there. Cooling takes at most the energy there is and has not
// needed the bound; without heating (no UV background, no Compton heating below T_CMB) it
// never applies.
//
// Errors: a solver failure, a rate that is not finite, or u <= 0 throws NumericalError naming
// the integrator, the zone, its rho and u (code units and cgs) and the solver's flag and
// message; nothing is printed.
//
// Adding an integrator: one file in src/energy/ defining a class derived from EnergyIntegrator
// and its factory, and one line in the registry of src/energy/integrator.cpp.
namespace onion::energy {

struct IntegratorOptions {
  std::string name = "explicit";  // "explicit", "cvode" or "arkode-imex"
  double rtol = 1e-6;             // relative tolerance of the stiff solvers
  double atol_rel = 1e-8;         // absolute tolerance of zone i: atol_rel * u_i^n
  // Internal steps allowed per zone and hydro step; more
  // means the solver is grinding on something it cannot resolve, which is reported.
  long max_internal_steps = 20000;
};

// One hydro step as the energy integrators see it: per-zone arrays of the same length (all
// zones of the gas), code units throughout. Each zone may have a step length of its own
// (dt_zone, for individual timesteps); otherwise all take dt.
struct EnergyStep {
  double t = 0.0;                        // t^n (for messages)
  double dt = 0.0;                       // t^{n+1} - t^n, > 0
  double redshift = 0.0;                 // at which the rates are evaluated over the whole step
  std::span<double> u;                   // in: u^n; out: u^{n+1} (active zones only)
  std::span<const double> rho_old;       // rho^n
  std::span<const double> rho_new;       // rho^{n+1}
  std::span<const double> work;          // w = -(p^n + q^{n+1}) (1/rho^{n+1} - 1/rho^n)
  std::span<const double> dm;            // zone masses, for the radiated energy
  std::span<const std::uint8_t> active;  // nonzero: advance the zone; empty: every zone
  std::span<const double> dt_zone;       // each zone's step length, > 0; empty: dt for all
  // The zones to advance, ascending, instead of `active`: a step's work is then over them
  // alone, not over every zone (block timesteps advance a few at a time).
  std::span<const std::size_t> zones;

  [[nodiscard]] double dt_of(std::size_t i) const { return dt_zone.empty() ? dt : dt_zone[i]; }
};

// Cumulative counts over every advance() since construction (or restore()), for summary.json.
// The solver counts are SUNDIALS' own, summed over zones for cvode; `rate_evals` counts calls
// of the cooling model, the cost measure common to all integrators.
struct SolverStats {
  long advances = 0;              // calls of advance()
  long zone_steps = 0;            // active zones advanced, summed over calls
  long explicit_zones = 0;        // of those, zones advanced by the explicit 3(2) step (no solve)
  long steps = 0;                 // internal steps (explicit: one per zone-step; and one per
                                  // explicit_zones)
  long rate_evals = 0;            // net-rate evaluations of the cooling model
  long rhs_evals = 0;             // right-hand-side evaluations as the solver counts them
  long jac_evals = 0;             // Jacobian evaluations
  long nonlinear_iters = 0;       // Newton iterations
  long nonlinear_conv_fails = 0;  // Newton convergence failures
  long error_test_fails = 0;      // local error test failures

  static constexpr std::size_t count = 10;
  // Every count with its name, in the order above (for summary.json, checkpoints, CSV).
  [[nodiscard]] std::array<std::pair<std::string_view, long>, count> named() const;
  // The inverse of named(): the counts in its order.
  static SolverStats from_values(std::span<const long, count> values);
};

// The specific energy (erg/g) cold gas starts from where a background heats it: neutral
// primordial gas (mu = 1.22, gamma = 5/3) at 10 K, the cooling table's lower edge; a
// millionth of what photoheating brings it to.
inline constexpr double kColdSeed = 1e9;

class EnergyIntegrator {
 public:
  virtual ~EnergyIntegrator();
  EnergyIntegrator(const EnergyIntegrator&) = delete;
  EnergyIntegrator& operator=(const EnergyIntegrator&) = delete;

  // The step loop's promise that the next cooling_timestep() and advance() see these u^n and
  // `active` (u^n does not change between eq (21) and the update): the zones with energy and
  // the cold ones are then found once for both. advance() ends the promise; without one,
  // each finds them itself.
  void begin_step(std::span<const double> u, std::span<const std::uint8_t> active = {});

  // Advances u of every active zone from t^n to t^n + dt; returns the energy radiated over
  // the step, sum over active zones of dm ((u^n + w) - u^{n+1}) (code energy; > 0 when the
  // gas loses energy, < 0 when it is heated), which closes the energy budget to rounding.
  // Sets the model's redshift. Throws NumericalError (the message names the zone) on failure,
  // leaving u partly advanced: the step loop stops the run.
  double advance(const EnergyStep& step);

  // Whether the step loop must add the cooling timestep eq (21) to eq (18) (explicit only).
  [[nodiscard]] virtual bool needs_cooling_timestep() const { return false; }
  // eq (21) over the active zones of `gas` (rho^n, u^n) at `redshift`, with factor c_cool;
  // infinity (limiter cooling) where nothing cools.
  hydro::Timestep cooling_timestep(const GasState& gas, double redshift, double c_cool,
                                   std::span<const std::uint8_t> active = {});

  [[nodiscard]] const SolverStats& stats() const { return stats_; }

  // (Gamma - Lambda) in code units at (rho[i], u[i]) for the listed zones (in any order), NaN
  // elsewhere, at the model's redshift; counted in rate_evals. Through one RateMemo, so that
  // eq (21), eq (14) and the freezing test after the step share the evaluations of one state
  // (rate_memo.hpp). Valid until the next call.
  std::span<const double> net_rates(std::span<const double> rho, std::span<const double> u,
                                    std::span<const std::size_t> zones);
  // Its fields in a checkpoint (sim/checkpoint_fields.hpp): the statistics, state() and the
  // rate memo's contents (RateMemo::saved; older checkpoints have none: an empty memo).
  template <class Fields>
  void checkpoint(Fields& f) {
    std::vector<long> counts;
    std::vector<double> solver_state, memo;
    if constexpr (Fields::reading) {
      f.values("integrator.stats", counts);
      f.values("integrator.state", solver_state);
      std::array<long, SolverStats::count> c{};
      for (std::size_t k = 0; k < c.size(); ++k) c[k] = counts.at(k);
      restore(solver_state, SolverStats::from_values(c));
      if (f.has_array("integrator.rate_memo")) rate_memo_.restore(f.array("integrator.rate_memo"));
    } else {
      for (const auto& [name, value] : stats_.named()) counts.push_back(value);
      f.values("integrator.stats", counts);
      f.values("integrator.state", state());
      f.values("integrator.rate_memo", rate_memo_.saved());
    }
  }

  // (Gamma - Lambda)/rho at the end of the last advance(), at (rho^{n+1}, u^{n+1}) and the
  // step's redshift, in code units, per zone where the integrator evaluated it on the way (the
  // last stage of the explicit 3(2) step, which ends there), NaN elsewhere: the freezing test
  // that follows the step needs this rate, and need not evaluate it again.
  [[nodiscard]] std::span<const double> end_rates() const { return end_rates_; }

  // The integrator's state that affects later results (cvode: each zone's first internal step
  // of its last hydro step; arkode-imex: each zone's next step size; explicit: none), for
  // checkpoints. restore() takes what state() gave, with the statistics to continue from; a
  // restored integrator continues bit-identically to one that was never interrupted.
  [[nodiscard]] virtual std::vector<double> state() const { return {}; }
  virtual void restore(std::span<const double> state, const SolverStats& stats);

  // Registers the per-zone state, which moves with its zone when zones leave or move at the
  // wall (the rate memo is not: a zone that moved simply misses it).
  virtual void register_zone_arrays(ZoneRegistry& zones) { (void)zones; }

  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] const IntegratorOptions& options() const { return options_; }

 protected:
  // The model is not owned: it must outlive the integrator.
  EnergyIntegrator(IntegratorOptions options, cooling::CoolingModel& model,
                   const cooling::CodeUnitScales& scales);

  // Advances u of radiating_zones() (the step is checked already); adds to stats().
  virtual void integrate(const EnergyStep& step) = 0;

  // What a stiff integrator does with zone i (see Tolerances and Slow cooling above): its
  // tolerances, and u^{n+1} if the explicit 3(2) step met them. Two to five rate evaluations.
  struct ZonePlan {
    std::optional<double> explicit_step;  // u^{n+1}, when the explicit step passed
    double rtol = 0.0, atol = 0.0;        // rtol_i and atol_i, to solve the zone to otherwise
    double start_rate = 0.0;              // (Gamma - Lambda)/rho at (rho^n, u^n), 0 if unknown
  };
  ZonePlan plan_zone(const EnergyStep& step, std::size_t i);
  // Each of radiating_zones() by its plan: the explicit step where it passed, else
  // solve(i, plan), the stiff integrators' zone by zone.
  template <class Solve>
  void solve_each_zone(const EnergyStep& step, Solve&& solve) {
    for (const std::size_t i : radiating_zones()) {
      const ZonePlan plan = plan_zone(step, i);
      if (plan.explicit_step)
        step.u[i] = *plan.explicit_step;
      else
        solve(i, plan);
    }
  }
  // A per-zone state (kept step sizes) of `held` zones for a step of `zones`: std::invalid_argument
  // if they differ.
  void check_state_size(std::size_t held, std::size_t zones) const;
  // The longest first step for a zone of energy u_n with this plan (Heating from cold above):
  // its heating time u_n / start_rate if it is being heated, infinity otherwise.
  [[nodiscard]] static double first_step_limit(double u_n, const ZonePlan& plan) {
    return plan.start_rate > 0.0 ? u_n / plan.start_rate : std::numeric_limits<double>::infinity();
  }

  // The zones integrate() advances, ascending: the active zones with energy (valid during
  // integrate()).
  [[nodiscard]] std::span<const std::size_t> radiating_zones() const { return radiating_zones_; }
  [[nodiscard]] bool is_active(const EnergyStep& step, std::size_t i) const {
    return step.zones.empty() ? step.active.empty() || step.active[i] != 0
                              : std::binary_search(step.zones.begin(), step.zones.end(), i);
  }
  // u^{n+1} of zone i from a solver's result `u` after `steps` internal steps at absolute
  // tolerance `atol` (see Positivity above): u if > 0, atol if u <= 0 within the solver's
  // error bound, steps * atol; throws NumericalError if below.
  double positive_result(const EnergyStep& step, std::size_t i, double u_n, double u, long steps,
                         double atol) const;
  // "energy (<name>) at t = .., dt = ..: zone i: rho^n = .., rho^{n+1} = .., u^n = .., w = ..":
  // the start of every failure message (the state in code units and cgs).
  [[nodiscard]] std::string describe_zone(const EnergyStep& step, std::size_t i, double u_n) const;

  cooling::CoolingModel& model_;
  cooling::CodeUnitScales scales_;
  IntegratorOptions options_;
  SolverStats stats_;
  std::vector<double> end_rates_;  // see end_rates(); plan_zone fills it

 private:
  // The active zones of a step by u^n: with energy (warm), cold (u^n = 0), and the first
  // with u^n < 0 (a broken state), if any.
  struct StepZones {
    std::vector<std::size_t> warm, cold;
    std::optional<std::size_t> negative;
    bool promised = false;  // by begin_step(), for the step under way
  };
  // step_zones_ as begin_step() left them, or found now for u and active.
  const StepZones& step_zones(std::span<const double> u, std::span<const std::uint8_t> active);
  void find_step_zones(std::span<const double> u, std::span<const std::uint8_t> active);
  void find_listed_zones(std::span<const double> u, std::span<const std::size_t> zones);
  // The start and end arrays for this step, over `zones` if it lists them.
  void reset_step_arrays(const EnergyStep& step);

  std::vector<double> u_start_;     // u^n of the step being advanced (for the radiated energy)
  std::vector<std::size_t> rated_;  // the listed zones of the last step (their end rates)
  bool rated_all_ = true;           // the last step was over every zone
  StepZones step_zones_;
  RateMemo rate_memo_;
  std::vector<std::size_t> radiating_zones_;  // active zones with u^n > 0: the ones integrated
};

// The integrator that options.name names, cooling with `model` (not owned; it must outlive
// the integrator) in the code units of `scales`. Throws InputError for an unknown name or
// tolerances out of range (rtol in (0, 1), atol_rel >= 0, max_internal_steps >= 1).
std::unique_ptr<EnergyIntegrator> make_energy_integrator(const IntegratorOptions& options,
                                                         cooling::CoolingModel& model,
                                                         const cooling::CodeUnitScales& scales);

// The names make_energy_integrator accepts.
std::vector<std::string_view> energy_integrator_names();

}  // namespace onion::energy
