#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "onion/cooling/cooling_model.hpp"

// The net rates of the cooling model at each zone's (rho, u), kept from one request to the
// next. The paper's scheme asks for the same rates up to three times per step: eq (21)'s
// cooling timestep at (rho^n, u^n), eq (14)'s update at the same state, and the freezing test
// of §2.4 at the state the step ends in, which is where the next step starts. A rate is a
// function of (rho, u) and, where the model depends on it, the redshift, so a zone whose
// (rho, u) equal the kept ones bit for bit gets the kept rate: the same bits as evaluating it
// again. A zone that moved (frozen, sunk) simply misses.
namespace onion::energy {

class RateMemo {
 public:
  // (Gamma - Lambda) in code energy per code volume per code time at (rho[i], u[i]) (code
  // units, > 0 and finite) for the listed zones (indices into rho and u, in any order), NaN
  // elsewhere, at the model's current redshift. What is not kept is evaluated in one batch
  // (CoolingModel::net_rates, which throws NumericalError on a bad state); `evaluations`
  // counts the zones evaluated. The span is valid until the next call.
  std::span<const double> rates(const cooling::CoolingModel& model,
                                const cooling::CodeUnitScales& scales, std::span<const double> rho,
                                std::span<const double> u, std::span<const std::size_t> zones,
                                long& evaluations);

  // What it keeps, for checkpoints (the kept rates decide how many evaluations the next steps
  // count): the redshift, then rho, u and the rate per zone. restore() takes what saved()
  // gave; an empty span keeps nothing.
  [[nodiscard]] std::vector<double> saved() const;
  void restore(std::span<const double> values);

 private:
  std::vector<double> rho_, u_, rate_;  // the kept keys and rates, per zone position
  double redshift_ = 0.0;               // of the kept rates
  std::vector<double> out_;
  std::vector<std::size_t> answered_;  // the zones of out_ that the last call set
  std::vector<std::size_t> batch_zones_;
  std::vector<double> batch_rho_, batch_u_;
  std::vector<cooling::NetRate> batch_rates_;
};

}  // namespace onion::energy
