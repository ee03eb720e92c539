#pragma once
// The zones of the stiff-solve benchmarks (bench_zone_solve, bench_zone_steps): n_H
// log-uniform in 1e-4..1e2 cm^-3 and T in 1e4..1e8 K from one fixed seed, primordial gas through
// `model`, the zones that heat left out (issue 20's set).
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "onion/cooling/cooling_model.hpp"
#include "onion/cooling/primordial_gas.hpp"
#include "onion/core/constants.hpp"

namespace onion::bench {

struct CoolingZones {
  std::vector<double> rho, u, t_cool;  // g cm^-3, erg g^-1, s
};

inline CoolingZones cooling_zones(const cooling::CoolingModel& model, std::size_t n) {
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> log_n(-4.0, 2.0), log_t(4.0, 8.0);
  const double x_h = cooling::CoolingPhysics{}.composition.hydrogen_fraction;
  CoolingZones z;
  while (z.u.size() < n) {
    const double rho = std::pow(10.0, log_n(rng)) * cgs::m_p / x_h;
    const double t = std::pow(10.0, log_t(rng));
    // u(T) at this density: bisect the model's temperature in log u.
    double lo = std::log(1e8), hi = std::log(1e18);
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (model.temperature(rho, std::exp(mid)) < t ? lo : hi) = mid;
    }
    const double u = std::exp(0.5 * (lo + hi));
    const double net = model.net_rate(rho, u).rate;  // erg cm^-3 s^-1
    if (!(net < 0.0)) continue;                      // only zones that cool
    z.rho.push_back(rho);
    z.u.push_back(u);
    z.t_cool.push_back(rho * u / -net);
  }
  return z;
}

}  // namespace onion::bench
