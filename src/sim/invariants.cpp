#include "onion/sim/invariants.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "onion/core/error.hpp"
#include "onion/core/multiversion.hpp"

namespace onion {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// Whether every invariant holds, as one branch-free pass that vectorises: the check runs after
// every step, and the search for the first offending shell, with its early exits, does not
// vectorise. |x| < inf is isfinite(x) (false for NaN too); rho > 0 and finite is
// 0 < rho < inf, u >= 0 and finite is 0 <= u < inf; `&`, not `&&`, so that there is no branch.
// The outcome is a flag in a double, set by a select: gcc 12 vectorises that reduction for the
// SSE2 baseline as well (lane-wise, with a max at the end); it does not vectorise a bool or
// integer one there, and would add a count lane by lane, in order.
ONION_MULTIVERSION
bool all_hold(const double* __restrict r, const double* __restrict v, const double* __restrict rho,
              const double* __restrict u, std::size_t zones) {
  double failed = 0.0;  // a constant start, or gcc falls back to a slow form of the reduction
  for (std::size_t i = 0; i < zones; ++i) {
    const bool holds = (std::abs(r[i + 1]) < inf) & (std::abs(v[i + 1]) < inf) & (r[i + 1] > r[i]) &
                       (rho[i] > 0.0) & (rho[i] < inf) & (u[i] >= 0.0) & (u[i] < inf);
    failed = holds ? failed : 1.0;
  }
  return failed == 0.0 && std::abs(r[0]) < inf && std::abs(v[0]) < inf;
}

}  // namespace

void check_gas_invariants(const State& state) {
  const GasState& gas = state.gas;
  if (gas.edges() > 0 &&
      all_hold(gas.r.data(), gas.v.data(), gas.rho.data(), gas.u.data(), gas.zones()))
    return;
  // Something is wrong: find the first offending edge, then zone, and say what.
  auto fail = [&](const std::string& what) {
    throw NumericalError(fmt::format("step {}, t = {:.10g}: {}", state.step, state.t, what));
  };
  for (std::size_t i = 0; i < gas.edges(); ++i) {
    if (!std::isfinite(gas.r[i]) || !std::isfinite(gas.v[i]))
      fail(fmt::format("edge {}: r = {}, v = {} (must be finite)", i, gas.r[i], gas.v[i]));
  }
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    if (!(gas.r[i + 1] > gas.r[i]))
      fail(fmt::format("gas shells {} and {} crossed: r = {:.10g} and {:.10g}", i, i + 1, gas.r[i],
                       gas.r[i + 1]));
    if (!(gas.rho[i] > 0.0) || !std::isfinite(gas.rho[i]))
      fail(fmt::format("zone {}: rho = {} (must be positive and finite)", i, gas.rho[i]));
    if (!(gas.u[i] >= 0.0) || !std::isfinite(gas.u[i]))
      fail(fmt::format("zone {}: u = {} (must be non-negative and finite)", i, gas.u[i]));
  }
}

void check_dark_invariants(const State& state) {
  const DarkShells& dark = state.dark;
  // One branch-free pass (as all_hold above) before looking for the culprit.
  double failed = 0.0;
  for (std::size_t j = 0; j < dark.size(); ++j) {
    const bool holds = (dark.r[j] >= 0.0) & (dark.r[j] < inf) & (std::abs(dark.v[j]) < inf);
    failed = holds ? failed : 1.0;
  }
  if (failed == 0.0) return;
  for (std::size_t j = 0; j < dark.size(); ++j)
    if (!(dark.r[j] >= 0.0 && dark.r[j] < inf && std::abs(dark.v[j]) < inf))
      throw NumericalError(
          fmt::format("step {}, t = {:.10g}: dark shell {}: r = {}, v = {} (must be "
                      "finite, r >= 0)",
                      state.step, state.t, dark.id[j], dark.r[j], dark.v[j]));
}

}  // namespace onion
