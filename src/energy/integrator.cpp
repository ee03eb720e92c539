#include "onion/energy/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "onion/core/error.hpp"
#include "onion/energy/zone_equation.hpp"

namespace onion::energy {

std::array<std::pair<std::string_view, long>, SolverStats::count> SolverStats::named() const {
  return {{{"advances", advances},
           {"zone_steps", zone_steps},
           {"explicit_zones", explicit_zones},
           {"steps", steps},
           {"rate_evals", rate_evals},
           {"rhs_evals", rhs_evals},
           {"jac_evals", jac_evals},
           {"nonlinear_iters", nonlinear_iters},
           {"nonlinear_conv_fails", nonlinear_conv_fails},
           {"error_test_fails", error_test_fails}}};
}

SolverStats SolverStats::from_values(std::span<const long, count> v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
}

EnergyIntegrator::EnergyIntegrator(IntegratorOptions options, cooling::CoolingModel& model,
                                   const cooling::CodeUnitScales& scales)
    : model_(model), scales_(scales), options_(std::move(options)) {}

EnergyIntegrator::~EnergyIntegrator() = default;

double EnergyIntegrator::advance(const EnergyStep& step) {
  const std::size_t n = step.u.size();
  if (step.rho_old.size() != n || step.rho_new.size() != n || step.work.size() != n ||
      step.dm.size() != n || (!step.active.empty() && step.active.size() != n) ||
      (!step.dt_zone.empty() && step.dt_zone.size() != n) ||
      (!step.zones.empty() && step.zones.back() >= n))
    throw std::invalid_argument("energy: the arrays of an EnergyStep must have one value per zone");
  auto check_dt = [&](double dt) {
    if (!(dt > 0.0 && std::isfinite(dt)))
      throw NumericalError(fmt::format("energy ({}) at t = {}: dt = {}: must be finite and > 0",
                                       name(), step.t, dt));
  };
  check_dt(step.dt);
  for (const double dt : step.dt_zone) check_dt(dt);
  if (model_.redshift() != step.redshift) model_.set_redshift(step.redshift);

  reset_step_arrays(step);
  ++stats_.advances;
  // Cold gas (u^n = 0, the paper's cold initial conditions) has no thermal energy to radiate:
  // it takes the work alone (the viscous heating of a shock, or nothing), and radiates from
  // the next step on. The solvers see only the zones that have energy. Where a background
  // heats gas that cold (photoheating, once the UV background is on) the zone starts from
  // kColdSeed instead and is integrated: left at u = 0, unshocked gas would stay at 0 K under
  // the background until its shock. The seed's energy is part of the heating booked in E_rad
  // (u_start_ keeps 0). Whether the background heats cold gas is asked of the first cold zone:
  // below 1e4 K there is no cooling and the photoheating per mass does not depend on density.
  if (!step.zones.empty()) find_listed_zones(step.u, step.zones);
  const StepZones& zones = step.zones.empty() ? step_zones(step.u, step.active) : step_zones_;
  if (zones.negative)
    throw NumericalError(
        fmt::format("{}: u^n < 0", describe_zone(step, *zones.negative, step.u[*zones.negative])));
  const auto active = static_cast<long>(zones.warm.size() + zones.cold.size());
  bool heats_cold = false;
  if (!zones.cold.empty()) {
    ++stats_.rate_evals;
    const std::size_t first = zones.cold.front();
    heats_cold = model_.net_rate(step.rho_new[first] * scales_.density, kColdSeed).rate > 0.0;
  }
  radiating_zones_.clear();
  if (heats_cold) {
    for (const std::size_t i : zones.cold) step.u[i] = kColdSeed / scales_.specific_energy;
    std::merge(zones.warm.begin(), zones.warm.end(), zones.cold.begin(), zones.cold.end(),
               std::back_inserter(radiating_zones_));
  } else {
    for (const std::size_t i : zones.cold) step.u[i] += step.work[i];
    radiating_zones_.assign(zones.warm.begin(), zones.warm.end());
  }
  step_zones_.promised = false;
  stats_.zone_steps += active;
  integrate(step);

  // The radiated energy as what the energy equation did beyond the work: the budget
  // E_th + E_rad - (work) then closes to rounding whatever the integrator's own error.
  double radiated = 0.0;
  auto add = [&](std::size_t i) {
    radiated += step.dm[i] * ((u_start_[i] + step.work[i]) - step.u[i]);
  };
  if (!step.zones.empty()) {
    for (const std::size_t i : step.zones) add(i);
  } else {
    for (std::size_t i = 0; i < n; ++i)
      if (is_active(step, i)) add(i);
  }
  return radiated;
}

void EnergyIntegrator::reset_step_arrays(const EnergyStep& step) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = step.u.size();
  if (step.zones.empty()) {
    u_start_.assign(step.u.begin(), step.u.end());
    end_rates_.assign(n, nan);
    rated_all_ = true;
    return;
  }
  u_start_.resize(n);
  for (const std::size_t i : step.zones) u_start_[i] = step.u[i];
  if (rated_all_ || end_rates_.size() != n) {
    end_rates_.assign(n, nan);
  } else {
    for (const std::size_t i : rated_) end_rates_[i] = nan;
  }
  rated_.assign(step.zones.begin(), step.zones.end());
  rated_all_ = false;
}

