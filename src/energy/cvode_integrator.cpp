// "cvode": each active zone's energy equation (*) (integrator.hpp) integrated over the hydro
// step by CVODE: BDF (the cooling is stiff wherever t_cool << dt), Newton iterations with the
// analytic Jacobian of the zone's block (zone_system.hpp; today 1x1, d/du [(Gamma -
// Lambda)/rho]) solved densely. One CVODE object serves every zone: CVodeReInit restarts it
// from the zone's u^n at t = 0, and CVODE integrates to the stop time, the zone's own dt.
//
// A restart is at first order, so its first step is the one to choose well. Each zone keeps
// the first step that succeeded in its previous hydro step (CVodeGetActualInitStep) as the
// first step of the next (state() for checkpoints); the first step's growth is capped at 10.
// Measured on isochoric parcels of 8-750 hydro steps (rate evaluations): CVODE's own estimate
// of the first step 14894 at 753 steps; the zone's last step size, made for orders up to 5
// and some 100 times too long for order 1, 16395; the last first step 13486; with the cap
// (CVODE's default lets the second step be 1e4 times the first, and it then failed nearly
// every hydro step) 11160, at the same accuracy.
#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "cooling_system.hpp"
#include "onion/core/error.hpp"
#include "onion/energy/integrator.hpp"
#include "sundials_support.hpp"

namespace onion::energy {

namespace {

struct CvodeFree {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

class CvodeIntegrator final : public EnergyIntegrator {
 public:
  CvodeIntegrator(const IntegratorOptions& options, cooling::CoolingModel& model,
                  const cooling::CodeUnitScales& scales);

  void register_zone_arrays(ZoneRegistry& zones) override { zones.add(h_first_); }
  [[nodiscard]] std::vector<double> state() const override { return h_first_; }
  void restore(std::span<const double> state, const SolverStats& stats) override {
    h_first_.assign(state.begin(), state.end());
    stats_ = stats;
  }
  [[nodiscard]] std::string_view name() const override { return "cvode"; }

 private:
  void integrate(const EnergyStep& step) override;
  void solve_zone(const EnergyStep& step, std::size_t i, const ZonePlan& plan);
  [[nodiscard]] double first_step(const EnergyStep& step, std::size_t i,
                                  const ZonePlan& plan) const;
  long add_counters();  // returns the steps of the solve

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self);
  static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* self, N_Vector,
                      N_Vector, N_Vector);

  // What the callbacks see: the zone being solved, as a system of one zone.
  CoolingSystem system_;
  sundials::ErrorLog log_;
  std::vector<double> h_first_;  // per zone; 0: let CVODE estimate the first step

  // Declared in the order of creation, so that they are freed in reverse.
  sundials::Context ctx_;
  sundials::Vector y_;
  sundials::Matrix matrix_;
  sundials::LinearSolver solver_;
  std::unique_ptr<void, CvodeFree> cvode_;
};

CvodeIntegrator::CvodeIntegrator(const IntegratorOptions& options, cooling::CoolingModel& model,
                                 const cooling::CodeUnitScales& scales)
    : EnergyIntegrator(options, model, scales), system_(model, scales, false, stats_.rate_evals) {
  using sundials::check;
  using sundials::made;
  const auto k = static_cast<sunindextype>(system_.block_size());
  y_.reset(made(N_VNew_Serial(k, ctx_), "N_VNew_Serial"));
  N_VConst(1.0, y_.get());
  matrix_.reset(made(SUNDenseMatrix(k, k, ctx_), "SUNDenseMatrix"));
  solver_.reset(made(SUNLinSol_Dense(y_.get(), matrix_.get(), ctx_), "SUNLinSol_Dense"));
  cvode_.reset(made(CVodeCreate(CV_BDF, ctx_), "CVodeCreate"));
  void* mem = cvode_.get();
  check(CVodeInit(mem, rhs, 0.0, y_.get()), "CVodeInit");
  check(CVodeSetUserData(mem, this), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(mem, sundials::ErrorLog::handler, &log_), "CVodeSetErrHandlerFn");
  check(CVodeSStolerances(mem, options_.rtol, options_.atol_rel), "CVodeSStolerances");
  check(CVodeSetLinearSolver(mem, solver_.get(), matrix_.get()), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(mem, jacobian), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem, options_.max_internal_steps), "CVodeSetMaxNumSteps");
  check(CVodeSetEtaMaxFirstStep(mem, 10.0), "CVodeSetEtaMaxFirstStep");
}

