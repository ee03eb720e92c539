// "arkode-imex": each solved zone's energy equation (*) (integrator.hpp) integrated over the
// hydro step by ARKStep, the work w/dt explicit (fe; it does not depend on u), the cooling
// (Gamma - Lambda)/rho implicit (fi; stiff wherever t_cool << dt), Newton iterations on the
// zone's block of the Jacobian (zone_system.hpp; 1x1 today), solved densely. One ARKStep
// object serves every zone: ARKStepReInit restarts it from the zone's u^n at t = 0, and it
// integrates to the stop time, the zone's own dt.
//
// Zone by zone, not all solved zones as one system: one adaptive step size for a system is
// set by whichever zone changes fastest at each moment, so every zone paid for the steps of
// all the others (docs/benchmarks.md, "The stiff solve per zone": 7300 system steps per
// hydro step for 1000 zones cooling at f = 1, against 38 per zone alone). Zones exchange
// nothing within the energy step, so nothing couples them but the step size. The solver
// solves only the zones that the explicit 3(2) step did not advance (integrator.hpp, Slow
// cooling).
//
// Each zone keeps the step size it would have taken next at the end of its last hydro step
// (state() for checkpoints) as its first step of the next, cut to its heating time if it is
// being heated and to a tenth of its cooling time if it is being cooled (first_step). A Runge-Kutta
// method has its full order from its first step, so the last step size suits the start of the next
// hydro step (BDF restarts at first order, hence cvode's different choice).
#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <vector>

#include <arkode/arkode_arkstep.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "cooling_system.hpp"
#include "onion/core/error.hpp"
#include "onion/energy/integrator.hpp"
#include "sundials_support.hpp"

namespace onion::energy {

namespace {

struct ArkodeFree {
  void operator()(void* mem) const { ARKStepFree(&mem); }
};

class ArkodeImexIntegrator final : public EnergyIntegrator {
 public:
  ArkodeImexIntegrator(const IntegratorOptions& options, cooling::CoolingModel& model,
                       const cooling::CodeUnitScales& scales);

  void register_zone_arrays(ZoneRegistry& zones) override { zones.add(h_next_); }
  [[nodiscard]] std::vector<double> state() const override { return h_next_; }
  void restore(std::span<const double> state, const SolverStats& stats) override;
  [[nodiscard]] std::string_view name() const override { return "arkode-imex"; }

 private:
  void integrate(const EnergyStep& step) override;
  void solve_zone(const EnergyStep& step, std::size_t i, const ZonePlan& plan);
  [[nodiscard]] double first_step(const EnergyStep& step, std::size_t i,
                                  const ZonePlan& plan) const;
  long add_counters();  // returns the steps of the solve

  static int explicit_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self);
  static int implicit_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self);
  static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* self, N_Vector,
                      N_Vector, N_Vector);

  // What the callbacks see: the zone being solved, as a system of one zone.
  CoolingSystem system_;
  sundials::ErrorLog log_;
  std::vector<double> h_next_;  // per zone; 0: let ARKStep estimate the first step
  // A checkpoint of the integrator that solved all zones as one system holds that system's
  // step size alone (or nothing): every zone starts from it.
  double h_restored_ = 0.0;

  // Declared in the order of creation, so that they are freed in reverse.
  sundials::Context ctx_;
  sundials::Vector y_;
  sundials::Matrix matrix_;
  sundials::LinearSolver solver_;
  std::unique_ptr<void, ArkodeFree> arkode_;
};