void EnergyIntegrator::begin_step(std::span<const double> u, std::span<const std::uint8_t> active) {
  find_step_zones(u, active);
  step_zones_.promised = true;
}

const EnergyIntegrator::StepZones& EnergyIntegrator::step_zones(
    std::span<const double> u, std::span<const std::uint8_t> active) {
  if (!step_zones_.promised) find_step_zones(u, active);
  return step_zones_;
}

// Every zone is written to both lists and kept in the one its u selects: no branch on u, which
// in a collapse is warm or cold at random along the zones.
void EnergyIntegrator::find_listed_zones(std::span<const double> u,
                                         std::span<const std::size_t> zones) {
  StepZones& z = step_zones_;
  z.warm.clear();
  z.cold.clear();
  z.negative.reset();
  for (const std::size_t i : zones) {
    if (u[i] > 0.0) z.warm.push_back(i);
    if (u[i] == 0.0) z.cold.push_back(i);
    if (!(u[i] >= 0.0) && !z.negative) z.negative = i;
  }
  z.promised = false;
}

void EnergyIntegrator::find_step_zones(std::span<const double> u,
                                       std::span<const std::uint8_t> active) {
  StepZones& z = step_zones_;
  z.warm.resize(u.size());
  z.cold.resize(u.size());
  z.negative.reset();
  std::size_t warm = 0, cold = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (!active.empty() && active[i] == 0) continue;
    z.warm[warm] = i;
    z.cold[cold] = i;
    warm += u[i] > 0.0 ? 1 : 0;
    cold += u[i] == 0.0 ? 1 : 0;
    if (!(u[i] >= 0.0) && !z.negative) z.negative = i;
  }
  z.warm.resize(warm);
  z.cold.resize(cold);
}

std::span<const double> EnergyIntegrator::net_rates(std::span<const double> rho,
                                                    std::span<const double> u,
                                                    std::span<const std::size_t> zones) {
  return rate_memo_.rates(model_, scales_, rho, u, zones, stats_.rate_evals);
}

hydro::Timestep EnergyIntegrator::cooling_timestep(const GasState& gas, double redshift,
                                                   double c_cool,
                                                   std::span<const std::uint8_t> active) {
  if (model_.redshift() != redshift) model_.set_redshift(redshift);
  const StepZones& zones = step_zones(gas.u, active);
  std::optional<bool> heats_cold;  // as in advance(): cold gas is seeded where it is heated
  double seeded_dt = std::numeric_limits<double>::infinity();
  std::size_t seeded_zone = 0;
  // Cold: no cooling, but the step that seeds it is bounded by eq (21).
  for (const std::size_t i : zones.cold) {
    if (heats_cold && !*heats_cold) break;
    ++stats_.rate_evals;
    const double rate =
        model_.net_rate(gas.rho[i] * scales_.density, kColdSeed).rate / scales_.rate;
    if (!heats_cold) heats_cold = rate > 0.0;
    if (!*heats_cold) break;
    const double t = c_cool * kColdSeed / scales_.specific_energy * gas.rho[i] / rate;
    if (t < seeded_dt) seeded_dt = t, seeded_zone = i;
  }
  hydro::Timestep dt =
      hydro::cooling_timestep(gas, net_rates(gas.rho, gas.u, zones.warm), zones.warm, c_cool);
  if (seeded_dt < dt.dt) dt = {seeded_dt, hydro::Limiter::cooling, seeded_zone};
  return dt;
}