void CvodeIntegrator::integrate(const EnergyStep& step) {
  if (h_first_.empty()) h_first_.assign(step.u.size(), 0.0);
  check_state_size(h_first_.size(), step.u.size());
  solve_each_zone(step, [&](std::size_t i, const ZonePlan& plan) { solve_zone(step, i, plan); });
}

void CvodeIntegrator::solve_zone(const EnergyStep& step, std::size_t i, const ZonePlan& plan) {
  using sundials::check;
  void* mem = cvode_.get();
  const double u_n = step.u[i], dt = step.dt_of(i);
  system_.set_zones(step, std::span(&i, 1), dt);
  log_.last.clear();

  double* y = N_VGetArrayPointer(y_.get());
  y[0] = u_n;
  check(CVodeReInit(mem, 0.0, y_.get()), "CVodeReInit");
  check(CVodeSStolerances(mem, plan.rtol, plan.atol), "CVodeSStolerances");
  check(CVodeSetInitStep(mem, first_step(step, i, plan)), "CVodeSetInitStep");
  check(CVodeSetStopTime(mem, dt), "CVodeSetStopTime");
  sunrealtype t_reached = 0.0;
  const int flag = CVode(mem, dt, y_.get(), &t_reached, CV_NORMAL);
  const long steps = add_counters();
  if (flag < 0)
    throw NumericalError(fmt::format(
        "{}: CVODE stopped at t^n + {} with u = {}: {}{}{}", describe_zone(step, i, u_n), t_reached,
        y[0], sundials::flag_name(CVodeGetReturnFlagName(flag)),
        log_.last.empty() ? "" : ": " + log_.last, system_.failure().describe()));
  check(CVodeGetActualInitStep(mem, &h_first_[i]), "CVodeGetActualInitStep");
  step.u[i] = positive_result(step, i, u_n, y[0], steps, plan.atol);
}

// The zone's first step of its last hydro step, no longer than its heating time if it is being
// heated (integrator.hpp, Heating from cold): with the step carried over, CVODE failed as
// arkode-imex did (CV_CONV_FAILURE; tests/test_energy_integrators.cpp, "heating from far below
// equilibrium"); in the power-law UVB collapse it had not, as the cold zones had never been
// solved before (h_first_ = 0: CVODE estimates the first step).
double CvodeIntegrator::first_step(const EnergyStep& step, std::size_t i,
                                   const ZonePlan& plan) const {
  const double h = std::min(h_first_[i], step.dt_of(i));
  return h == 0.0 ? h : std::min(h, first_step_limit(step.u[i], plan));
}

// CVodeReInit zeroes CVODE's counters, and the linear solver's are zeroed when it is set up
// again at the first step after it, so after a solve they count that solve alone.
long CvodeIntegrator::add_counters() {
  void* mem = cvode_.get();
  long steps = 0, rhs = 0, jac = 0, iters = 0, conv_fails = 0, err_fails = 0;
  CVodeGetNumSteps(mem, &steps);
  CVodeGetNumRhsEvals(mem, &rhs);
  CVodeGetNumJacEvals(mem, &jac);
  CVodeGetNumNonlinSolvIters(mem, &iters);
  CVodeGetNumNonlinSolvConvFails(mem, &conv_fails);
  CVodeGetNumErrTestFails(mem, &err_fails);
  stats_.steps += steps;
  stats_.rhs_evals += rhs;
  stats_.jac_evals += jac;
  stats_.nonlinear_iters += iters;
  stats_.nonlinear_conv_fails += conv_fails;
  stats_.error_test_fails += err_fails;
  return steps;
}

int CvodeIntegrator::rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
  return static_cast<CvodeIntegrator*>(self)->system_.rhs(t, N_VGetArrayPointer(y),
                                                          N_VGetArrayPointer(ydot));
}

int CvodeIntegrator::jacobian(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* self,
                              N_Vector, N_Vector, N_Vector) {
  return static_cast<CvodeIntegrator*>(self)->system_.implicit_jacobian(t, N_VGetArrayPointer(y),
                                                                        SUNDenseMatrix_Data(J));
}

}  // namespace

std::unique_ptr<EnergyIntegrator> make_cvode_integrator(const IntegratorOptions& options,
                                                        cooling::CoolingModel& model,
                                                        const cooling::CodeUnitScales& scales) {
  return std::make_unique<CvodeIntegrator>(options, model, scales);
}

}  // namespace onion::energy
