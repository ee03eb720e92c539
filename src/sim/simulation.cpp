#include "onion/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/io/json.hpp"
#include "onion/io/text_file.hpp"
#include "onion/sim/checkpoint_state.hpp"
#include "onion/io/run_output.hpp"
#include "onion/setup/config.hpp"
#include "onion/setup/initial_conditions.hpp"
#include "onion/setup/perturbations.hpp"
#include "onion/sim/freezing.hpp"
#include "onion/sim/invariants.hpp"
#include "onion/sim/progress.hpp"

namespace onion {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string limiter_name(hydro::Limiter l) {
  return std::string(hydro::limiter_names[static_cast<std::size_t>(l)]);
}

double total_mass(const GasState& gas) { return std::accumulate(gas.dm.begin(), gas.dm.end(), 0.0); }

// The outer radius in the history: the outermost gas edge, or in a run without gas the
// outermost dark shell.
double outer_radius(const State& state) {
  if (state.gas.edges() > 0) return state.gas.r.back();
  if (state.dark.size() > 0) return state.dark.r.back();  // sorted by radius
  return 0.0;
}

}  // namespace

Simulation::Simulation(Options opts)
    : opts_(std::move(opts)),
      units_(setup::run_units(opts_)),
      scheme_(setup::scheme_params(opts_)),
      dt_params_(setup::timestep_params(opts_)),
      centre_(setup::dark_centre(opts_)),
      state_(setup::initial_state(opts_)) {
  if (setup::has_redshift(opts_)) cosmology_ = setup::run_cosmology(opts_);
  has_dark_ = state_.dark.size() > 0;
  events_ = analysis::ShellEvents(state_.gas.zones());
  dm0_ = state_.gas.dm;
  zone_id_.resize(dm0_.size());
  std::iota(zone_id_.begin(), zone_id_.end(), std::size_t{0});
  make_energy_solver();
  e0_ = analysis::energies(state_, scheme_.gravity, scheme_.p_ext);
  s0_ = analysis::entropy(state_.gas, scheme_.gamma);
  const double scale = e0_.kinetic + e0_.thermal + std::abs(e0_.potential);
  energy_scale_ = scale > 0.0 ? scale : 1.0;
}

namespace {
double cube(double x) { return x * x * x; }

// Element j of v moves to the front, elements 0 .. j-1 one place on.
template <class T>
void move_to_front(std::vector<T>& v, std::size_t j) {
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(j);
  std::rotate(v.begin(), at, at + 1);
}

// Zone j rests on the gas beneath it: both its edges move at under 5% of the free-fall speed
// (2 G m / r)^(1/2) (G = 1). Sheets held up by a hot cushion sink at 1-3% of it (1e16 M_sun);
// cooled gas still falling onto the cushion moves at up to 60% (1e10 M_sun), and is left to
// land, so that the cushion takes its impact.
bool resting(const GasState& gas, std::size_t j) {
  constexpr double kResting = 0.05;
  for (const std::size_t e : {j, j + 1})
    if (!(gas.v[e] * gas.v[e] < kResting * kResting * 2.0 * gas.m[e] / gas.r[e])) return false;
  return true;
}

// The loop's own scalars in a checkpoint, beside those of State (sim/checkpoint_state.cpp).
std::string limiter_key(std::size_t k) { return "limiter_steps." + std::string(hydro::limiter_names[k]); }
}  // namespace

Simulation::Simulation(Options opts, const Checkpoint& cp)
    : opts_(std::move(opts)),
      units_(setup::run_units(opts_)),
      scheme_(setup::scheme_params(opts_)),
      dt_params_(setup::timestep_params(opts_)),
      centre_(setup::dark_centre(opts_)),
      state_(unpack_state(cp)) {
  if (setup::has_redshift(opts_)) cosmology_ = setup::run_cosmology(opts_);
  has_dark_ = cp.scalar("has_dark") != 0.0;
  events_.for_each_array([&](const char* name, std::vector<double>& a) {
    a = cp.array(std::string("shells.") + name);
  });
  dm0_ = cp.array("shells.dm0");
  make_energy_solver();
  radiated_ = cp.scalar("radiated");
  frozen_energy_ = cp.scalar("frozen_energy");
  if (const auto sunk = cp.scalars.find("sunk_zones"); sunk != cp.scalars.end())
    sunk_zones_ = static_cast<long>(sunk->second);
  if (const auto ids = cp.arrays.find("zone_id"); ids != cp.arrays.end()) {
    for (const double id : ids->second) zone_id_.push_back(static_cast<std::size_t>(id));
  } else {  // checkpoints from before the cushion: the zones left from the wall inwards only
    zone_id_.resize(state_.gas.zones());
    std::iota(zone_id_.begin(), zone_id_.end(), static_cast<std::size_t>(cp.scalar("zone_offset")));
  }
  freeze_pending_ = cp.array("freeze_pending");
  if (integrator_) {
    const std::vector<double>& values = cp.array("integrator.stats");
    std::array<long, energy::SolverStats::count> counts{};
    for (std::size_t k = 0; k < counts.size(); ++k) counts[k] = static_cast<long>(values.at(k));
    integrator_->restore(cp.array("integrator.state"), energy::SolverStats::from_values(counts));
    if (const auto memo = cp.arrays.find("integrator.rate_memo"); memo != cp.arrays.end())
      integrator_->restore_rate_memo(memo->second);  // older checkpoints: an empty memo
  }
  e0_ = {cp.scalar("e0.kinetic"), cp.scalar("e0.thermal"), cp.scalar("e0.potential"),
         cp.scalar("e0.external")};
  s0_ = cp.scalar("s0");
  energy_scale_ = cp.scalar("energy_scale");
  summary_.energy_error = cp.scalar("energy_error");
  for (std::size_t k = 0; k < hydro::limiter_names.size(); ++k) {
    // Checkpoints from before the acceleration criterion have no count for it.
    if (k == static_cast<std::size_t>(hydro::Limiter::acceleration) && !cp.scalars.contains(limiter_key(k)))
      continue;
    summary_.limiter_steps[k] = static_cast<long>(cp.scalar(limiter_key(k)));
  }
  next_snapshot_ = cp.scalar("next_snapshot");
  last_ = {cp.scalar("last.dt"), static_cast<hydro::Limiter>(static_cast<int>(cp.scalar("last.limiter"))),
           static_cast<std::size_t>(cp.scalar("last.index"))};
  wall_before_ = cp.scalar("wall_seconds");
  resume_snapshots_ = static_cast<std::size_t>(cp.scalar("output.snapshots"));
  resume_segments_ = cp.array("output.segment_rows");
  source_file_ = cp.source_file;
  resumed_ = true;
}