ArkodeImexIntegrator::ArkodeImexIntegrator(const IntegratorOptions& options,
                                           cooling::CoolingModel& model,
                                           const cooling::CodeUnitScales& scales)
    : EnergyIntegrator(options, model, scales), system_(model, scales, false, stats_.rate_evals) {
  using sundials::check;
  using sundials::made;
  const auto k = static_cast<sunindextype>(system_.block_size());
  y_.reset(made(N_VNew_Serial(k, ctx_), "N_VNew_Serial"));
  N_VConst(1.0, y_.get());
  matrix_.reset(made(SUNDenseMatrix(k, k, ctx_), "SUNDenseMatrix"));
  solver_.reset(made(SUNLinSol_Dense(y_.get(), matrix_.get(), ctx_), "SUNLinSol_Dense"));
  arkode_.reset(
      made(ARKStepCreate(explicit_rhs, implicit_rhs, 0.0, y_.get(), ctx_), "ARKStepCreate"));
  void* mem = arkode_.get();
  check(ARKStepSetUserData(mem, this), "ARKStepSetUserData");
  check(ARKStepSetErrHandlerFn(mem, sundials::ErrorLog::handler, &log_), "ARKStepSetErrHandlerFn");
  check(ARKStepSStolerances(mem, options_.rtol, options_.atol_rel), "ARKStepSStolerances");
  check(ARKStepSetLinearSolver(mem, solver_.get(), matrix_.get()), "ARKStepSetLinearSolver");
  check(ARKStepSetJacFn(mem, jacobian), "ARKStepSetJacFn");
  check(ARKStepSetMaxNumSteps(mem, options_.max_internal_steps), "ARKStepSetMaxNumSteps");
  // ARKODE 5.4's Newton convergence test scales the correction by a convergence-rate estimate
  // that it carries over from the previous stage (its comment says it restarts at 1 on the
  // first iteration; the code does not), so a stage whose first correction is far above the
  // tolerance is accepted after one iteration if the previous stage converged fast. With the
  // trivial stage predictor that is the rule, not the exception: on du/dt = -u/2 - 1/4 at
  // rtol 1e-8 the result was off by 2e-4. crdown = 1 keeps the estimate at 1 between linear
  // solver setups, so that a stage converges only once its correction is below the tolerance.
  check(ARKStepSetNonlinCRDown(mem, 1.0), "ARKStepSetNonlinCRDown");
  // Over long steps the stages start far from their solution (the trivial predictor is the
  // step's start), and the cooling is steep in u (Lambda ~ exp(-118000 K / T) above 1e4 K):
  // with ARKODE's 3 Newton iterations, 80-100% of the steps failed to converge and were
  // redone smaller (isochoric parcels, validation/energy); 5 cut the failures to a few per
  // cent and the rate evaluations by 3-4x, at the same accuracy.
  check(ARKStepSetMaxNonlinIters(mem, 5), "ARKStepSetMaxNonlinIters");
  // Each stage's Newton iterations start from the previous step's interpolant extrapolated to
  // the stage (ARKODE's "maximum order" predictor) rather than from the step's start: on the
  // zones of bench_zone_solve at f = 1, 22 against 28 Newton iterations per step and 6
  // against 16 convergence failures per zone, 15% less time, the same errors.
  check(ARKStepSetPredictorMethod(mem, 1), "ARKStepSetPredictorMethod");
}

void ArkodeImexIntegrator::restore(std::span<const double> state, const SolverStats& stats) {
  h_next_.clear();
  h_restored_ = 0.0;
  if (state.size() == 1)
    h_restored_ = state[0];
  else
    h_next_.assign(state.begin(), state.end());
  stats_ = stats;
}

void ArkodeImexIntegrator::integrate(const EnergyStep& step) {
  if (h_next_.empty()) h_next_.assign(step.u.size(), h_restored_);
  check_state_size(h_next_.size(), step.u.size());
  solve_each_zone(step, [&](std::size_t i, const ZonePlan& plan) { solve_zone(step, i, plan); });
}

void ArkodeImexIntegrator::solve_zone(const EnergyStep& step, std::size_t i, const ZonePlan& plan) {
  using sundials::check;
  void* mem = arkode_.get();
  const double u_n = step.u[i], dt = step.dt_of(i);
  system_.set_zones(step, std::span(&i, 1), dt);
  log_.last.clear();

  double* y = N_VGetArrayPointer(y_.get());
  y[0] = u_n;
  check(ARKStepReInit(mem, explicit_rhs, implicit_rhs, 0.0, y_.get()), "ARKStepReInit");
  check(ARKStepSStolerances(mem, plan.rtol, plan.atol), "ARKStepSStolerances");
  check(ARKStepSetInitStep(mem, first_step(step, i, plan)), "ARKStepSetInitStep");
  check(ARKStepSetStopTime(mem, dt), "ARKStepSetStopTime");
  sunrealtype t_reached = 0.0;
  const int flag = ARKStepEvolve(mem, dt, y_.get(), &t_reached, ARK_NORMAL);
  const long steps = add_counters();
  if (flag < 0)
    throw NumericalError(fmt::format(
        "{}: ARKStep stopped at t^n + {} with u = {}: {}{}{}", describe_zone(step, i, u_n),
        t_reached, y[0], sundials::flag_name(ARKStepGetReturnFlagName(flag)),
        log_.last.empty() ? "" : ": " + log_.last, system_.failure().describe()));
  check(ARKStepGetCurrentStep(mem, &h_next_[i]), "ARKStepGetCurrentStep");
  step.u[i] = positive_result(step, i, u_n, y[0], steps, plan.atol);
}

