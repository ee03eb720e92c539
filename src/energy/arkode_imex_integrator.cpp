// "arkode-imex": the energy equations (*) (integrator.hpp) of all active zones as one ARKStep
// system over the hydro step: the work w/dt explicit (fe; it does not depend on u), the
// cooling (Gamma - Lambda)/rho implicit (fi; stiff wherever t_cool << dt), Newton iterations
// on the sparse Jacobian of fi, solved by KLU. The system is a ZoneSystem (zone_system.hpp):
// one dense block per zone on the diagonal (zones exchange no energy within the energy step),
// 1x1 today and, with the ionization species of each zone, larger tomorrow; the sparsity
// pattern is built from the blocks. Every block is stored in full even where it is zero, so
// that ARKODE can form I - gamma J in place. Zones with steps of their own (dt_zone) are
// solved as one system per step length, in order of the step length.
//
// The system holds only the zones that the explicit 3(2) step did not advance (integrator.hpp,
// Slow cooling): in a collapse a few of the hundreds of warm zones, which would otherwise pay
// for every other zone's rate evaluations at each stage, and for vector operations over them
// all. One adaptive step size serves the system, set by the zone that changes fastest; the
// next step size of the last hydro step starts the next one (state() for checkpoints), cut
// to the heating time of any zone being heated (first_step). A system is built once for each
// number of solved zones and kept (block timesteps solve a few zones at a time, their number
// changing from call to call; a rebuild, ARKStepCreate and KLU's setup, cost more than the
// solve of a few zones). A kept system restarts with ARKStepReInit, as the one system of a
// run did when its size stayed the same: the same bits.
#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <vector>

#include <numeric>

#include <arkode/arkode_arkstep.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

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
                       const cooling::CodeUnitScales& scales)
      : EnergyIntegrator(options, model, scales), system_(model, scales, true, stats_.rate_evals) {}

  [[nodiscard]] std::vector<double> state() const override {
    return h_next_ > 0.0 ? std::vector<double>{h_next_} : std::vector<double>{};
  }
  void restore(std::span<const double> state, const SolverStats& stats) override {
    if (state.size() > 1)
      throw std::invalid_argument("energy (arkode-imex): state holds one step size");
    h_next_ = state.empty() ? 0.0 : state[0];
    stats_ = stats;
  }
  [[nodiscard]] std::string_view name() const override { return "arkode-imex"; }

 private:
  void integrate(const EnergyStep& step) override;
  void group_by_step_length(const EnergyStep& step);
  // The ARKODE objects of a system of one size.
  struct Solver {
    sundials::Vector y, errors, weights;
    sundials::Matrix matrix;
    sundials::LinearSolver solver;
    std::unique_ptr<void, ArkodeFree> arkode;  // last: it refers to everything else
  };
  std::unique_ptr<Solver> build(std::size_t size);
  // Solves the zones zones_[begin, end), which share the step length dt.
  void solve(const EnergyStep& step, std::size_t begin, std::size_t end, double dt);
  [[nodiscard]] double first_step(const EnergyStep& step, double dt) const;
  [[noreturn]] void fail(const EnergyStep& step, int flag, double t_reached);
  long add_counters();  // returns the steps of the solve

  static int explicit_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self);
  static int implicit_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self);
  static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* self, N_Vector,
                      N_Vector, N_Vector);
  static int error_weights(N_Vector y, N_Vector weights, void* self);

  // The solved zones (indices into the step's arrays) and their plans; those of the system
  // being solved, zones_[begin_, begin_ + system_.zones()), are what the callbacks see.
  std::vector<std::size_t> zones_;
  std::vector<ZonePlan> plans_;
  std::size_t begin_ = 0;
  CoolingSystem system_;
  sundials::ErrorLog log_;
  double h_next_ = 0.0;  // 0: let ARKStep estimate the first step

  // Declared in the order of creation, so that they are freed in reverse.
  sundials::Context ctx_;
  std::map<std::size_t, std::unique_ptr<Solver>> solvers_;  // by the number of zones
  Solver* solver_ = nullptr;                                // the system being solved
};

void ArkodeImexIntegrator::integrate(const EnergyStep& step) {
  zones_.clear();
  plans_.clear();
  for (const std::size_t i : radiating_zones()) {
    const ZonePlan plan = plan_zone(step, i);
    if (plan.explicit_step) {
      step.u[i] = *plan.explicit_step;
    } else {
      zones_.push_back(i);
      plans_.push_back(plan);
    }
  }
  if (!step.dt_zone.empty()) group_by_step_length(step);
  for (std::size_t begin = 0; begin < zones_.size();) {
    const double dt = step.dt_of(zones_[begin]);
    std::size_t end = begin + 1;
    while (end < zones_.size() && step.dt_of(zones_[end]) == dt) ++end;
    solve(step, begin, end, dt);
    begin = end;
  }
}