void Simulation::save_checkpoint(const std::filesystem::path& out_dir) {
  Checkpoint cp;
  cp.config_toml = to_toml(opts_);
  cp.source_file = source_file_.empty() ? opts_.source_file : source_file_;
  pack_state(state_, cp);
  events_.for_each_array([&](const char* name, std::vector<double>& a) {
    cp.arrays[std::string("shells.") + name] = a;
  });
  cp.arrays["shells.dm0"] = dm0_;
  cp.scalars["radiated"] = radiated_;
  cp.scalars["frozen_energy"] = frozen_energy_;
  cp.scalars["sunk_zones"] = static_cast<double>(sunk_zones_);
  cp.arrays["zone_id"].assign(zone_id_.begin(), zone_id_.end());
  cp.arrays["freeze_pending"] = freeze_pending_;
  if (integrator_) {
    cp.arrays["integrator.state"] = integrator_->state();
    cp.arrays["integrator.rate_memo"] = integrator_->rate_memo_state();
    std::vector<double>& counts = cp.arrays["integrator.stats"];
    for (const auto& [name, value] : integrator_->stats().named()) counts.push_back(static_cast<double>(value));
  }
  cp.scalars["has_dark"] = has_dark_ ? 1.0 : 0.0;
  cp.scalars["e0.kinetic"] = e0_.kinetic;
  cp.scalars["e0.thermal"] = e0_.thermal;
  cp.scalars["e0.potential"] = e0_.potential;
  cp.scalars["e0.external"] = e0_.external;
  cp.scalars["s0"] = s0_;
  cp.scalars["energy_scale"] = energy_scale_;
  cp.scalars["energy_error"] = summary_.energy_error;
  for (std::size_t k = 0; k < hydro::limiter_names.size(); ++k)
    cp.scalars[limiter_key(k)] = static_cast<double>(summary_.limiter_steps[k]);
  cp.scalars["next_snapshot"] = next_snapshot_;
  cp.scalars["last.dt"] = last_.dt;
  cp.scalars["last.limiter"] = static_cast<double>(last_.limiter);
  cp.scalars["last.index"] = static_cast<double>(last_.index);
  const RunOutput::Position at = out_->checkpoint_position();
  cp.scalars["output.snapshots"] = static_cast<double>(at.snapshots);
  cp.arrays["output.segment_rows"] = at.segment_rows;
  cp.scalars["wall_seconds"] = wall_before_;  // the restarted run adds its own
  write_checkpoint(out_dir / "checkpoint.h5", cp);
}

Simulation::~Simulation() = default;

std::optional<double> Simulation::redshift() const {
  if (!cosmology_) return std::nullopt;
  return cosmology_->redshift_of_time(state_.t);
}

// The derived parameters of a peak run in physical units: what eqs (39)-(41) made of the
// input, for the reader of summary.json.
nlohmann::ordered_json Simulation::cosmology_summary() const {
  const setup::PeakCollapse pc = setup::peak_parameters(opts_);
  const double yr = units_.time_s() / cgs::yr, kpc = units_.length_cm / cgs::kpc;
  nlohmann::ordered_json c;
  c["model"] = cosmology_->name();
  c["h0_km_s_Mpc"] = opts_.cosmology.h0;
  c["t0_yr"] = cosmology_->age() * yr;
  c["z_i"] = pc.z_i;
  c["t_i_yr"] = pc.t_i * yr;
  c["z_c"] = pc.z_c;
  c["t_c_yr"] = pc.t_c * yr;
  c["delta_p"] = pc.delta_p;
  c["filter_ratio"] = pc.filter_ratio;
  c["filter_mass_msun"] = pc.filter_mass * units_.mass_g / cgs::M_sun;
  c["filter_radius_kpc"] = pc.filter_radius * kpc;
  c["r_min_kpc"] = setup::wall_radius(opts_) * kpc;
  return c;
}