// The zone's next step size at the end of its last hydro step, but no longer than its heating
// time u^n / ((Gamma - Lambda)/rho) if it is being heated (integrator.hpp, Heating from cold).
// Measured on examples/collapse.toml with uvb = "powerlaw", which failed at step 131 (z = 4.4)
// without it, when all zones were one system: cold gas (u = 0 from the initial conditions)
// that a shock had just warmed to u^n = 3.4e-7 (0.1 K) entered the system, photoheated at
// (Gamma - Lambda)/rho = 7.0e4 (rising as u^-1/2 towards u = 0: the colder, the more
// neutral), a heating time of 4.9e-12, while the step carried over was 3.6e-4. At every step
// ARKODE tried, the first implicit stage's solution lay far above u^n (at the last, h =
// 1.4e-9, 78 times: the stage's explicit part alone carries h/4 of the heating at u^n), where
// the heating's derivative is 690 times smaller than at u^n, where the Newton matrix is
// formed: each iteration closed 3-5% of the gap, 5 did not converge, and after 10 convergence
// failures, each cutting the step by 4, ARKODE gave up at 280 heating times
// (ARK_CONV_FAILURE). The same with cooling.method = "direct", with the table extended down
// to 1e-3 K, and at rtol = atol = 1e-4: not the rate below the table's edge, nor the
// tolerances, but the first step. Within one heating time, the heating falling as u rises,
// each stage's solution lies below u^n + c_i h (Gamma - Lambda)/rho <= 2 u^n (c_i <= 1),
// where the Newton matrix of u^n serves, and error control grows the step from there.
// A zone being cooled starts with at most a tenth of its cooling time u^n / |(Gamma -
// Lambda)/rho|, over which u changes by about a tenth, so that the Newton matrix of u^n serves
// as well; with no step carried over (its first solve), from there instead of ARKODE's own
// estimate. Solved one by one, the zones of bench_zone_solve needed it: zone 501 of its set
// (2e4 K, n_H = 0.08 cm^-3, on the steep side of the hydrogen peak), from ARKODE's estimate
// of the first step, failed as the heated zone above did (ARK_CONV_FAILURE after 10 cuts, at
// h = 2.2e5 against dt = 2.0e11, code units); with the bound every zone of the set converges, with
// a third fewer convergence failures and the same errors. (As one system, the stiffest zone had set
// a short first step for all.)
constexpr double kCoolingTimeShare = 0.1;

double ArkodeImexIntegrator::first_step(const EnergyStep& step, std::size_t i,
                                        const ZonePlan& plan) const {
  const double dt = step.dt_of(i), u_n = step.u[i];
  double h = std::min(h_next_[i], dt);
  if (plan.start_rate < 0.0) {
    const double limit = kCoolingTimeShare * u_n / -plan.start_rate;
    h = h == 0.0 ? std::min(dt, limit) : std::min(h, limit);
  }
  return h == 0.0 ? h : std::min(h, first_step_limit(u_n, plan));
}

// ARKStepReInit zeroes the stepper's counters and the linear solver's are zeroed when it is
// set up again at the first step after it, so after a solve they count that solve alone.
long ArkodeImexIntegrator::add_counters() {
  void* mem = arkode_.get();
  long steps = 0, fe = 0, fi = 0, jac = 0, iters = 0, conv_fails = 0, err_fails = 0;
  ARKStepGetNumSteps(mem, &steps);
  ARKStepGetNumRhsEvals(mem, &fe, &fi);
  ARKStepGetNumJacEvals(mem, &jac);
  ARKStepGetNumNonlinSolvIters(mem, &iters);
  ARKStepGetNumNonlinSolvConvFails(mem, &conv_fails);
  ARKStepGetNumErrTestFails(mem, &err_fails);
  stats_.steps += steps;
  stats_.rhs_evals += fe + fi;
  stats_.jac_evals += jac;
  stats_.nonlinear_iters += iters;
  stats_.nonlinear_conv_fails += conv_fails;
  stats_.error_test_fails += err_fails;
  return steps;
}

int ArkodeImexIntegrator::explicit_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
  return static_cast<ArkodeImexIntegrator*>(self)->system_.explicit_rhs(t, N_VGetArrayPointer(y),
                                                                        N_VGetArrayPointer(ydot));
}

int ArkodeImexIntegrator::implicit_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
  return static_cast<ArkodeImexIntegrator*>(self)->system_.implicit_rhs(t, N_VGetArrayPointer(y),
                                                                        N_VGetArrayPointer(ydot));
}

int ArkodeImexIntegrator::jacobian(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J,
                                   void* self, N_Vector, N_Vector, N_Vector) {
  return static_cast<ArkodeImexIntegrator*>(self)->system_.implicit_jacobian(
      t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(J));
}

}  // namespace

std::unique_ptr<EnergyIntegrator> make_arkode_imex_integrator(
    const IntegratorOptions& options, cooling::CoolingModel& model,
    const cooling::CodeUnitScales& scales) {
  return std::make_unique<ArkodeImexIntegrator>(options, model, scales);
}

}  // namespace onion::energy
