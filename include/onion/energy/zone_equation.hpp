#pragma once
#include "onion/cooling/cooling_model.hpp"

// The energy equation of one zone over one hydro step, the right-hand side that every energy
// integrator evaluates (integrator.hpp, eq (*)): for t in [0, dt],
//
//   du/dt = w/dt + (Gamma - Lambda)(rho(t), u) / rho(t),   1/rho(t) = (1 - s)/rho^n + s/rho^{n+1},
//
// s = t/dt, in code units; the cooling model is asked in cgs through the CodeUnitScales.
//
// Why 1/rho linear in t: eq (14) charges the zone the work w = -P (1/rho^{n+1} - 1/rho^n), and
// spreading it uniformly over the step (the w/dt term) is the same as moving the specific
// volume uniformly at fixed P; the density that the cooling sees must follow the same path.
// (The drift of eq (10) moves the radii linearly, so the zone volume is a cubic in t; its
// linear part is this one, and the difference is second order in the step.)
namespace onion::energy {

// The cooling term (Gamma - Lambda)/rho in code specific energy per code time, and its
// derivative with respect to u at fixed rho (the Jacobian of the implicit solvers).
struct CoolingTerm {
  double rate = 0.0;
  double d_rate_du = 0.0;
};

class ZoneEquation {
 public:
  ZoneEquation(const cooling::CoolingModel& model, const cooling::CodeUnitScales& scales)
      : model_(&model),
        density_(scales.density),
        energy_(scales.specific_energy),
        per_rate_(1.0 / scales.rate) {}

  // The zone of this hydro step: rho^n, rho^{n+1}, the work w and the step length dt (> 0).
  void set_zone(double rho_old, double rho_new, double work, double dt) {
    vol_old_ = 1.0 / rho_old;
    vol_new_ = 1.0 / rho_new;
    work_rate_ = work / dt;
    inv_dt_ = 1.0 / dt;
  }

  // w/dt: the explicit part.
  [[nodiscard]] double work_rate() const { return work_rate_; }

  // 1/rho(t): exactly 1/rho^n at t = 0 and 1/rho^{n+1} at t = dt.
  [[nodiscard]] double specific_volume(double t) const {
    const double s = t * inv_dt_;
    return (1.0 - s) * vol_old_ + s * vol_new_;
  }

  // The implicit part at (t, u): the model's net rate per unit volume at rho(t), u, divided
  // by rho(t). Zero for u <= 0: gas without thermal energy does not radiate (integrator.hpp,
  // Positivity). Throws what the model throws (NumericalError for a non-finite u).
  [[nodiscard]] CoolingTerm cooling(double t, double u) const {
    if (u <= 0.0) return {};
    const ModelInput in = model_input(t, u);
    return from_net_rate(model_->net_rate(in.rho, in.u), in.vol);
  }

  // cooling() in two halves, for callers that ask the model about many zones in one batch
  // (CoolingModel::net_rates): what the model is asked at (t, u), in cgs, and the term that
  // its answer gives, the same arithmetic as cooling() (the same bits).
  struct ModelInput {
    double rho, u, vol;  // g cm^-3, erg g^-1, and the code specific volume 1/rho(t)
  };
  [[nodiscard]] ModelInput model_input(double t, double u) const {
    const double vol = specific_volume(t);
    return {density_ / vol, u * energy_, vol};
  }
  [[nodiscard]] CoolingTerm from_net_rate(const cooling::NetRate& r, double vol) const {
    const double to_code = vol * per_rate_;  // erg cm^-3 s^-1 -> code energy per mass per time
    return {r.rate * to_code, r.d_rate_du * energy_ * to_code};
  }

 private:
  const cooling::CoolingModel* model_;
  double density_, energy_, per_rate_;  // code -> cgs factors, and cgs rate -> code
  double vol_old_ = 1.0, vol_new_ = 1.0, work_rate_ = 0.0, inv_dt_ = 1.0;
};

}  // namespace onion::energy
