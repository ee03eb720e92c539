// The cost of the stiff energy solve per zone and hydro step, and its accuracy: the harness of
// issue 20. Independent zones at fixed density (rho^n = rho^{n+1}, no work), n_H log-uniform
// in 1e-4..1e2 cm^-3 and T log-uniform in 1e4..1e8 K, primordial gas cooling through the
// default [cooling] model (the table), no UV background; every zone takes one hydro step of
// dt = f times the median cooling time t_cool = rho u / |Gamma - Lambda| of the set, for
// f = 1 and f = 1e-2.
//
//   bench_zone_solve [zones [arkode_zones [repetitions]]]     (default 10000, 1000 and 3)
//
// arkode-imex is measured on the first `arkode_zones` of the set (the same zones in the same
// order: the per-zone figures of the two are then of the same population to within
// sampling; when it solved its zones as one system, whose steps every zone paid for, the full
// set took too long). Each integrator advances all the zones in one call, as the step loop
// does, from the same start each repetition; the first call (in which the solvers have no
// step sizes of an earlier hydro step to start from) is reported apart from the best of the
// later ones. Besides the internal steps and rate evaluations per zone, the solvers' error
// test failures, Newton iterations, Newton convergence failures and Jacobian evaluations. The error
// of zone i is |u_i - u_ref,i| / u_ref,i against cvode at rtol = 1e-12 (and atol_rel = 1e-14),
// whose own error is shown by the same comparison with rtol = 1e-11 (reference_check). Times
// are the thread's CPU time in us per zone. Prints JSON on stdout.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "cooling_zones.hpp"
#include "onion/cooling/cooling_model.hpp"
#include "onion/cooling/cooling_options.hpp"
#include "onion/cooling/primordial_gas.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/units.hpp"
#include "onion/energy/integrator.hpp"
#include "onion/io/json.hpp"