hydro::Timestep Simulation::step() {
  const Clock::time_point start = Clock::now();
  hydro::Timestep dt = hydro::gas_timestep(state_.gas, dt_params_);
  if (has_dark_ && dt_params_.gravity)
    dt = hydro::min(dt, hydro::dark_timestep(state_.dark, dt_params_.c_dyn));  // eq (19)
  if (integrator_ && integrator_->needs_cooling_timestep())
    dt = hydro::min(dt, integrator_->cooling_timestep(state_.gas, cooling_redshift(state_.t),
                                                      dt_params_.c_cool));  // eq (21)
  if (std::isinf(dt.dt))
    throw NumericalError(fmt::format(
        "step {}, t = {:.10g}: no finite timestep: no criterion of eqs (19)-(22) binds; set "
        "[scheme] dt_max", state_.step, state_.t));
  if (!(dt.dt > 0.0))
    throw NumericalError(fmt::format(
        "step {}, t = {:.10g}: timestep dt = {} from criterion {} at shell {}: the state there is "
        "broken (or its values overflow)", state_.step, state_.t, dt.dt, limiter_name(dt.limiter),
        dt.index));
  // The last step lands on t_end: once the gas has frozen or accreted, eq (19) at the outer
  // edge alone allows steps of 0.4% of t0 (1e10 M_sun without freezing ended at z = -0.004).
  if (state_.t + dt.dt > opts_.run.t_end) dt.dt = opts_.run.t_end - state_.t;
  const Clock::time_point dynamics = Clock::now();
  summary_.wall_parts.timestep += std::chrono::duration<double>(dynamics - start).count();
  double energy_seconds = 0.0;
  auto energy = [this, &energy_seconds](GasState& gas, const hydro::ZoneWork& work, double h) {
    const Clock::time_point t0 = Clock::now();
    advance_energy(gas, work, h);
    energy_seconds += seconds_since(t0);
  };
  if (has_dark_) {
    // The dark kick and drift run after the gas drift, on the same dt^n and dt^{n+1/2}, then
    // the interior masses of both components from one merge (gravity/shells.hpp).
    hydro::advance(
        state_, scheme_, dt.dt,
        [this, &dt](State& s) {
          gravity::dark_step(s, dt.dt, centre_);
          if (!scheme_.gravity) std::fill(s.dark.accel.begin(), s.dark.accel.end(), 0.0);
        },
        work_, energy);
  } else {
    hydro::advance(state_, scheme_, dt.dt, gravity::interior_mass_gas_only, work_, energy);
  }
  const Clock::time_point shells = Clock::now();
  summary_.wall_parts.dynamics += std::chrono::duration<double>(shells - dynamics).count() - energy_seconds;
  summary_.wall_parts.energy += energy_seconds;
  track_shells();
  if (freezing_) freeze_shells();
  if (opts_.boundary.accrete) accrete_onto_wall();
  summary_.wall_parts.shells += seconds_since(shells);
  ++summary_.limiter_steps[static_cast<std::size_t>(dt.limiter)];
  return dt;
}

void Simulation::make_energy_solver() {
  if (!opts_.cooling.enabled || state_.gas.zones() == 0) return;
  cooling_ = cooling::make_cooling_model(opts_.cooling, opts_.gas.gamma);
  energy::IntegratorOptions o;
  o.name = opts_.energy.integrator;
  o.rtol = opts_.energy.rtol;
  o.atol_rel = opts_.energy.atol;
  o.max_internal_steps = opts_.energy.max_internal_steps;
  scales_ = cooling::CodeUnitScales::from(units_);
  integrator_ = energy::make_energy_integrator(o, *cooling_, scales_);
  cooling_->set_redshift(cooling_redshift(state_.t));
  const std::string& f = opts_.energy.freezing;
  freezing_ = f == "on" || (f == "auto" && o.name == "explicit");
  freeze_pending_.assign(dm0_.size(), 0.0);
}

