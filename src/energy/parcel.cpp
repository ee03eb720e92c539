#include "onion/energy/parcel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "onion/cooling/cooling_curve.hpp"
#include "onion/cooling/cooling_model.hpp"
#include "onion/cooling/primordial_gas.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/core/state.hpp"
#include "onion/core/units.hpp"

namespace onion::energy {

namespace {

constexpr long max_steps = 1'000'000;

void check(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

void check_request(const ParcelRequest& r) {
  using cooling::max_n_H, cooling::min_n_H, cooling::max_temperature_K;
  check(r.n_H >= min_n_H && r.n_H <= max_n_H,
        fmt::format("--nH {}: must be in [{:g}, {:g}]", r.n_H, min_n_H, max_n_H));
  check(r.T0 > 0.0 && r.T0 <= max_temperature_K,
        fmt::format("--T-start {}: must be in (0, {:g}]", r.T0, max_temperature_K));
  check(r.T_end > 0.0 && r.T_end < r.T0,
        fmt::format("--T-end {}: must be in (0, T-start = {})", r.T_end, r.T0));
  check(r.t_stop >= 0.0 && std::isfinite(r.t_stop),
        fmt::format("--t-stop {}: must be finite and >= 0", r.t_stop));
  check(r.dt > 0.0 && std::isfinite(r.dt), fmt::format("--dt {}: must be finite and > 0", r.dt));
  check(r.z > -1.0 && std::isfinite(r.z), fmt::format("--z {}: must be finite and > -1", r.z));
}

// u(T) at rho from the equilibrium, which only the direct model answers (a table is built in u).
double specific_energy_at(const ParcelRequest& r, double rho, double T) {
  CoolingOptions direct = r.cooling;
  direct.method = CoolingMethod::direct;
  const auto model = cooling::make_cooling_model(direct, r.gamma);
  model->set_redshift(r.z);
  return dynamic_cast<const cooling::PrimordialGas&>(*model).specific_energy(rho, T);
}

std::string number(double x) {
  return fmt::format("{:.12e}", x);
}

}  // namespace

void write_parcel(std::ostream& out, const ParcelRequest& r) {
  check_request(r);
  const Units units = Units::from_cgs(r.units.length_cm, r.units.mass_g);
  const auto scales = cooling::CodeUnitScales::from(units);
  const auto model = cooling::make_cooling_model(r.cooling, r.gamma);
  model->set_redshift(r.z);
  auto integrator = make_energy_integrator(r.integrator, *model, scales);

  // The state in cgs, and the one-zone gas of the step in code units.
  double rho = r.n_H * cgs::m_p / r.cooling.hydrogen_fraction;
  double u = specific_energy_at(r, rho, r.T0);
  const double t_cool0 = model->cooling_time(rho, u);
  check(std::isfinite(t_cool0),
        fmt::format("--T-start {}: the gas neither cools nor heats there (no cooling time)", r.T0));
  check(model->net_rate(rho, u).rate < 0.0,
        fmt::format("--T-start {}: the gas heats there (Gamma > Lambda); a parcel cools to --T-end",
                    r.T0));
  const double p0 = (r.gamma - 1.0) * rho * u;
  const double dt_fixed = r.dt * t_cool0 / units.time_s();  // code time
  GasState gas;
  gas.resize(1);
  gas.dm[0] = 1.0;
  std::vector<double> rho_old(1), work(1);

  out << fmt::format(
      "# onion parcel: {} cooling from T0 = {} K to T_end = {} K{}, n_H = {} cm^-3 (rho = {} g "
      "cm^-3), z = {}, integrator = {} (rtol = {}, atol = {} u^n), dt = {} t_cool0 ({} s){}, "
      "cooling method = {}, gamma = {}\n",
      parcel_mode_names[r.mode], number(r.T0), number(r.T_end),
      r.t_stop > 0.0 ? fmt::format(" or t = {} s", number(r.t_stop)) : "", number(r.n_H),
      number(rho), number(r.z), integrator->name(), number(r.integrator.rtol),
      number(r.integrator.atol_rel), number(r.dt), number(dt_fixed * units.time_s()),
      integrator->needs_cooling_timestep() ? fmt::format(" or eq (21) with c_c = {}", r.c_cool)
                                           : "",
      cooling_method_names[r.cooling.method], r.gamma);
  out << "# units: t s; T K; u erg g^-1; rho g cm^-3; t_cool s (rho u / |Gamma - Lambda| at the "
         "row's state); e_rad and work erg g^-1, radiated by and done on the parcel since t = 0\n";
  out << "t,T,u,rho,t_cool,e_rad,work\n";

  double t = 0.0, e_rad = 0.0, work_done = 0.0;  // code time; erg g^-1
  auto row = [&] {
    out << fmt::format("{},{},{},{},{},{},{}\n", number(t * units.time_s()),
                       number(model->temperature(rho, u)), number(u), number(rho),
                       number(model->cooling_time(rho, u)), number(e_rad), number(work_done));
  };
  row();
  const double t_stop = r.t_stop / units.time_s();
  long steps = 0;
  while (model->temperature(rho, u) > r.T_end && !(r.t_stop > 0.0 && t >= t_stop)) {
    if (++steps > max_steps)
      throw NumericalError(fmt::format("parcel: T_end not reached in {} steps", max_steps));
    gas.rho[0] = rho / scales.density;
    gas.u[0] = u / scales.specific_energy;
    double dt = dt_fixed;
    if (integrator->needs_cooling_timestep())
      dt = std::min(dt, integrator->cooling_timestep(gas, r.z, r.c_cool).dt);
    const bool last = r.t_stop > 0.0 && t + dt >= t_stop;
    if (last) dt = t_stop - t;

    rho_old[0] = gas.rho[0];
    double rho_new = gas.rho[0];
    work[0] = 0.0;
    if (r.mode == ParcelMode::isobaric) {
      rho_new = p0 / ((r.gamma - 1.0) * u) / scales.density;
      const double p_n = (r.gamma - 1.0) * gas.rho[0] * gas.u[0];  // code pressure
      work[0] = -p_n * (1.0 / rho_new - 1.0 / gas.rho[0]);         // eq (14)
    }
    gas.rho[0] = rho_new;
    EnergyStep step{t, dt, r.z, gas.u, rho_old, gas.rho, work, gas.dm, {}, {}, {}};
    e_rad += integrator->advance(step) * scales.specific_energy;  // dm = 1
    work_done += work[0] * scales.specific_energy;
    t = last ? t_stop : t + dt;
    rho = gas.rho[0] * scales.density;
    u = gas.u[0] * scales.specific_energy;
    row();
  }
  std::string stats;
  for (const auto& [name, value] : integrator->stats().named())
    stats += fmt::format("{}{}={}", stats.empty() ? "" : ", ", name, value);
  out << "# stats: " << stats << '\n';
}

}  // namespace onion::energy