void EnergyIntegrator::check_state_size(std::size_t held, std::size_t zones) const {
  if (held != zones)
    throw std::invalid_argument(
        fmt::format("energy ({}): state for {} zones, step of {}", name(), held, zones));
}

// Cooling changes u over the step by about c = dt (Gamma - Lambda)/rho, largest of the two
// ends of the zone's path: the size of c sets the zone's tolerances (integrator.hpp). First
// one step of the Bogacki-Shampine 3(2) pair over the whole hydro step (Slow cooling), whose
// own path ends at its result; kept if its error estimate passes the test the solvers would
// apply. Otherwise the zone is solved, its path ending near the adiabatic (rho^{n+1}, u^n + w)
// as far as the tolerances need to know. A non-finite rate goes to the solver, which meets it
// and reports it.
EnergyIntegrator::ZonePlan EnergyIntegrator::plan_zone(const EnergyStep& step, std::size_t i) {
  constexpr double min_rtol = 100.0 * std::numeric_limits<double>::epsilon();
  const double u0 = step.u[i];
  const double u_adiabatic = u0 + step.work[i];
  ZonePlan plan{std::nullopt, options_.rtol, options_.atol_rel * u0, 0.0};
  if (!(std::min(u0, u_adiabatic) > 0.0)) return plan;  // expansion beyond the energy there is
  const double dt = step.dt_of(i), w = step.work[i];
  ZoneEquation eq(model_, scales_);
  eq.set_zone(step.rho_old[i], step.rho_new[i], w, dt);
  auto cooling = [&](double t, double u) {
    try {
      ++stats_.rate_evals;
      return eq.cooling(t, u);
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("{}: {}", describe_zone(step, i, u0), e.what()));
    }
  };
  // The tolerances for a path from u0 to u_end with the rates k_start and k_end at its ends.
  auto tolerances = [&](double u_end, double k_start, double k_end) {
    const double change = dt * std::max(std::abs(k_start), std::abs(k_end));
    if (!std::isfinite(change)) return false;
    const double phi = std::min(1.0, change / std::min(u0, u_end));
    plan.rtol = std::max(options_.rtol * phi, min_rtol);
    plan.atol = options_.atol_rel * u0 * phi;
    return true;
  };
  auto solve = [&](double k_start) {
    tolerances(u_adiabatic, k_start, cooling(dt, u_adiabatic).rate);
    return plan;
  };
  const CoolingTerm start = cooling(0.0, u0);
  const double k1 = start.rate;
  if (std::isfinite(k1)) plan.start_rate = k1;
  // Where the step is not short against the time over which the rate changes with u, the
  // pair's estimate stops bounding its error (integrator.hpp, Slow cooling): to the solver.
  constexpr double max_stiffness = 0.25;
  if (!(std::isfinite(k1) && dt * std::abs(start.d_rate_du) <= max_stiffness)) return solve(k1);
  // The work enters each stage at its uniform rate w/dt, and the weights of the 3rd-order
  // solution sum to 1 exactly in (u^n + w): without cooling it is the gas scheme's u^n + w
  // bit for bit. The work cancels from the error estimate (its weights sum to 0).
  const double k2 = cooling(0.5 * dt, u0 + 0.5 * w + 0.5 * dt * k1).rate;
  if (!std::isfinite(k2)) return solve(k1);
  const double k3 = cooling(0.75 * dt, u0 + 0.75 * w + 0.75 * dt * k2).rate;
  const double u3 = u_adiabatic + dt * (2.0 / 9.0 * k1 + 1.0 / 3.0 * k2 + 4.0 / 9.0 * k3);
  if (!(u3 > 0.0)) return solve(k1);
  const CoolingTerm last = cooling(dt, u3);
  const double k4 = last.rate;
  if (!(dt * std::abs(last.d_rate_du) <= max_stiffness) || !tolerances(u3, k1, k4))
    return solve(k1);
  const double error = dt * (-5.0 / 72.0 * k1 + 1.0 / 12.0 * k2 + 1.0 / 9.0 * k3 - 1.0 / 8.0 * k4);
  if (!(std::abs(error) <= plan.rtol * std::min(u0, u3) + plan.atol)) return solve(k1);
  plan.explicit_step = u3;
  end_rates_[i] = k4;
  ++stats_.explicit_zones;
  ++stats_.steps;
  return plan;
}