// Zones of equal step length next to each other, shortest first, each group in zone order.
void ArkodeImexIntegrator::group_by_step_length(const EnergyStep& step) {
  std::vector<std::size_t> order(zones_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return step.dt_of(zones_[a]) < step.dt_of(zones_[b]);
  });
  std::vector<std::size_t> zones(order.size());
  std::vector<ZonePlan> plans(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    zones[k] = zones_[order[k]];
    plans[k] = plans_[order[k]];
  }
  zones_ = std::move(zones);
  plans_ = std::move(plans);
}

std::unique_ptr<ArkodeImexIntegrator::Solver> ArkodeImexIntegrator::build(std::size_t size) {
  using sundials::check;
  using sundials::made;
  auto s = std::make_unique<Solver>();
  const auto n = static_cast<sunindextype>(size);
  s->y.reset(made(N_VNew_Serial(n * static_cast<sunindextype>(system_.block_size()), ctx_),
                  "N_VNew_Serial"));
  N_VConst(1.0, s->y.get());
  s->errors.reset(made(N_VClone(s->y.get()), "N_VClone"));
  s->weights.reset(made(N_VClone(s->y.get()), "N_VClone"));
  const auto k = static_cast<sunindextype>(system_.block_size());
  s->matrix.reset(made(SUNSparseMatrix(n * k, n * k, n * k * k, CSC_MAT, ctx_), "SUNSparseMatrix"));
  s->solver.reset(made(SUNLinSol_KLU(s->y.get(), s->matrix.get(), ctx_), "SUNLinSol_KLU"));
  s->arkode.reset(
      made(ARKStepCreate(explicit_rhs, implicit_rhs, 0.0, s->y.get(), ctx_), "ARKStepCreate"));
  void* mem = s->arkode.get();
  check(ARKStepSetUserData(mem, this), "ARKStepSetUserData");
  check(ARKStepSetErrHandlerFn(mem, sundials::ErrorLog::handler, &log_), "ARKStepSetErrHandlerFn");
  check(ARKStepWFtolerances(mem, error_weights), "ARKStepWFtolerances");
  check(ARKStepSetLinearSolver(mem, s->solver.get(), s->matrix.get()), "ARKStepSetLinearSolver");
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
  return s;
}

void ArkodeImexIntegrator::solve(const EnergyStep& step, std::size_t begin, std::size_t end,
                                 double dt) {
  using sundials::check;
  begin_ = begin;
  const std::span<const std::size_t> zones(zones_.data() + begin, end - begin);
  system_.set_zones(step, zones, dt);
  std::unique_ptr<Solver>& kept = solvers_[zones.size()];
  if (!kept) kept = build(zones.size());
  solver_ = kept.get();
  void* mem = solver_->arkode.get();
  double* y = N_VGetArrayPointer(solver_->y.get());
  for (std::size_t k = 0; k < zones.size(); ++k) y[k] = step.u[zones[k]];
  log_.last.clear();
  check(ARKStepReInit(mem, explicit_rhs, implicit_rhs, 0.0, solver_->y.get()), "ARKStepReInit");
  check(ARKStepSetInitStep(mem, first_step(step, dt)), "ARKStepSetInitStep");
  check(ARKStepSetStopTime(mem, dt), "ARKStepSetStopTime");
  sunrealtype t_reached = 0.0;
  const int flag = ARKStepEvolve(mem, dt, solver_->y.get(), &t_reached, ARK_NORMAL);
  const long steps = add_counters();
  if (flag < 0) fail(step, flag, t_reached);
  check(ARKStepGetCurrentStep(mem, &h_next_), "ARKStepGetCurrentStep");
  for (std::size_t k = 0; k < zones.size(); ++k) {
    const std::size_t i = zones[k];
    step.u[i] = positive_result(step, i, step.u[i], y[k], steps, plans_[begin + k].atol);
  }
}