// With [energy] freeze_lapse the flag is not final. A zone can meet t_cool < c_f t_dyn before
// its shock, when compression in the infall takes it to the peak of the cooling curve near
// 1e4 K (787 of the 865 zones frozen at 1e12 M_sun were flagged in their infall), and then be
// shocked to 1e8-1e9 K, with t_cool far above t_dyn. Kept, the flag freezes such gas hot once
// it is inside 1.1 r_min, and counts it as cooled: at 1e16-1e17 M_sun that is nearly all of M_c,
// which then grows with the number of shells (README, "Figs 11-12").
void Simulation::freeze_shells() {
  GasState& gas = state_.gas;
  const std::span<const double> end_rates = integrator_->end_rates();
  const bool lapse = opts_.energy.freeze_lapse;
  asked_.clear();
  want_rate_.clear();
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    double& pending = freeze_pending_[zone_id_[i]];
    if ((pending != 0.0 && !lapse) || !(gas.u[i] > 0.0)) continue;
    // Gas that has cooled (analysis/shell_events.hpp) qualifies too: cooling to the 1e4 K edge
    // of the curve takes it through t_cool << t_dyn, but a step can cross that phase (a stiff
    // integrator cools a shocked zone within one step), and at the edge t_cool is infinite, so
    // a check at the ends of steps alone leaves such gas to pile up on the wall in a sheet
    // whose Courant step goes to zero (design.md).
    if (!std::isnan(events_.t_cool()[zone_id_[i]])) {
      pending = 1.0;
      continue;
    }
    asked_.push_back(i);
    if (std::isnan(end_rates[i])) want_rate_.push_back(i);
  }
  // eq (21) without c_c, from the rate at the state the step ended in: the integrator's, where
  // it evaluated it on the way (per mass), else from one batch through its memo (the next
  // step's eq (21) and eq (14) start from this state and find the rates there).
  const std::span<const double> rates = integrator_->net_rates(gas.rho, gas.u, want_rate_);
  for (const std::size_t i : asked_) {
    double t_cool = std::numeric_limits<double>::infinity();  // where the gas heats
    if (const double rate = end_rates[i]; !std::isnan(rate)) {
      if (rate < 0.0) t_cool = gas.u[i] / -rate;
    } else if (rates[i] < 0.0) {
      t_cool = gas.rho[i] * gas.u[i] / -rates[i];
    }
    const double r = gas.r[i + 1];
    const double t_dyn = std::sqrt(pi * pi * r * r * r / (4.0 * gas.m[i + 1]));  // eq (19) without c_d
    double& pending = freeze_pending_[zone_id_[i]];
    const bool flagged = pending != 0.0;  // then lapse is on, and the rule reads T
    pending = sim::freeze_flag(flagged, flagged ? zone_temperature(i) : 0.0, t_cool, t_dyn,
                               opts_.energy.c_f, lapse) ? 1.0 : 0.0;
  }
  const double r_min = gas.r.front();
  const auto pending = [this](std::size_t i) { return freeze_pending_[zone_id_[i]] != 0.0; };
  do {
    while (gas.zones() > 1 && pending(0) && gas.r[1] < 1.1 * r_min) freeze_innermost_zone();
  } while (sink_through_cushion());
}

void Simulation::freeze_innermost_zone() {
  events_.freeze(zone_id_[0], state_.t, analysis::mean_interior_density(state_.gas, 1));
  remove_innermost_zone();
}

// Without freezing, gas that cools collapses onto the wall and piles up there in a sheet
// whose Courant step (eq 20) goes to zero as it thins (design.md). The wall is made a sink
// for such gas: a zone that is cold (below 1.2e4 K, the edge of the cooling curve) and lies on
// the wall thinner than accrete_width r_min has ended its collapse, and only its mass matters
// from then on, as in freezing; unlike freezing the gas is evolved all the way down, so
// nothing depends on c_f or on t_cool/t_dyn. The test is the temperature now, not the shell
// event "cooled": gas that lands on the sheet is stopped by its pressure rather than by the
// viscosity, so that it may record no shock (1e10 M_sun: three shells falling at 14 times the
// sound speed), or keep gaining viscous heat in the sheet's jitter faster than it radiates it,
// and then blocked the wall for all the gas above it (12 million steps and counting). The
// events, and with them M_s and M_c, are not changed by accretion: gas below 1e4 K radiates
// nothing more.
void Simulation::accrete_onto_wall() {
  GasState& gas = state_.gas;
  const double r_min = gas.r.front();
  const auto cold = [this](std::size_t i) { return zone_temperature(i) < analysis::kCooledTemperature; };
  do {
    while (gas.zones() > 1 && cold(0) && gas.r[1] - r_min < opts_.boundary.accrete_width * r_min)
      remove_innermost_zone();
  } while (sink_through_cushion());
}

