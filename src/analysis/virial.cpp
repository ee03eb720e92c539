#include "onion/analysis/virial.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "onion/core/constants.hpp"

namespace onion::analysis {

std::optional<VirialSphere> virial_sphere(const State& state, double density) {
  // (r, mass inside r) at every gas edge and dark shell: the edges' m and the shells' m_int
  // count the core and everything inside them.
  std::vector<std::pair<double, double>> enclosed;
  const GasState& gas = state.gas;
  for (std::size_t e = 0; e < gas.edges(); ++e)
    if (gas.r[e] > 0.0) enclosed.emplace_back(gas.r[e], gas.m[e]);
  const DarkShells& dark = state.dark;
  for (std::size_t j = 0; j < dark.size(); ++j)
    if (dark.r[j] > 0.0) enclosed.emplace_back(dark.r[j], dark.m_int[j]);
  if (enclosed.size() < 2) return std::nullopt;
  std::sort(enclosed.begin(), enclosed.end());
  const auto mean_density = [](const std::pair<double, double>& p) {
    return p.second / (4.0 / 3.0 * pi * p.first * p.first * p.first);
  };
  // From the outside in, the first radius inside which the mean density reaches `density`.
  std::size_t k = enclosed.size() - 1;
  if (mean_density(enclosed[k]) >= density) return std::nullopt;
  while (k > 0 && mean_density(enclosed[k - 1]) < density) --k;
  if (k == 0) return std::nullopt;
  // Between it and the next one out, ln rhobar linear in ln r.
  const auto& [r0, m0] = enclosed[k - 1];
  const auto& [r1, m1] = enclosed[k];
  const double l0 = std::log(mean_density(enclosed[k - 1])),
               l1 = std::log(mean_density(enclosed[k]));
  const double s = (std::log(density) - l0) / (l1 - l0);
  VirialSphere v;
  v.r = r0 * std::pow(r1 / r0, s);
  v.m = 4.0 / 3.0 * pi * density * v.r * v.r * v.r;
  v.v_c = std::sqrt(v.m / v.r);
  return v;
}

}  // namespace onion::analysis