// The first step: the one that ended the last hydro step (h_next_, fitted to the zones solved
// then), but no longer than the heating time u^n / ((Gamma - Lambda)/rho) of any solved zone
// that is being heated (integrator.hpp, Heating from cold). Measured on examples/collapse.toml
// with uvb = "powerlaw", which failed at step 131 (z = 4.4) without it: cold gas (u = 0 from
// the initial conditions) that a shock had just warmed to u^n = 3.4e-7 (0.1 K) entered the
// system, photoheated at (Gamma - Lambda)/rho = 7.0e4 (rising as u^-1/2 towards u = 0: the
// colder, the more neutral), a heating time of 4.9e-12, while h_next_ was 3.6e-4. At every
// step ARKODE tried, the first implicit stage's solution lay far above u^n (at the last,
// h = 1.4e-9, 78 times: the stage's explicit part alone carries h/4 of the heating at u^n),
// where the heating's derivative is 690 times smaller than at u^n, where the Newton matrix
// is formed: each iteration closed 3-5% of the gap, 5 did not converge, and after 10
// convergence failures, each cutting the step by 4, ARKODE gave up at 280 heating times
// (ARK_CONV_FAILURE). The same with cooling.method = "direct", with the table extended down
// to 1e-3 K, and at rtol = atol = 1e-4: not the rate below the table's edge, nor the
// tolerances, but the first step. Within one heating time, the heating falling as u rises,
// each stage's solution lies below u^n + c_i h (Gamma - Lambda)/rho <= 2 u^n (c_i <= 1),
// where the Newton matrix of u^n serves, and error control grows the step from there (116
// steps for that hydro step; zone 0, the run's first zone to be solved, had met the same a
// few steps before with h_next_ = 0, and ARKODE's own estimate of the first step needed 126).
// Cooling has not needed such a bound: it takes at most the energy there is, so a stage's
// solution stays between 0 and u^n + w, and the cuts after a convergence failure soon find a
// step that converges; heating has no such limit (0.1 K to 1e4 K is a factor 1e5 in u).
// With no heating anywhere (no UV background, no Compton heating below T_CMB) the bound
// never applies, and the steps are those of before, bit for bit.
double ArkodeImexIntegrator::first_step(const EnergyStep& step, double dt) const {
  double h = std::min(h_next_, dt);
  if (h == 0.0) return h;  // h_next_ = 0: ARKODE estimates the first step
  for (std::size_t k = begin_; k < begin_ + system_.zones(); ++k)
    h = std::min(h, first_step_limit(step.u[zones_[k]], plans_[k]));
  return h;
}

// Names the zone where a callback failed, or else the one with the largest weighted local
// error estimate: the zone that the step size could not be made to fit.
void ArkodeImexIntegrator::fail(const EnergyStep& step, int flag, double t_reached) {
  void* mem = solver_->arkode.get();
  const sundials::CallbackFailure& failure = system_.failure();
  const std::size_t n = system_.zones();
  std::size_t k = 0;
  std::string which = "where the right-hand side failed";
  if (failure.failed) {
    while (k + 1 < n && system_.zone_index(k) != failure.zone) ++k;
  } else {
    which = "with the largest weighted local error";
    if (ARKStepGetEstLocalErrors(mem, solver_->errors.get()) == ARK_SUCCESS &&
        ARKStepGetErrWeights(mem, solver_->weights.get()) == ARK_SUCCESS) {
      const double* err = N_VGetArrayPointer(solver_->errors.get());
      const double* weight = N_VGetArrayPointer(solver_->weights.get());
      for (std::size_t j = 1; j < n; ++j)
        if (std::abs(err[j] * weight[j]) > std::abs(err[k] * weight[k])) k = j;
    }
  }
  const std::size_t i = system_.zone_index(k);
  throw NumericalError(fmt::format(
      "{}: ARKStep stopped at t^n + {} with u = {} (the zone {} of {} solved): {}{}{}",
      describe_zone(step, i, step.u[i]), t_reached, N_VGetArrayPointer(solver_->y.get())[k], which,
      n, sundials::flag_name(ARKStepGetReturnFlagName(flag)),
      log_.last.empty() ? "" : ": " + log_.last, failure.describe()));
}

// ARKStepReInit zeroes the stepper's counters and the linear solver's are zeroed when it is
// set up again at the first step after it, so after a solve they count that solve alone.
long ArkodeImexIntegrator::add_counters() {
  void* mem = solver_->arkode.get();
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

// Each zone's own tolerances (integrator.hpp, Tolerances): ARKODE's vector absolute
// tolerance has one relative tolerance for the whole system.
int ArkodeImexIntegrator::error_weights(N_Vector y, N_Vector weights, void* self) {
  const auto& s = *static_cast<ArkodeImexIntegrator*>(self);
  const double* u = N_VGetArrayPointer(y);
  double* w = N_VGetArrayPointer(weights);
  for (std::size_t k = 0; k < s.system_.zones(); ++k) {
    const ZonePlan& plan = s.plans_[s.begin_ + k];
    const double tolerance = plan.rtol * std::abs(u[k]) + plan.atol;
    if (!(tolerance > 0.0)) return -1;
    w[k] = 1.0 / tolerance;
  }
  return 0;
}

int ArkodeImexIntegrator::jacobian(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J,
                                   void* self, N_Vector, N_Vector, N_Vector) {
  auto& s = *static_cast<ArkodeImexIntegrator*>(self);
  block_diagonal_pattern(s.system_.zones(), s.system_.block_size(),
                         SUNSparseMatrix_IndexPointers(J), SUNSparseMatrix_IndexValues(J));
  return s.system_.implicit_jacobian(t, N_VGetArrayPointer(y), SUNSparseMatrix_Data(J));
}

}  // namespace

std::unique_ptr<EnergyIntegrator> make_arkode_imex_integrator(
    const IntegratorOptions& options, cooling::CoolingModel& model,
    const cooling::CodeUnitScales& scales) {
  return std::make_unique<ArkodeImexIntegrator>(options, model, scales);
}

}  // namespace onion::energy