// Gas can reach the wall hot (the first shells, heated further by the compressions at the
// wall) and stay hot at low density while the gas above it cools: a dense cold sheet then
// rests on a light hot cushion, which in three dimensions would be Rayleigh-Taylor unstable
// and let the cold gas through, but in one keeps it off the wall, so that it neither freezes
// nor accretes, and its Courant step (eq 20, a sheet 1e-7 of r_min thick) binds the run until
// the cushion cools: 96% of the 2.3 million steps of a 1e16 M_sun collapse. The interchange
// puts the cold zone at the wall below the cushion: each zone keeps its mass, density and u
// (so its volume and pressure), the cushion moves out by the sheet's volume, and the energy
// released (the sheet's fall through the cushion) is booked in E_frozen with the freezing it
// leads to. Only a sheet thinner than accrete_width r_min sinks, so that the cushion moves
// by no more than that, and only one at rest on it (see resting), so that gas still falling
// in is left to the hydrodynamics. The sheet must be cold now (below 1.2e4 K), as the wall's
// accretion asks, not have met the shell event "cooled": a sheet zone whose infall the
// sheet's own pressure stopped records its shock late or never, and at N_g = 5000 and 1e17
// M_sun such a zone on a lone hot innermost shell bound 5.1 million steps. The cushion may be
// flagged to freeze (it met t_cool < c_f t_dyn on its way in, before its shock heated it).
bool Simulation::sink_through_cushion() {
  GasState& gas = state_.gas;
  if (gas.zones() < 2) return false;
  const std::size_t limit = std::min(static_cast<std::size_t>(opts_.boundary.cushion), gas.zones() - 1);
  double densest_below = 0.0;  // of zones 0 .. j-1
  std::size_t j = 1;
  for (; j <= limit; ++j) {
    densest_below = std::max(densest_below, gas.rho[j - 1]);
    if (densest_below < gas.rho[j] && gas.r[j + 1] - gas.r[j] < opts_.boundary.accrete_width * gas.r.front() &&
        zone_temperature(j) < analysis::kCooledTemperature && resting(gas, j))
      break;
  }
  if (j > limit) return false;
  const analysis::Energies before = analysis::energies(state_, scheme_.gravity, scheme_.p_ext);
  const double sheet = cube(gas.r[j + 1]) - cube(gas.r[j]);  // its volume over 4 pi / 3
  for (auto* zone : {&gas.dm, &gas.rho, &gas.u, &gas.p, &gas.q}) move_to_front(*zone, j);
  move_to_front(zone_id_, j);
  move_to_front(temperature_, j);
  if (integrator_) integrator_->move_zone_to_front(j);
  for (std::size_t k = j; k >= 1; --k) gas.r[k] = std::cbrt(cube(gas.r[k - 1]) + sheet);  // outside in
  book_rearrangement(before);
  ++sunk_zones_;
  return true;
}

void Simulation::book_rearrangement(const analysis::Energies& before) {
  GasState& gas = state_.gas;
  hydro::edge_masses(gas.dm, gas.dm_edge);
  if (has_dark_)
    gravity::interior_masses(state_);
  else
    gravity::interior_mass_gas_only(state_);
  hydro::edge_acceleration(gas, scheme_, gas.accel);
  const analysis::Energies after = analysis::energies(state_, scheme_.gravity, scheme_.p_ext);
  frozen_energy_ += before.total() - after.total();
}

void Simulation::remove_innermost_zone() {
  GasState& gas = state_.gas;
  const analysis::Energies before = analysis::energies(state_, scheme_.gravity, scheme_.p_ext);
  const double r_min = gas.r.front();
  if (integrator_) integrator_->remove_front_zones(1);
  // The zone that moves down to the wall keeps the temperature of the step's end, as every
  // other zone does: the wall's accretion and the cushion ask it next.
  if (temperature_.size() > 1) (void)zone_temperature(1);
  state_.core_mass += gas.dm.front();
  for (auto* edge : {&gas.r, &gas.v, &gas.m, &gas.dm_edge, &gas.accel}) edge->erase(edge->begin());
  for (auto* zone : {&gas.dm, &gas.rho, &gas.u, &gas.p, &gas.q}) zone->erase(zone->begin());
  zone_id_.erase(zone_id_.begin());
  if (!temperature_.empty()) temperature_.erase(temperature_.begin());  // the step's, kept in step
  gas.r.front() = r_min;  // the outer edge moves to the wall and stops there
  gas.v.front() = 0.0;
  gas.rho.front() = gas.dm.front() / (4.0 * pi / 3.0 * (cube(gas.r[1]) - cube(r_min)));
  hydro::equation_of_state(scheme_.gamma, gas.rho, gas.u, gas.p);
  book_rearrangement(before);
}

double Simulation::cooling_redshift(double t) const {
  return cosmology_ ? cosmology_->redshift_of_time(t) : 0.0;
}

void Simulation::advance_energy(GasState& gas, const hydro::ZoneWork& work, double dt) {
  if (!integrator_) {
    for (std::size_t i = 0; i < gas.zones(); ++i) gas.u[i] += work.work[i];  // eq (14)
    hold_preheated(gas);
    return;
  }
  // The rates at the redshift of mid-step.
  const energy::EnergyStep step{state_.t, dt, cooling_redshift(state_.t + 0.5 * dt), gas.u,
                                work.rho_old, gas.rho, work.work, gas.dm, {}};
  u_before_.assign(gas.u.begin(), gas.u.end());
  try {
    radiated_ += integrator_->advance(step);
  } catch (const NumericalError& e) {
    roll_back_step(gas, work, dt);
    throw NumericalError(fmt::format("step {}: {}", state_.step + 1, e.what()));
  }
  zone_radiated_.resize(gas.zones());
  for (std::size_t i = 0; i < gas.zones(); ++i)
    zone_radiated_[i] = (u_before_[i] + work.work[i]) - gas.u[i];
  hold_preheated(gas);
}