double EnergyIntegrator::positive_result(const EnergyStep& step, std::size_t i, double u_n,
                                         double u, long steps, double atol) const {
  if (u > 0.0) return u;
  const double error_bound = static_cast<double>(std::max(steps, 1L)) * atol;
  if (u >= -error_bound && atol > 0.0) return atol;
  throw NumericalError(fmt::format(
      "{}: the solver gives u^{{n+1}} = {}, below zero by more than its error bound {} ({} steps "
      "of absolute tolerance {}): the expansion work removes more energy than the cooling "
      "leaves (a shorter step?)",
      describe_zone(step, i, u_n), u, error_bound, steps, atol));
}

std::string EnergyIntegrator::describe_zone(const EnergyStep& step, std::size_t i,
                                            double u_n) const {
  return fmt::format(
      "energy ({}) at t = {}, dt = {}: zone {}: rho^n = {} ({} g cm^-3), rho^{{n+1}} = {} ({} g "
      "cm^-3), u^n = {} ({} erg g^-1), w = {}",
      name(), step.t, step.dt_of(i), i, step.rho_old[i], step.rho_old[i] * scales_.density,
      step.rho_new[i], step.rho_new[i] * scales_.density, u_n, u_n * scales_.specific_energy,
      step.work[i]);
}

void EnergyIntegrator::restore(std::span<const double> state, const SolverStats& stats) {
  if (!state.empty())
    throw std::invalid_argument(fmt::format("energy ({}): has no state to restore", name()));
  stats_ = stats;
}

// The registry: each integrator's factory is defined in its own file; one line here each.
using Factory = std::unique_ptr<EnergyIntegrator>(const IntegratorOptions&, cooling::CoolingModel&,
                                                  const cooling::CodeUnitScales&);
Factory make_explicit_integrator, make_cvode_integrator, make_arkode_imex_integrator;

namespace {

struct Entry {
  std::string_view name;
  Factory* make;
};

constexpr Entry registry[] = {
    {"explicit", make_explicit_integrator},
    {"cvode", make_cvode_integrator},
    {"arkode-imex", make_arkode_imex_integrator},
};

void check_options(const IntegratorOptions& o) {
  if (!(o.rtol > 0.0 && o.rtol < 1.0))
    throw InputError(fmt::format("energy integrator rtol = {}: must be in (0, 1)", o.rtol));
  if (!(o.atol_rel >= 0.0 && std::isfinite(o.atol_rel)))
    throw InputError(
        fmt::format("energy integrator atol = {}: must be finite and >= 0", o.atol_rel));
  if (o.max_internal_steps < 1)
    throw InputError(fmt::format("energy integrator max_internal_steps = {}: must be >= 1",
                                 o.max_internal_steps));
}

}  // namespace

std::unique_ptr<EnergyIntegrator> make_energy_integrator(const IntegratorOptions& options,
                                                         cooling::CoolingModel& model,
                                                         const cooling::CodeUnitScales& scales) {
  check_options(options);
  for (const Entry& e : registry)
    if (e.name == options.name) return e.make(options, model, scales);
  std::string names;
  for (const Entry& e : registry) names += (names.empty() ? "" : ", ") + std::string(e.name);
  throw InputError(fmt::format("energy integrator \"{}\": must be one of {}", options.name, names));
}

std::vector<std::string_view> energy_integrator_names() {
  std::vector<std::string_view> names;
  for (const Entry& e : registry) names.push_back(e.name);
  return names;
}

}  // namespace onion::energy
