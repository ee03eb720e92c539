#include "onion/energy/rate_memo.hpp"

#include <limits>
#include <stdexcept>

namespace onion::energy {

std::span<const double> RateMemo::rates(const cooling::CoolingModel& model,
                                        const cooling::CodeUnitScales& scales,
                                        std::span<const double> rho, std::span<const double> u,
                                        std::span<const std::size_t> zones, long& evaluations) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = u.size();
  if (rate_.size() != n || (model.redshift() != redshift_ && model.depends_on_redshift())) {
    rho_.assign(n, nan);  // NaN keys match nothing
    u_.assign(n, nan);
    rate_.assign(n, nan);
  }
  redshift_ = model.redshift();
  // Only the last call's zones are reset: the passes stay over the asked zones, which in a
  // cooling collapse are the few warm ones among many cold or cooled (55 of 760 at 1e12 M_sun).
  if (out_.size() != n) {
    out_.assign(n, nan);
  } else {
    for (const std::size_t i : answered_) out_[i] = nan;
  }
  answered_.assign(zones.begin(), zones.end());
  batch_zones_.clear();
  batch_rho_.clear();
  batch_u_.clear();
  for (const std::size_t i : zones) {
    if (rho[i] == rho_[i] && u[i] == u_[i]) {
      out_[i] = rate_[i];
      continue;
    }
    batch_zones_.push_back(i);
    batch_rho_.push_back(rho[i] * scales.density);
    batch_u_.push_back(u[i] * scales.specific_energy);
  }
  batch_rates_.resize(batch_zones_.size());
  model.net_rates(batch_rho_, batch_u_, batch_rates_);
  evaluations += static_cast<long>(batch_zones_.size());
  for (std::size_t k = 0; k < batch_zones_.size(); ++k) {
    const std::size_t i = batch_zones_[k];
    rho_[i] = rho[i];
    u_[i] = u[i];
    rate_[i] = out_[i] = batch_rates_[k].rate / scales.rate;
  }
  return out_;
}

std::vector<double> RateMemo::saved() const {
  std::vector<double> out{redshift_};
  for (const std::vector<double>* a : {&rho_, &u_, &rate_})
    out.insert(out.end(), a->begin(), a->end());
  return out;
}

void RateMemo::restore(std::span<const double> values) {
  rho_.clear();
  u_.clear();
  rate_.clear();
  if (values.empty()) return;
  if (values.size() % 3 != 1)
    throw std::invalid_argument("RateMemo::restore: not what saved() gave");
  const std::size_t n = values.size() / 3;
  redshift_ = values[0];
  rho_.assign(values.begin() + 1, values.begin() + 1 + n);
  u_.assign(values.begin() + 1 + n, values.begin() + 1 + 2 * n);
  rate_.assign(values.begin() + 1 + 2 * n, values.end());
}

}  // namespace onion::energy