// "The gas is held at a finite temperature prior to shocking" (§5): set, not floored, so the
// infall's adiabatic compression does not heat it either. The energy the hold adds (or takes)
// is booked in E_rad as negative radiation, so E_tot still closes; the shell events (which
// read zone_radiated_) see only the cooling.
void Simulation::hold_preheated(GasState& gas) {
  const double temperature = opts_.gas.preheat_temperature;
  if (temperature <= 0.0) return;
  const double u_hold = cgs::k_B * temperature /
                        ((scheme_.gamma - 1.0) * opts_.gas.mu * cgs::m_p * units_.specific_energy_cgs());
  const std::vector<double>& t_shock = events_.t_shock();
  double added = 0.0;
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    if (!std::isnan(t_shock[zone_id_[i]])) continue;
    added += gas.dm[i] * (u_hold - gas.u[i]);
    gas.u[i] = u_hold;
  }
  radiated_ -= added;
}

// The integrator failed inside the step, after the drift: the last snapshot should show the
// state at t^n that the message names, not a mix. rho^n and u^n are kept; r^n and v^{n-1/2}
// follow from undoing eqs (10) and (9) (to rounding); q stays the step's q^{n+1}.
void Simulation::roll_back_step(GasState& gas, const hydro::ZoneWork& work, double dt) {
  const double dt_n = 0.5 * (state_.dt_prev + dt);  // eq (12)
  for (std::size_t i = 0; i < gas.edges(); ++i) {
    gas.r[i] -= gas.v[i] * dt;
    if (i > 0) gas.v[i] -= gas.accel[i] * dt_n;
  }
  gas.rho = work.rho_old;
  gas.u = u_before_;
  hydro::equation_of_state(scheme_.gamma, gas.rho, gas.u, gas.p);
}

double Simulation::temperature_of(std::size_t i) const {
  const GasState& gas = state_.gas;
  if (cooling_)
    return gas.u[i] > 0.0 ? cooling_->temperature(gas.rho[i] * scales_.density,
                                                  gas.u[i] * scales_.specific_energy)
                          : 0.0;
  const double u_to_T =
      (scheme_.gamma - 1.0) * opts_.gas.mu * cgs::m_p * units_.specific_energy_cgs() / cgs::k_B;
  return u_to_T * gas.u[i];
}

double Simulation::zone_temperature(std::size_t i) {
  double& T = temperature_[i];
  if (std::isnan(T)) T = temperature_of(i);
  return T;
}

void Simulation::compute_temperatures() {
  temperature_.resize(state_.gas.zones());
  for (std::size_t i = 0; i < temperature_.size(); ++i) temperature_[i] = temperature_of(i);
}

void Simulation::track_shells() {
  if (state_.gas.zones() == 0) return;
  temperature_.assign(state_.gas.zones(), std::numeric_limits<double>::quiet_NaN());
  events_.update(state_.gas, work_.rho_old, [this](std::size_t i) { return zone_temperature(i); },
                 zone_radiated_, state_.t, zone_id_);
}

void Simulation::write_shells() {
  if (dm0_.empty()) return;
  std::vector<double> m(dm0_.size());
  double inside = state_.core_mass;  // the mass inside the wall at t = 0 is in the core
  for (std::size_t z = 0; z < dm0_.size(); ++z) m[z] = (inside += dm0_[z]);
  const std::string M = unit_label("mass", units_.mass_g, "g");
  const std::string T = unit_label("time", units_.time_s(), "s");
  out_->write_shells({{"m", m, M},
                      {"dm", dm0_, M},
                      {"t_shock", events_.t_shock(), T},
                      {"t_cool", events_.t_cool(), T},
                      {"t_frozen", events_.t_frozen(), T},
                      {"rho_mean_shock", events_.rho_mean_shock(),
                       unit_label("density", units_.density_g_cm3(), "g/cm^3")}});
}

void Simulation::check_invariants() const {
  check_gas_invariants(state_);
  if (has_dark_) check_dark_invariants(state_);
}

