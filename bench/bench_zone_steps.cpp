// Where CVODE's internal steps go on the zones of bench_zone_solve (issue 20): the same zones,
// dt, tolerances (rtol_i, atol_i) and explicit 3(2) trial as the cvode integrator, each solved
// zone integrated by a CVODE of its own set-up one internal step at a time (CV_ONE_STEP), so
// that the order of every step can be read, against a reference at rtol 1e-12 with the same
// cooling model. A second pass starts each zone from the first step of the first, as the
// integrator does from one hydro step to the next; a third, in CV_NORMAL, is timed. The
// options change one thing at a time, to test what the internal steps depend on:
//
//   bench_zone_steps [key=value ...]
//     n=10000 f=1             zones, and dt = f x their median cooling time
//     model=table|direct ppd=50   the cooling model (direct: the equilibrium at every call,
//                             smooth; table: nodes per decade of u)
//     var=u|lnu               the unknown (ln u: tolerance rtol_i + atol_i / u on it)
//     maxord=5 rtol=1e-6 atol=1e-8 dq=0 (1: difference-quotient Jacobian) maxnl=3
//     nlscoef=0.1 eta=10 (CVodeSetEtaMaxFirstStep) etamax=10 fxmin=0 fxmax=1.5
//     (CVodeSetEtaFixedStepBounds) plain=0 (1: rtol and atol_rel without phi_i)
//     trace=I                 one line per internal step of zone I in zone_steps_trace.txt:
//                             t/dt, h/dt, order, error test failures so far, u; trace=-2:
//                             one line per solved zone in zone_steps_zones.txt (index,
//                             steps, error test failures, u^n, u_ref, dt/t_cool, rho)
//
// Prints, per solved zone: internal steps, error test failures, Newton convergence failures
// and iterations, order drops, rate evaluations, the share of steps at each order, the error
// against the reference, the steps by decade of dt / t_cool and by number of table cells
// the zone crosses. Not a CTest test.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "onion/cooling/cooling_model.hpp"
#include "onion/cooling/cooling_options.hpp"
#include "onion/cooling/primordial_gas.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/units.hpp"

#include "bench_common.hpp"
#include "cooling_zones.hpp"

