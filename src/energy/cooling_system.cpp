#include "cooling_system.hpp"

namespace onion::energy {

void CoolingSystem::set_zones(const EnergyStep& step, std::span<const std::size_t> zones,
                              double dt) {
  zones_.assign(zones.begin(), zones.end());
  equations_.assign(zones_.size(), ZoneEquation(*model_, scales_));
  for (std::size_t k = 0; k < zones_.size(); ++k) {
    const std::size_t i = zones_[k];
    equations_[k].set_zone(step.rho_old[i], step.rho_new[i], step.work[i], dt);
  }
  failure_ = {};
}

// A non-finite value or a throwing model fails the solve (recorded for the message). In a
// batch, zones with u <= 0 radiate nothing and stay out, a NaN goes in and the model rejects
// it; if the batch throws, the zone-by-zone loop finds and names the zone.
int CoolingSystem::cooling_batch(double t, const double* u, double* out, bool derivative) {
  const std::size_t n = equations_.size();
  try {  // nothing may escape into SUNDIALS' C code
    batch_rho_.clear();
    batch_u_.clear();
    batch_vol_.clear();
    for (std::size_t k = 0; k < n; ++k) {
      if (u[k] <= 0.0) continue;
      const ZoneEquation::ModelInput in = equations_[k].model_input(t, u[k]);
      batch_rho_.push_back(in.rho);
      batch_u_.push_back(in.u);
      batch_vol_.push_back(in.vol);
    }
    batch_rates_.resize(batch_u_.size());
    model_->net_rates(batch_rho_, batch_u_, batch_rates_);
  } catch (...) {
    return cooling_one_by_one(t, u, out, derivative);
  }
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    CoolingTerm c;
    if (!(u[k] <= 0.0)) {
      c = equations_[k].from_net_rate(batch_rates_[j], batch_vol_[j]);
      ++j;
    }
    if (store_cooling(k, t, u[k], c, derivative, out) != 0) return -1;
  }
  return 0;
}

}  // namespace onion::energy