void Simulation::write_snapshot() {
  const GasState& gas = state_.gas;
  // Velocities brought to t^n, as the energies are (analysis/energies.hpp).
  std::vector<double> v(gas.edges());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = gas.v[i] + 0.5 * state_.dt_prev * gas.accel[i];
  compute_temperatures();
  const std::vector<double>& T = temperature_;
  const std::string L = unit_label("length", units_.length_cm, "cm");
  const std::string V = unit_label("velocity", units_.velocity_cm_s(), "cm/s");
  const std::string M = unit_label("mass", units_.mass_g, "g");
  const std::string D = unit_label("density", units_.density_g_cm3(), "g/cm^3");
  const std::string E = unit_label("specific energy", units_.specific_energy_cgs(), "erg/g");
  const std::string P = unit_label("pressure", units_.pressure_cgs(), "erg/cm^3");
  std::vector<double> zone_id(gas.zones());
  for (std::size_t i = 0; i < zone_id.size(); ++i) zone_id[i] = static_cast<double>(zone_id_[i]);
  std::vector<Field> fields = {
      {"r", gas.r, L},         {"v", v, V},           {"m", gas.m, M},
      {"dm", gas.dm, M},       {"rho", gas.rho, D},   {"u", gas.u, E},
      {"p", gas.p, P},         {"q", gas.q, P},       {"T", T, "K"},
      {"id", zone_id, "-"},
  };
  std::vector<FieldGroup> groups;
  if (gas.edges() > 0) groups.push_back({"gas", fields});
  const DarkShells& dark = state_.dark;
  std::vector<double> v_dark(dark.size()), id(dark.size());
  for (std::size_t j = 0; j < dark.size(); ++j) {
    v_dark[j] = dark.v[j] + 0.5 * state_.dt_prev * dark.accel[j];
    id[j] = static_cast<double>(dark.id[j]);
  }
  if (has_dark_) {
    // In order of radius, as the arrays are kept; `id` is each shell's index at t = 0.
    groups.push_back({"dark",
                      {{"r", dark.r, L},
                       {"v", v_dark, V},
                       {"m", dark.m, M},
                       {"m_int", dark.m_int, M},
                       {"id", id, "-"}}});
  }
  write_shells();
  out_->write_snapshot(state_.t, redshift(), groups);
}

void Simulation::record_history(const hydro::Timestep& dt) {
  const analysis::Energies e = analysis::energies(state_, scheme_.gravity, scheme_.p_ext);
  const double s = analysis::entropy(state_.gas, scheme_.gamma);
  // Radiated energy has left the gas: it belongs to the total that is conserved.
  const double total = e.total() + radiated_ + frozen_energy_;
  const double error = std::abs(total - e0_.total()) / energy_scale_;
  summary_.energy_error = std::max(summary_.energy_error, error);
  std::vector<double> row = {state_.t};
  if (cosmology_) row.push_back(*redshift());
  row.insert(row.end(), {static_cast<double>(state_.step), dt.dt, static_cast<double>(dt.limiter),
                         e.kinetic, e.thermal, e.potential, radiated_, frozen_energy_, total, s,
                         static_cast<double>(dt.index), outer_radius(state_),
                         events_.shocked_mass(dm0_), events_.cooled_mass(dm0_)});
  out_->append_history(row);
}

void Simulation::declare_history() {
  const std::string T = unit_label("time", units_.time_s(), "s");
  const std::string E = unit_label("energy", units_.energy_erg(), "erg");
  out_->declare_history({{"t", T}});
  if (cosmology_) out_->declare_history({{"z", "-"}});
  out_->declare_history({{"step", "-"}, {"dt", T}});
  std::vector<std::string> names(hydro::limiter_names.begin(), hydro::limiter_names.end());
  out_->declare_history_code("limiter", names);
  out_->declare_history({{"E_kin", E},
                         {"E_th", E},
                         {"E_pot", E},
                         {"E_rad", E},
                         {"E_frozen", E},
                         {"E_tot", E},
                         {"S", unit_label("mass", units_.mass_g, "g") + " times k_B/(mu m_H)"},
                         {"limiter_shell", "-"},
                         {"r_out", unit_label("length", units_.length_cm, "cm")},
                         {"M_s", unit_label("mass", units_.mass_g, "g")},
                         {"M_c", unit_label("mass", units_.mass_g, "g")}});
}

RunSummary Simulation::run(const std::filesystem::path& out_dir) {
  const double every = opts_.output.snapshot_every;
  if (resumed_) {
    RunOutput::Position at;
    at.snapshots = resume_snapshots_;
    at.segment_rows = resume_segments_;
    out_ = std::make_unique<RunOutput>(RunOutput::resume(out_dir, to_toml(opts_), ONION_VERSION, at));
    declare_history();
  } else {
    out_ = std::make_unique<RunOutput>(out_dir, to_toml(opts_), ONION_VERSION);
    declare_history();
    next_snapshot_ = every > 0.0 ? every : std::numeric_limits<double>::infinity();
    write_snapshot();
    record_history(last_);
  }
  Progress progress(opts_.output.progress, opts_.run.t_end);
  hydro::Timestep& last = last_;
  double last_checkpoint_wall = 0.0;
  auto more_steps = [&] {
    return state_.t < opts_.run.t_end &&
           (opts_.run.max_steps == 0 || state_.step < opts_.run.max_steps);
  };
  auto checkpoint_due = [&] {
    const long steps = opts_.output.checkpoint_every_steps;
    const double wall = opts_.output.checkpoint_every;
    return (steps > 0 && state_.step % steps == 0) ||
           (wall > 0.0 && progress.wall_seconds() - last_checkpoint_wall >= wall);
  };
  try {
    while (more_steps()) {
      last = step();
      check_invariants();
      const Clock::time_point output = Clock::now();
      if (state_.step % opts_.output.history_every == 0) record_history(last);
      if (state_.t >= next_snapshot_ && more_steps()) {
        write_snapshot();
        while (next_snapshot_ <= state_.t) next_snapshot_ += every;
      }
      if (more_steps() && checkpoint_due()) {
        wall_before_ += progress.wall_seconds() - last_checkpoint_wall;
        last_checkpoint_wall = progress.wall_seconds();
        save_checkpoint(out_dir);
      }
      summary_.wall_parts.output += seconds_since(output);
      progress.update(state_.t, state_.step, last.dt, limiter_name(last.limiter), redshift());
    }
  } catch (const NumericalError& e) {
    summary_.status = "failed";
    summary_.failure = e.what();
  }
  progress.finish();
  if (state_.step % opts_.output.history_every != 0) record_history(last);
  write_snapshot();
  out_->flush_history();
  summary_.steps = state_.step;
  summary_.t = state_.t;
  summary_.wall_seconds = wall_before_ + progress.wall_seconds() - last_checkpoint_wall;
  const double gas_mass = total_mass(state_.gas);
  summary_.entropy_change =
      gas_mass > 0.0 ? (analysis::entropy(state_.gas, scheme_.gamma) - s0_) / gas_mass : 0.0;
  write_summary(out_dir);
  if (summary_.status != "ok") throw NumericalError(summary_.failure);
  return summary_;
}