namespace {

using namespace onion;

struct Variant {
  std::string var = "u";  // u | lnu
  int maxord = 5;
  double rtol = 1e-6, atol_rel = 1e-8;
  bool dq = false;
  int maxnl = 3;
  double eta_first = 10.0;
  bool plain_tol = false;  // rtol without phi
  double nlscoef = 0.1;
  double fxmin = 0.0, fxmax = 1.5, etamax = 10.0;
};

struct Problem {
  const cooling::CoolingModel* model;
  double rho;
  long evals = 0;
  double k(double u, double* dk) {
    ++evals;
    if (u <= 0.0) {
      if (dk) *dk = 0.0;
      return 0.0;
    }
    const auto r = model->net_rate(rho, u);
    if (dk) *dk = r.d_rate_du / rho;
    return r.rate / rho;
  }
};

struct Solver {
  SUNContext ctx;
  N_Vector y, w;
  SUNMatrix A;
  SUNLinearSolver LS;
  void* mem;
  Variant v;
  Problem* p = nullptr;
  double rtol_i = 0, atol_i = 0;
};

int rhs_u(double, N_Vector y, N_Vector f, void* d) {
  auto* s = static_cast<Solver*>(d);
  NV_Ith_S(f, 0) = s->p->k(NV_Ith_S(y, 0), nullptr);
  return 0;
}
int jac_u(double, N_Vector y, N_Vector, SUNMatrix J, void* d, N_Vector, N_Vector, N_Vector) {
  auto* s = static_cast<Solver*>(d);
  double dk;
  s->p->k(NV_Ith_S(y, 0), &dk);
  SM_ELEMENT_D(J, 0, 0) = dk;
  return 0;
}
int rhs_ln(double, N_Vector y, N_Vector f, void* d) {
  auto* s = static_cast<Solver*>(d);
  const double u = std::exp(NV_Ith_S(y, 0));
  NV_Ith_S(f, 0) = s->p->k(u, nullptr) / u;
  return 0;
}
int jac_ln(double, N_Vector y, N_Vector, SUNMatrix J, void* d, N_Vector, N_Vector, N_Vector) {
  auto* s = static_cast<Solver*>(d);
  const double u = std::exp(NV_Ith_S(y, 0));
  double dk;
  const double k = s->p->k(u, &dk);
  SM_ELEMENT_D(J, 0, 0) = dk - k / u;
  return 0;
}
// tolerance in u: rtol_i u + atol_i; in ln u: rtol_i + atol_i / u
int ewt_ln(N_Vector y, N_Vector w, void* d) {
  auto* s = static_cast<Solver*>(d);
  const double u = std::exp(NV_Ith_S(y, 0));
  NV_Ith_S(w, 0) = 1.0 / (s->rtol_i + s->atol_i / u);
  return 0;
}

void make(Solver& s, const Variant& v) {
  s.v = v;
  SUNContext_Create(nullptr, &s.ctx);
  s.y = N_VNew_Serial(1, s.ctx);
  N_VConst(1.0, s.y);
  s.A = SUNDenseMatrix(1, 1, s.ctx);
  s.LS = SUNLinSol_Dense(s.y, s.A, s.ctx);
  s.mem = CVodeCreate(CV_BDF, s.ctx);
  CVodeInit(s.mem, v.var == "lnu" ? rhs_ln : rhs_u, 0.0, s.y);
  CVodeSetUserData(s.mem, &s);
  CVodeSStolerances(s.mem, v.rtol, v.atol_rel);
  CVodeSetLinearSolver(s.mem, s.LS, s.A);
  if (!v.dq) CVodeSetJacFn(s.mem, v.var == "lnu" ? jac_ln : jac_u);
  CVodeSetMaxNumSteps(s.mem, 1000000);
  CVodeSetEtaMaxFirstStep(s.mem, v.eta_first);
  CVodeSetMaxOrd(s.mem, v.maxord);
  CVodeSetMaxNonlinIters(s.mem, v.maxnl);
  CVodeSetNonlinConvCoef(s.mem, v.nlscoef);
  CVodeSetEtaFixedStepBounds(s.mem, v.fxmin, v.fxmax);
  CVodeSetEtaMax(s.mem, v.etamax);
}

struct ZoneResult {
  double u = 0;
  long steps = 0, etf = 0, ncf = 0, evals = 0, drops = 0, nni = 0;
  int qmax = 0;
  double h0 = 0;
  std::vector<int> q_hist;
};

// The solver from u0 for a zone over dt, at the tolerances and first step given.
void restart(Solver& s, Problem& p, double u0, double dt, double rtol_i, double atol_i, double h0) {
  s.p = &p;
  s.rtol_i = rtol_i;
  s.atol_i = atol_i;
  NV_Ith_S(s.y, 0) = s.v.var == "lnu" ? std::log(u0) : u0;
  CVodeReInit(s.mem, 0.0, s.y);
  if (s.v.var == "lnu")
    CVodeWFtolerances(s.mem, ewt_ln);
  else
    CVodeSStolerances(s.mem, rtol_i, atol_i);
  CVodeSetInitStep(s.mem, h0);
  CVodeSetStopTime(s.mem, dt);
}

// u from the solver's unknown (u or ln u).
double energy_of(const Solver& s) {
  return s.v.var == "lnu" ? std::exp(NV_Ith_S(s.y, 0)) : NV_Ith_S(s.y, 0);
}

// solve one zone over dt; one-step mode if `trace`
ZoneResult solve(Solver& s, Problem& p, double u0, double dt, double rtol_i, double atol_i,
                 double h0, FILE* trace) {
  p.evals = 0;
  restart(s, p, u0, dt, rtol_i, atol_i, h0);
  ZoneResult r;
  double t = 0;
  int qprev = 1;
  r.q_hist.assign(6, 0);
  while (t < dt) {
    const int flag = CVode(s.mem, dt, s.y, &t, CV_ONE_STEP);
    if (flag < 0) {
      std::fprintf(stderr, "fail %d\n", flag);
      break;
    }
    int q;
    CVodeGetLastOrder(s.mem, &q);
    r.q_hist[q]++;
    if (q < qprev) r.drops++;
    qprev = q;
    r.qmax = std::max(r.qmax, q);
    if (trace) {
      double h;
      CVodeGetLastStep(s.mem, &h);
      long etf;
      CVodeGetNumErrTestFails(s.mem, &etf);
      const double u = energy_of(s);
      std::fprintf(trace, "%.6e %.6e %d %ld %.10e\n", t / dt, h / dt, q, etf, u);
    }
  }
  CVodeGetNumSteps(s.mem, &r.steps);
  CVodeGetNumErrTestFails(s.mem, &r.etf);
  CVodeGetNumNonlinSolvConvFails(s.mem, &r.ncf);
  CVodeGetNumNonlinSolvIters(s.mem, &r.nni);
  CVodeGetActualInitStep(s.mem, &r.h0);
  r.evals = p.evals;
  r.u = energy_of(s);
  return r;
}

double timed_solve(Solver& s, Problem& p, double u0, double dt, double rtol_i, double atol_i,
                   double h0, double* u_out) {
  restart(s, p, u0, dt, rtol_i, atol_i, h0);
  double t;
  CVode(s.mem, dt, s.y, &t, CV_NORMAL);
  *u_out = energy_of(s);
  double h;
  CVodeGetActualInitStep(s.mem, &h);
  return h;
}

struct Plan {
  bool expl = false;
  double u3 = 0, rtol = 0, atol = 0;
};

Plan plan(Problem& p, double u0, double dt, double rtol, double atol_rel, bool plain) {
  const double min_rtol = 100 * 2.220446049250313e-16;
  Plan pl;
  auto tol = [&](double u_end, double ka, double kb) {
    const double change = dt * std::max(std::abs(ka), std::abs(kb));
    const double phi = plain ? 1.0 : std::min(1.0, change / std::min(u0, u_end));
    pl.rtol = std::max(rtol * phi, min_rtol);
    pl.atol = atol_rel * u0 * phi;
  };
  double d1;
  const double k1 = p.k(u0, &d1);
  auto solve_ = [&]() {
    tol(u0, k1, p.k(u0, nullptr));
    return pl;
  };
  if (!(dt * std::abs(d1) <= 0.25)) return solve_();
  const double k2 = p.k(u0 + 0.5 * dt * k1, nullptr);
  const double k3 = p.k(u0 + 0.75 * dt * k2, nullptr);
  const double u3 = u0 + dt * (2.0 / 9 * k1 + 1.0 / 3 * k2 + 4.0 / 9 * k3);
  if (!(u3 > 0)) return solve_();
  double d4;
  const double k4 = p.k(u3, &d4);
  if (!(dt * std::abs(d4) <= 0.25)) return solve_();
  tol(u3, k1, k4);
  const double err = dt * (-5.0 / 72 * k1 + 1.0 / 12 * k2 + 1.0 / 9 * k3 - 1.0 / 8 * k4);
  if (!(std::abs(err) <= pl.rtol * std::min(u0, u3) + pl.atol)) return solve_();
  pl.expl = true;
  pl.u3 = u3;
  return pl;
}

double med(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
double pct(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace onion;
  // args: key=value ...
  Variant v;
  std::size_t n = 10000;
  double f = 1.0;
  std::string model_name = "table";
  double ppd = 50;
  long trace_zone = -1;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto eq = a.find('=');
    std::string k = a.substr(0, eq), val = a.substr(eq + 1);
    if (k == "n")
      n = std::stoul(val);
    else if (k == "f")
      f = std::stod(val);
    else if (k == "var")
      v.var = val;
    else if (k == "maxord")
      v.maxord = std::stoi(val);
    else if (k == "rtol")
      v.rtol = std::stod(val);
    else if (k == "atol")
      v.atol_rel = std::stod(val);
    else if (k == "dq")
      v.dq = val == "1";
    else if (k == "maxnl")
      v.maxnl = std::stoi(val);
    else if (k == "eta")
      v.eta_first = std::stod(val);
    else if (k == "plain")
      v.plain_tol = val == "1";
    else if (k == "nlscoef")
      v.nlscoef = std::stod(val);
    else if (k == "model")
      model_name = val;
    else if (k == "fxmin")
      v.fxmin = std::stod(val);
    else if (k == "fxmax")
      v.fxmax = std::stod(val);
    else if (k == "etamax")
      v.etamax = std::stod(val);
    else if (k == "ppd")
      ppd = std::stod(val);
    else if (k == "trace")
      trace_zone = std::stol(val);
    else {
      std::fprintf(stderr, "unknown %s\n", k.c_str());
      return 2;
    }
  }
  CoolingOptions table_opts;
  auto table = cooling::make_cooling_model(table_opts, 5.0 / 3.0);
  const bench::CoolingZones z = bench::cooling_zones(*table, n);
  const double t_med = med(z.t_cool);
  const double dt = f * t_med;
  CoolingOptions opts;
  opts.table_points_per_dex = ppd;
  if (model_name == "direct") opts.method = CoolingMethod::direct;
  auto model = cooling::make_cooling_model(opts, 5.0 / 3.0);
  const double dx = std::log(10.0) / ppd;

  // reference (with this model)
  Variant vr;
  vr.rtol = 1e-12;
  vr.atol_rel = 1e-14;
  Solver sr;
  make(sr, vr);
  Solver s;
  make(s, v);
  std::vector<double> err, steps_all, steps_solved, etf, ncf, drops, evals, cells, nni;
  std::vector<std::array<double, 2>> cells_steps;
  std::map<int, std::vector<double>> by_bucket;  // log10(dt/tcool) bucket -> steps
  std::array<double, 6> qh{};
  std::vector<double> h0(n, 0.0);
  std::vector<Plan> plans(n);
  std::vector<double> uref(n);
  long n_expl = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Problem p{model.get(), z.rho[i]};
    plans[i] = plan(p, z.u[i], dt, v.rtol, v.atol_rel, v.plain_tol);
    Problem pr{model.get(), z.rho[i]};
    const Plan plr = plan(pr, z.u[i], dt, 1e-12, 1e-14, false);
    if (plr.expl) {
      uref[i] = plr.u3;
    } else {
      double h = 0;
      h = timed_solve(sr, pr, z.u[i], dt, plr.rtol, plr.atol, 0.0, &uref[i]);
      (void)h;
    }
  }
  FILE* zlog = trace_zone == -2 ? std::fopen("zone_steps_zones.txt", "w") : nullptr;
  // pass 1 for first steps, pass 2 measured
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < n; ++i) {
      Problem p{model.get(), z.rho[i]};
      const Plan& pl = plans[i];
      if (pl.expl) {
        if (pass == 1) {
          ++n_expl;
          steps_all.push_back(1);
          err.push_back(std::abs(pl.u3 - uref[i]) / uref[i]);
        }
        continue;
      }
      FILE* tr = nullptr;
      if (pass == 1 && long(i) == trace_zone) tr = std::fopen("zone_steps_trace.txt", "w");
      const double hfirst = h0[i] == 0 ? 0 : std::min(h0[i], dt);
      const ZoneResult r = solve(s, p, z.u[i], dt, pl.rtol, pl.atol, hfirst, tr);
      if (tr) std::fclose(tr);
      h0[i] = r.h0;
      if (pass == 0) continue;
      if (zlog)
        std::fprintf(zlog, "%zu %ld %ld %.4e %.4e %.4e %.4e\n", i, r.steps, r.etf, z.u[i], uref[i],
                     dt / z.t_cool[i], z.rho[i]);
      const double u = r.u > 0 ? r.u : pl.atol;
      err.push_back(std::abs(u - uref[i]) / uref[i]);
      steps_all.push_back(double(r.steps));
      steps_solved.push_back(double(r.steps));
      etf.push_back(double(r.etf));
      ncf.push_back(double(r.ncf));
      nni.push_back(double(r.nni));
      drops.push_back(double(r.drops));
      evals.push_back(double(r.evals));
      const double c = std::abs(std::log(uref[i] / z.u[i])) / dx;
      cells.push_back(c);
      for (int q = 1; q <= 5; ++q) qh[q] += r.q_hist[q];
      const int b = int(std::floor(std::log10(dt / z.t_cool[i])));
      by_bucket[b].push_back(double(r.steps));
      cells_steps.push_back({c, double(r.steps)});
    }
  }
  // timing: pass 3 in normal mode over solved zones
  double t0 = bench::cpu_seconds();
  long solved = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (plans[i].expl) continue;
    Problem p{model.get(), z.rho[i]};
    double u;
    h0[i] = timed_solve(s, p, z.u[i], dt, plans[i].rtol, plans[i].atol, std::min(h0[i], dt), &u);
    ++solved;
  }
  const double us = (bench::cpu_seconds() - t0) * 1e6 / double(n);
  auto mean = [](const std::vector<double>& x) {
    double sum = 0;
    for (double a : x) sum += a;
    return x.empty() ? std::nan("") : sum / double(x.size());
  };
  std::printf(
      "f=%g model=%s ppd=%g var=%s maxord=%d rtol=%g dq=%d maxnl=%d plain=%d  solved=%ld/%zu\n", f,
      model_name.c_str(), ppd, v.var.c_str(), v.maxord, v.rtol, v.dq, v.maxnl, v.plain_tol, solved,
      n);
  std::printf("  steps/zone(all) %.1f  solved: mean %.1f p50 %.0f p90 %.0f max %.0f\n",
              mean(steps_all), mean(steps_solved), med(steps_solved), pct(steps_solved, 0.9),
              pct(steps_solved, 1.0));
  std::printf("  per solved zone: etf %.1f ncf %.2f nni %.1f orderdrops %.1f evals %.1f\n",
              mean(etf), mean(ncf), mean(nni), mean(drops), mean(evals));
  double qt = 0;
  for (double a : qh) qt += a;
  std::printf("  order share q1..5: %.2f %.2f %.2f %.2f %.2f\n", qh[1] / qt, qh[2] / qt, qh[3] / qt,
              qh[4] / qt, qh[5] / qt);
  std::printf("  error median %.2e p90 %.2e max %.2e   solve us/zone (all zones) %.1f\n", med(err),
              pct(err, 0.9), pct(err, 1.0), us);
  std::printf("  steps by dt/tcool decade:");
  for (auto& [b, x] : by_bucket) std::printf("  [1e%d: n=%zu mean %.0f]", b, x.size(), mean(x));
  std::printf("\n");
  // steps vs cells crossed
  std::sort(cells_steps.begin(), cells_steps.end());
  std::printf("  steps vs cells crossed:");
  const std::size_t m = cells_steps.size();
  for (int k = 0; k < 5; ++k) {
    const std::size_t a = m * k / 5, b = m * (k + 1) / 5;
    double c = 0, st = 0;
    for (std::size_t j = a; j < b; ++j) c += cells_steps[j][0], st += cells_steps[j][1];
    std::printf("  [cells %.0f: steps %.0f]", c / double(b - a), st / double(b - a));
  }
  std::printf("\n");
  return 0;
}
