#pragma once
// The energy equations (*) (integrator.hpp) of a set of zones as a ZoneSystem of one unknown
// per zone, u: the work rate w/dt explicit, the cooling (Gamma - Lambda)/rho implicit, with its
// derivative in u as the Jacobian (zone_equation.hpp). Private to src/energy/.
#include <cmath>
#include <cstddef>
#include <exception>
#include <span>
#include <vector>

#include <fmt/format.h>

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
  int explicit_rhs(double /*t*/, const double* /*y*/, double* f) override {
    for (std::size_t k = 0; k < equations_.size(); ++k) f[k] = equations_[k].work_rate();
    return 0;
  }
  int implicit_rhs(double t, const double* y, double* f) override {
    return batch_ ? cooling_batch(t, y, f, false) : cooling_one_by_one(t, y, f, false);
  }
  int rhs(double t, const double* y, double* f) override {
    const int flag = implicit_rhs(t, y, f);
    if (flag == 0)
      for (std::size_t k = 0; k < equations_.size(); ++k) f[k] += equations_[k].work_rate();
    return flag;
  }
  int implicit_jacobian(double t, const double* y, double* blocks) override {
    return batch_ ? cooling_batch(t, y, blocks, true) : cooling_one_by_one(t, y, blocks, true);
  }

  // The first failure inside a callback since set_zones, for the message.
  [[nodiscard]] const sundials::CallbackFailure& failure() const { return failure_; }

 private:
  // Evaluates the cooling of every zone at (t, u) into `out` (rate or derivative), in one
  // batch; if the batch throws, through cooling_one_by_one.
  int cooling_batch(double t, const double* u, double* out, bool derivative);
  // The same zone by zone, which names the zone whose evaluation throws. Here, so that it
  // inlines into cvode's right-hand side, which calls it for one zone at a time.
  int cooling_one_by_one(double t, const double* u, double* out, bool derivative) {
    std::size_t k = 0;
    try {
      for (; k < equations_.size(); ++k) {
        const CoolingTerm c = equations_[k].cooling(t, u[k]);
        if (store_cooling(k, t, u[k], c, derivative, out) != 0) return -1;
      }
      return 0;
    } catch (const std::exception& e) {
      failure_.record(zones_[k], t, u[k], e.what());
    } catch (...) {
      failure_.record(zones_[k], t, u[k], "unknown exception");
    }
    return -1;
  }
  // Stores zone k's rate or derivative in out[k]; a non-finite one is recorded as the
  // failure and gives -1, the callback's return code, else 0.
  int store_cooling(std::size_t k, double t, double u, const CoolingTerm& c, bool derivative,
                    double* out) {
    ++*rate_evals_;
    out[k] = derivative ? c.d_rate_du : c.rate;
    if (std::isfinite(out[k])) return 0;
    failure_.record(zones_[k], t, u,
                    fmt::format("{}(Gamma - Lambda)/rho = {}", derivative ? "d/du " : "", out[k]));
    return -1;
  }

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
