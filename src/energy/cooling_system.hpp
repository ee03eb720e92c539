#pragma once
// The energy equations (*) (integrator.hpp) of a set of zones as a ZoneSystem of one unknown
// per zone, u: the work rate w/dt explicit, the cooling (Gamma - Lambda)/rho implicit, with its
// derivative in u as the Jacobian (zone_equation.hpp). Private to src/energy/.
#include <cstddef>
#include <span>
#include <vector>

#include "onion/energy/integrator.hpp"
#include "onion/energy/zone_equation.hpp"
#include "onion/energy/zone_system.hpp"
#include "sundials_support.hpp"

namespace onion::energy {

class CoolingSystem final : public ZoneSystem {
 public:
  // With `batch`, the model is asked about all zones in one call (CoolingModel::net_rates),
  // which a table evaluates some 40% faster per zone than one call each (bench_cooling), with
  // the same bits; every evaluation counts one in `rate_evals`.
  CoolingSystem(const cooling::CoolingModel& model, const cooling::CodeUnitScales& scales,
                bool batch, long& rate_evals)
      : model_(&model), scales_(scales), batch_(batch), rate_evals_(&rate_evals) {}

  // The zones (indices into the step's arrays, ascending) of `step` that share the step
  // length dt; clears the failure record.
  void set_zones(const EnergyStep& step, std::span<const std::size_t> zones, double dt);

  [[nodiscard]] std::size_t block_size() const override { return 1; }
  [[nodiscard]] std::size_t zones() const override { return zones_.size(); }
  [[nodiscard]] std::size_t zone_index(std::size_t k) const { return zones_[k]; }
  int explicit_rhs(double t, const double* y, double* f) override;
  int implicit_rhs(double t, const double* y, double* f) override {
    return cooling_of_all(t, y, f, false);
  }
  int implicit_jacobian(double t, const double* y, double* blocks) override {
    return cooling_of_all(t, y, blocks, true);
  }

  // The first failure inside a callback since set_zones, for the message.
  [[nodiscard]] const sundials::CallbackFailure& failure() const { return failure_; }

 private:
  // Evaluates the cooling of every zone at (t, y) into `out` (rate or derivative).
  int cooling_of_all(double t, const double* u, double* out, bool derivative);
  // The same zone by zone, which names the zone whose evaluation throws.
  int cooling_one_by_one(double t, const double* u, double* out, bool derivative);
  // Stores zone k's rate or derivative in out[k]; a non-finite one is recorded as the
  // failure and gives -1, the callback's return code, else 0.
  int store_cooling(std::size_t k, double t, double u, const CoolingTerm& c, bool derivative,
                    double* out);

  const cooling::CoolingModel* model_;
  cooling::CodeUnitScales scales_;
  bool batch_;
  long* rate_evals_;
  std::vector<std::size_t> zones_;
  std::vector<ZoneEquation> equations_;
  sundials::CallbackFailure failure_;
  // The batch of cooling_of_all: the model's arguments and answers.
  std::vector<double> batch_rho_, batch_u_, batch_vol_;
  std::vector<cooling::NetRate> batch_rates_;
};

}  // namespace onion::energy
