#include "onion/energy/rate_memo.hpp"

#include <limits>

namespace onion::energy {

std::span<const double> RateMemo::rates(const cooling::CoolingModel& model,
                                        const cooling::CodeUnitScales& scales,
                                        std::span<const double> rho, std::span<const double> u,
                                        std::span<const std::uint8_t> want, long& evaluations) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = u.size();
  if (rate_.size() != n || (model.redshift() != redshift_ && model.depends_on_redshift())) {
    rho_.assign(n, nan);  // NaN keys match nothing
    u_.assign(n, nan);
    rate_.assign(n, nan);
  }
  redshift_ = model.redshift();
  out_.assign(n, nan);
  batch_zones_.clear();
  batch_rho_.clear();
  batch_u_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!want.empty() && want[i] == 0) continue;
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

}  // namespace onion::energy
