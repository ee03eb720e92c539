// "explicit": the paper's energy update, eq (14) as printed,
//   u^{n+1} = u^n + w + (Gamma - Lambda)(rho^n, u^n) / rho^{n+1} dt,
// first order in time, with the net rate at the start of the step. It is stable only when
// the step loop bounds dt by the cooling time (eq 21), hence needs_cooling_timestep().
#include <cmath>
#include <span>

#include <fmt/format.h>

#include "onion/core/error.hpp"
#include "onion/energy/integrator.hpp"

namespace onion::energy {

namespace {

class ExplicitIntegrator final : public EnergyIntegrator {
 public:
  ExplicitIntegrator(const IntegratorOptions& options, cooling::CoolingModel& model,
                     const cooling::CodeUnitScales& scales)
      : EnergyIntegrator(options, model, scales) {}

  [[nodiscard]] bool needs_cooling_timestep() const override { return true; }
  [[nodiscard]] std::string_view name() const override { return "explicit"; }

 private:
  // The net rates of all active zones at (rho^n, u^n): those eq (21) has just evaluated, kept
  // by the memo (EnergyIntegrator::net_rates), the rest in one batch; if the batch throws, one
  // call per zone finds and names the zone.
  void integrate(const EnergyStep& step) override {
    const std::span<const std::size_t> zones = radiating_zones();
    std::span<const double> rates;
    try {
      rates = net_rates(step.rho_old, step.u, zones);
    } catch (const NumericalError&) {
      for (const std::size_t i : zones) (void)net_rate_of_zone(step, i);  // throws, naming it
      throw;
    }
    for (const std::size_t i : zones) advance_zone(step, i, rates[i]);
  }

  double net_rate_of_zone(const EnergyStep& step, std::size_t i) const {
    try {
      return model_.net_rate(step.rho_old[i] * scales_.density, step.u[i] * scales_.specific_energy)
                 .rate /
             scales_.rate;
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("{}: {}", describe_zone(step, i, step.u[i]), e.what()));
    }
  }

  // rate: (Gamma - Lambda)(rho^n, u^n), code energy per volume per time.
  void advance_zone(const EnergyStep& step, std::size_t i, double rate) {
    const double u_n = step.u[i];
    ++stats_.steps;
    // (u^n + w) first: with a zero rate this is the adiabatic update of the gas scheme,
    // u^n - (p^n + q^{n+1}) (1/rho^{n+1} - 1/rho^n), bit for bit.
    const double dt = step.dt_of(i);
    const double u = (u_n + step.work[i]) + rate / step.rho_new[i] * dt;  // eq (14)
    if (!(u > 0.0 && std::isfinite(u)))
      throw NumericalError(fmt::format(
          "{}: (Gamma - Lambda)/rho^{{n+1}} dt = {} gives u^{{n+1}} = {}: the step is longer than "
          "the cooling time allows (eq 21 bounds dt by c_c t_cool)",
          describe_zone(step, i, u_n), rate / step.rho_new[i] * dt, u));
    step.u[i] = u;
  }
};

}  // namespace

std::unique_ptr<EnergyIntegrator> make_explicit_integrator(const IntegratorOptions& options,
                                                           cooling::CoolingModel& model,
                                                           const cooling::CodeUnitScales& scales) {
  return std::make_unique<ExplicitIntegrator>(options, model, scales);
}

}  // namespace onion::energy