namespace {

using namespace onion;

using onion::bench::cpu_seconds;

// The zones in code units (solar radius and mass, as `onion parcel` uses).
struct ZoneSet {
  std::vector<double> u, rho, work, dm;
  std::vector<double> t_cool;  // code time
};

ZoneSet make_zones(const cooling::CoolingModel& model, const cooling::CodeUnitScales& scales,
                   std::size_t n) {
  const onion::bench::CoolingZones c = onion::bench::cooling_zones(model, n);
  ZoneSet z;
  for (std::size_t i = 0; i < n; ++i) {
    z.rho.push_back(c.rho[i] / scales.density);
    z.u.push_back(c.u[i] / scales.specific_energy);
    z.t_cool.push_back(c.t_cool[i] / (scales.specific_energy * scales.density / scales.rate));
  }
  z.work.assign(n, 0.0);
  z.dm.assign(n, 1.0);
  return z;
}

ZoneSet first(const ZoneSet& z, std::size_t n) {
  const auto head = [n](const std::vector<double>& v) {
    return std::vector<double>(v.begin(), v.begin() + static_cast<long>(n));
  };
  return {head(z.u), head(z.rho), head(z.work), head(z.dm), head(z.t_cool)};
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Outcome {
  std::vector<double> u;
  double first_us = 0.0, best_us = std::numeric_limits<double>::infinity();
  energy::SolverStats stats;  // of one call
};

Outcome solve(const std::string& name, double rtol, double atol_rel, const ZoneSet& z, double dt,
              cooling::CoolingModel& model, const cooling::CodeUnitScales& scales,
              int repetitions) {
  energy::IntegratorOptions options;
  options.name = name;
  options.rtol = rtol;
  options.atol_rel = atol_rel;
  options.max_internal_steps = 1000000;
  auto integrator = energy::make_energy_integrator(options, model, scales);
  const double n = static_cast<double>(z.u.size());
  Outcome out;
  for (int r = 0; r <= repetitions; ++r) {
    std::vector<double> u = z.u;
    energy::EnergyStep step;
    step.dt = dt;
    step.u = u;
    step.rho_old = z.rho;
    step.rho_new = z.rho;
    step.work = z.work;
    step.dm = z.dm;
    const energy::SolverStats before = integrator->stats();
    const double t0 = cpu_seconds();
    integrator->advance(step);
    const double us = (cpu_seconds() - t0) * 1e6 / n;
    if (r == 0) {
      out.first_us = us;
    } else {
      out.best_us = std::min(out.best_us, us);
    }
    const auto now = integrator->stats().named();
    const auto then = before.named();
    std::array<long, energy::SolverStats::count> delta{};
    for (std::size_t k = 0; k < delta.size(); ++k) delta[k] = now[k].second - then[k].second;
    out.stats = energy::SolverStats::from_values(delta);
    out.u = std::move(u);
  }
  return out;
}

nlohmann::ordered_json errors(const std::vector<double>& u, const std::vector<double>& ref) {
  std::vector<double> e(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) e[i] = std::abs(u[i] - ref[i]) / ref[i];
  std::sort(e.begin(), e.end());
  nlohmann::ordered_json out;
  out["median"] = e[e.size() / 2];
  out["p90"] = e[e.size() * 9 / 10];
  out["max"] = e.back();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const long zones = argc > 1 ? std::atol(argv[1]) : 10000;
  const long arkode_zones = argc > 2 ? std::atol(argv[2]) : 1000;
  const int repetitions = argc > 3 ? std::atoi(argv[3]) : 3;
  if (zones < 2 || arkode_zones < 2 || arkode_zones > zones || repetitions < 1) {
    std::cerr << "usage: bench_zone_solve [zones [arkode_zones [repetitions]]]\n";
    return 2;
  }
  const Units units{cgs::R_sun, cgs::M_sun};
  const auto scales = cooling::CodeUnitScales::from(units);
  auto model = cooling::make_cooling_model(CoolingOptions{}, 5.0 / 3.0);
  const ZoneSet z = make_zones(*model, scales, static_cast<std::size_t>(zones));
  const double t_med = median(z.t_cool);

  nlohmann::ordered_json out;
  out["benchmark"] = "zone_solve";
  out["description"] =
      "us per zone per hydro step of the stiff energy integrators on independent zones at fixed "
      "density (n_H 1e-4..1e2 cm^-3, T 1e4..1e8 K, log-uniform), dt = f x median t_cool; "
      "error |u - u_ref| / u_ref against cvode at rtol 1e-12; thread CPU time";
  out["zones"] = zones;
  out["arkode_zones"] = arkode_zones;
  out["repetitions"] = repetitions;
  out["build"] = onion::bench::build_info();
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const double f : {1.0, 1e-2}) {
    const double dt = f * t_med;
    const Outcome ref = solve("cvode", 1e-12, 1e-14, z, dt, *model, scales, 1);
    const Outcome check = solve("cvode", 1e-11, 1e-13, z, dt, *model, scales, 1);
    nlohmann::ordered_json row;
    row["f"] = f;
    row["reference_check"] = errors(check.u, ref.u);
    for (const std::string name : {"cvode", "arkode-imex"}) {
      const std::size_t n_zones = static_cast<std::size_t>(name == "cvode" ? zones : arkode_zones);
      const ZoneSet some = first(z, n_zones);
      const Outcome o = solve(name, 1e-6, 1e-8, some, dt, *model, scales, repetitions);
      nlohmann::ordered_json r;
      r["integrator"] = name;
      r["zones"] = n_zones;
      r["us_per_zone_first_call"] = o.first_us;
      r["us_per_zone"] = o.best_us;
      r["error"] = errors(o.u, ref.u);
      const double n = static_cast<double>(n_zones);
      r["explicit_fraction"] = static_cast<double>(o.stats.explicit_zones) / n;
      r["internal_steps_per_zone"] = static_cast<double>(o.stats.steps) / n;
      r["rate_evals_per_zone"] = static_cast<double>(o.stats.rate_evals) / n;
      r["error_test_fails_per_zone"] = static_cast<double>(o.stats.error_test_fails) / n;
      r["newton_iters_per_zone"] = static_cast<double>(o.stats.nonlinear_iters) / n;
      r["newton_conv_fails_per_zone"] = static_cast<double>(o.stats.nonlinear_conv_fails) / n;
      r["jacobians_per_zone"] = static_cast<double>(o.stats.jac_evals) / n;
      row[name] = r;
    }
    results.push_back(row);
  }
  out["results"] = results;
  std::cout << json_text(out) << '\n';
  return 0;
}
