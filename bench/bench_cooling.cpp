// The cost of one net-rate evaluation (Gamma - Lambda and d/du at given rho and u), as the
// energy integrators will pay it: the direct evaluation (PrimordialGas, the equilibrium and
// T(u) solved at each call) and the table (CoolingTable), without and with a UV background.
//
//   bench_cooling [seconds_per_case [repetitions]]
//
// The points are 4096 pairs (rho, u) drawn once, log-uniform in T from 1e3 to 1e8 K and in
// n_H from 1e-6 to 1e2 cm^-3, evaluated in turn, so that branches and cache behave as over a
// grid of zones; each case runs for about `seconds_per_case` (default 0.2 s), `repetitions`
// times (default 5), and the best repetition is reported in ns per evaluation. Table cases
// are timed through the CoolingModel interface (a virtual call, as an integrator holding any
// model pays it), through the concrete class, and through its batch interface net_rates over
// the whole array (which the step loop's callers use where they evaluate every zone at once).
// Times are the thread's CPU time. Prints JSON on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "onion/cooling/cooling_table.hpp"
#include "onion/cooling/primordial_gas.hpp"
#include "onion/core/constants.hpp"
#include "onion/io/json.hpp"

namespace {

using Clock = std::chrono::steady_clock;

using onion::bench::cpu_seconds;
using namespace onion;
using namespace onion::cooling;

struct Points {
  std::vector<double> rho, u;
};

Points make_points(const PrimordialGas& gas, std::size_t n) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> log_t(3.0, 8.0), log_n(-6.0, 2.0);
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    const double rho =
        std::pow(10.0, log_n(rng)) * cgs::m_p / gas.physics().composition.hydrogen_fraction;
    p.rho.push_back(rho);
    p.u.push_back(gas.specific_energy(rho, std::pow(10.0, log_t(rng))));
  }
  return p;
}

volatile double sink = 0.0;

// Best ns per evaluation of f(rho, u) over the points.
template <class F>
double time_per_eval(F&& f, const Points& p, double seconds, int repetitions) {
  const std::size_t n = p.rho.size();
  // Calibrate: how many sweeps take about `seconds`.
  std::size_t sweeps = 1;
  for (;;) {
    const double t0 = cpu_seconds();
    double s = 0.0;
    for (std::size_t k = 0; k < sweeps; ++k)
      for (std::size_t i = 0; i < n; ++i) s += f(p.rho[i], p.u[i]);
    sink = sink + s;
    const double dt = cpu_seconds() - t0;
    if (dt > 0.1 * seconds || sweeps > (1u << 24)) {
      sweeps = std::max<std::size_t>(
          1, static_cast<std::size_t>(static_cast<double>(sweeps) * seconds / dt));
      break;
    }
    sweeps *= 4;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repetitions; ++r) {
    const double t0 = cpu_seconds();
    double s = 0.0;
    for (std::size_t k = 0; k < sweeps; ++k)
      for (std::size_t i = 0; i < n; ++i) s += f(p.rho[i], p.u[i]);
    sink = sink + s;
    const double dt = cpu_seconds() - t0;
    best = std::min(best, dt * 1e9 / static_cast<double>(sweeps * n));
  }
  return best;
}

PrimordialGas make_gas(UVBackground uvb, bool compton = false) {
  CoolingPhysics physics;
  physics.compton = compton;
  return PrimordialGas(physics, std::move(uvb));
}

// A TREECOOL-like history (as in tests/test_cooling_table.cpp).
UVBackground synthetic_treecool() {
  std::vector<TreecoolRow> rows;
  for (int i = 0; i <= 20; ++i) {
    const double l = 0.05 * i, z = std::pow(10.0, l) - 1.0;
    rows.push_back({l, power_law_photo_rates(std::exp(-std::pow((z - 2.5) / 2.0, 2)),
                                             1.0 + 0.5 * std::sin(z), CrossSections::osterbrock)});
  }
  return UVBackground::table(rows);
}

nlohmann::ordered_json measure_case(const std::string& name, PrimordialGas gas, double z,
                                    double seconds, int repetitions) {
  gas.set_redshift(z);
  const Points points = make_points(gas, 4096);
  Points few = points;  // the direct evaluation is slow: fewer points
  few.rho.resize(256);
  few.u.resize(256);
  nlohmann::ordered_json out;
  out["case"] = name;
  out["z"] = z;
  out["direct_ns"] = time_per_eval([&](double rho, double u) { return gas.net_rate(rho, u).rate; },
                                   few, seconds, repetitions);
  const auto t0 = Clock::now();
  CoolingTable table(gas, TableGrid{});
  table.set_redshift(z);
  out["table_build_seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
  out["table_nodes"] = static_cast<long>(table.nodes_built());
  const CoolingModel& model = table;
  out["table_ns_virtual"] =
      time_per_eval([&](double rho, double u) { return model.net_rate(rho, u).rate; }, points,
                    seconds, repetitions);
  out["table_ns"] = time_per_eval([&](double rho, double u) { return table.net_rate(rho, u).rate; },
                                  points, seconds, repetitions);
  {  // the batch interface, over the whole array at once
    std::vector<NetRate> rates(points.u.size());
    const std::size_t n = points.u.size();
    double best = std::numeric_limits<double>::infinity();
    std::size_t sweeps = std::max<std::size_t>(
        1, static_cast<std::size_t>(seconds * 1e9 / (30.0 * static_cast<double>(n))));
    for (int r = 0; r < repetitions; ++r) {
      const double start = cpu_seconds();
      double s = 0.0;
      for (std::size_t k = 0; k < sweeps; ++k) {
        table.net_rates(points.rho, points.u, rates);
        s += rates[k % n].rate;
      }
      sink = sink + s;
      best = std::min(best, (cpu_seconds() - start) * 1e9 / static_cast<double>(sweeps * n));
    }
    out["table_batch_ns"] = best;
  }
  out["table_temperature_ns"] =
      time_per_eval([&](double rho, double u) { return table.temperature(rho, u); }, points,
                    seconds, repetitions);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const auto budget =
      onion::bench::parse_budget(argc, argv, 0.2, "bench_cooling [seconds_per_case [repetitions]]");
  if (!budget) return 2;
  const auto [seconds, repetitions] = *budget;
  const UVBackground power_law = UVBackground::power_law(1.0, 1.0, 6.0, CrossSections::osterbrock);
  std::vector<nlohmann::ordered_json> cases;
  cases.push_back(
      measure_case("no UV background", make_gas(UVBackground{}), 0.0, seconds, repetitions));
  cases.push_back(measure_case("no UV background, Compton", make_gas(UVBackground{}, true), 3.0,
                               seconds, repetitions));
  cases.push_back(
      measure_case("power law J21 = 1, alpha = 1", make_gas(power_law), 0.0, seconds, repetitions));
  cases.push_back(measure_case("TREECOOL-like table, between two slices",
                               make_gas(synthetic_treecool()), 2.345, seconds, repetitions));

  nlohmann::ordered_json results;
  for (std::size_t i = 0; i < cases.size(); ++i) results[std::to_string(i)] = cases[i];
  nlohmann::ordered_json out = onion::bench::report_head(
      "cooling",
      "ns per net-rate evaluation (Gamma - Lambda and d/du at given rho, u), direct and "
      "tabulated, 4096 points log-uniform in T 1e3-1e8 K and n_H 1e-6-1e2 cm^-3, one core, "
      "thread CPU time, best of repetitions",
      "seconds_per_case", *budget);
  out["results"] = results;
  std::cout << json_text(out) << '\n';
  return 0;
}