void Simulation::write_summary(const std::filesystem::path& out_dir) const {
  auto limiters = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < hydro::limiter_names.size(); ++k)
    limiters[std::string(hydro::limiter_names[k])] = summary_.limiter_steps[k];
  nlohmann::ordered_json inputs;
  inputs["profile"] = opts_.initial.profile;
  inputs["n_shells"] = opts_.initial.n_shells;
  inputs["n_dark_shells"] = opts_.dark.n_shells;
  inputs["omega_b"] = opts_.cosmology.omega_b;
  inputs["gamma"] = opts_.gas.gamma;
  inputs["t_end"] = opts_.run.t_end;
  inputs["input_file"] = source_file_.empty() ? opts_.source_file : source_file_;
  nlohmann::ordered_json s;
  s["name"] = opts_.run.name;
  s["onion_version"] = std::string(ONION_VERSION);
  s["status"] = summary_.status;
  if (!summary_.failure.empty()) s["failure"] = summary_.failure;
  s["inputs"] = inputs;
  s["cooling"] = integrator_ != nullptr;
  s["integrator"] = integrator_ ? std::string(integrator_->name()) : std::string("adiabatic");
  s["radiated_energy"] = radiated_;
  s["freezing"] = freezing_;
  s["frozen_energy"] = frozen_energy_;
  // The zones removed at the wall were frozen (§2.4) or, with [boundary] accrete, absorbed.
  const auto t_frozen = events_.t_frozen();
  const auto frozen = std::count_if(t_frozen.begin(), t_frozen.end(), [](double t) { return !std::isnan(t); });
  const auto removed = static_cast<long>(dm0_.size() - zone_id_.size());
  s["frozen_zones"] = static_cast<long>(frozen);
  s["accreted_zones"] = removed - static_cast<long>(frozen);
  s["sunk_zones"] = sunk_zones_;
  if (integrator_) {
    auto stats = nlohmann::ordered_json::object();
    for (const auto& [name, value] : integrator_->stats().named()) stats[std::string(name)] = value;
    s["solver_stats"] = stats;
  }
  s["steps"] = summary_.steps;
  s["t"] = summary_.t;
  s["wall_seconds"] = summary_.wall_seconds;
  nlohmann::ordered_json parts;
  parts["timestep"] = summary_.wall_parts.timestep;
  parts["dynamics"] = summary_.wall_parts.dynamics;
  parts["energy"] = summary_.wall_parts.energy;
  parts["shells"] = summary_.wall_parts.shells;
  parts["output"] = summary_.wall_parts.output;
  s["wall_seconds_parts"] = parts;
  s["energy_error"] = summary_.energy_error;
  s["entropy_change_per_mass"] = summary_.entropy_change;
  s["limiter_steps"] = limiters;
  s["core_mass"] = state_.core_mass;
  s["dark_shells"] = static_cast<long>(state_.dark.size());
  nlohmann::ordered_json masses;
  const double msun = units_.mass_g / cgs::M_sun;
  masses["shocked"] = events_.shocked_mass(dm0_);
  masses["cooled"] = events_.cooled_mass(dm0_);
  masses["cooled_within_dynamical_time"] = events_.cooled_mass_within_dynamical_time(dm0_);
  masses["frozen"] = events_.frozen_mass(dm0_);
  std::vector<bool> left(dm0_.size(), true);
  for (const std::size_t id : zone_id_) left[id] = false;
  double removed_mass = 0.0;
  for (std::size_t z = 0; z < dm0_.size(); ++z)
    if (left[z]) removed_mass += dm0_[z];
  masses["accreted"] = removed_mass - events_.frozen_mass(dm0_);
  masses["gas"] = std::accumulate(dm0_.begin(), dm0_.end(), 0.0);
  masses["unit_msun"] = msun;
  s["shell_masses"] = masses;
  if (cosmology_) {
    s["z"] = *redshift();
    s["cosmology"] = cosmology_summary();
  }
  write_text_atomic(out_dir / "summary.json", json_text(s));
}

}  // namespace onion
