#include "onion/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "onion/analysis/virial.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/energy/preheat.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/io/json.hpp"
#include "onion/io/run_output.hpp"
#include "onion/io/text_file.hpp"
#include "onion/problems/problem.hpp"
#include "onion/setup/config.hpp"
#include "onion/sim/block_steps.hpp"
#include "onion/sim/invariants.hpp"
#include "onion/sim/phase_clock.hpp"
#include "onion/sim/progress.hpp"
#include "onion/sim/stop_request.hpp"

namespace onion {

namespace {

std::string limiter_name(hydro::Limiter l) {
  return std::string(hydro::limiter_names[static_cast<std::size_t>(l)]);
}

// The shells' data, not their sort's workspace.
void copy_dark_shells(const DarkShells& from, DarkShells& to) {
  to.r = from.r;
  to.v = from.v;
  to.m = from.m;
  to.m_int = from.m_int;
  to.accel = from.accel;
  to.id = from.id;
}

double total_mass(const GasState& gas) {
  return std::accumulate(gas.dm.begin(), gas.dm.end(), 0.0);
}

// The wall's rules of the input; freezing is resolved with the integrator (make_energy_solver).
boundary::WallRules wall_rules(const Options& o) {
  return {.freeze = false,
          .accrete = o.boundary.accrete,
          .accrete_width = o.boundary.accrete_width,
          .cushion = o.boundary.cushion,
          .c_f = o.energy.c_f,
          .freeze_lapse = o.energy.freeze_lapse};
}

}  // namespace

Simulation::Simulation(Options opts, State state)
    : opts_(std::move(opts)),
      units_(problems::run_units(opts_)),
      wall_rules_(wall_rules(opts_)),
      scheme_(problems::scheme_params(opts_)),
      dt_params_(problems::timestep_params(opts_)),
      centre_(problems::dark_centre(opts_)),
      state_(std::move(state)),
      temperatures_([this](std::size_t i) { return temperature_of(i); }) {
  if (problems::has_redshift(opts_)) {
    cosmology_ = problems::run_cosmology(opts_);
    t_collapse_ = problems::of(opts_).collapse_time(opts_);
  }
  if (opts_.scheme.timesteps == Timesteps::block) block_ = std::make_unique<sim::BlockSteps>();
}

Simulation::Simulation(Options opts) : Simulation(opts, problems::initial_state(opts)) {
  has_dark_ = state_.dark.size() > 0;
  wall_.emplace(state_, zones_, temperatures_, scheme_, has_dark_);
  events_ = analysis::ShellEvents(state_.gas.zones());
  events_.register_zone_arrays(zones_);
  dm0_ = state_.gas.dm;
  make_energy_solver();
  e0_ = analysis::energies(state_, scheme_);
  s0_ = analysis::entropy(state_.gas, scheme_.gamma);
  const double scale = e0_.kinetic + e0_.thermal + std::abs(e0_.potential);
  energy_scale_ = scale > 0.0 ? scale : 1.0;
}

Simulation::~Simulation() = default;

std::optional<double> Simulation::redshift() const {
  if (!cosmology_) return std::nullopt;
  return cosmology_->redshift_of_time(state_.t);
}

RunSummary::Virial Simulation::virial_now() const {
  RunSummary::Virial v;
  v.t = state_.t;
  v.z = cosmology_->redshift_of_time(v.t);
  v.delta = cosmology_->virial_overdensity(v.z);
  if (const auto sphere =
          analysis::virial_sphere(state_, v.delta * cosmology_->critical_density(v.t))) {
    v.r = sphere->r;
    v.m = sphere->m;
    v.v_c = sphere->v_c;
  }
  return v;
}

void Simulation::note_collapse(double t_before) {
  if (t_collapse_ && t_before < *t_collapse_ && state_.t >= *t_collapse_)
    summary_.virial_collapse = virial_now();
}

// eqs (18)-(22): the smallest of the criteria over every gas edge and zone and dark shell,
// landing the last step on t_end.
hydro::Timestep Simulation::choose_timestep() {
  hydro::Timestep dt = hydro::gas_timestep(state_.gas, dt_params_);
  if (has_dark_ && dt_params_.gravity)
    dt = hydro::min(dt, hydro::dark_timestep(state_.dark, dt_params_.c_dyn));  // eq (19)
  if (integrator_ && integrator_->needs_cooling_timestep())
    dt = hydro::min(dt, integrator_->cooling_timestep(state_.gas, cooling_redshift(state_.t),
                                                      dt_params_.c_cool));  // eq (21)
  if (std::isinf(dt.dt))
    throw NumericalError(fmt::format(
        "step {}, t = {:.10g}: no finite timestep: no criterion of eqs (19)-(22) binds; set "
        "[scheme] dt_max",
        state_.step, state_.t));
  if (!(dt.dt > 0.0))
    throw NumericalError(fmt::format(
        "step {}, t = {:.10g}: timestep dt = {} from criterion {} at shell {}: the state there is "
        "broken (or its values overflow)",
        state_.step, state_.t, dt.dt, limiter_name(dt.limiter), dt.index));
  // The last step lands on t_end: once the gas has frozen or accreted, eq (19) at the outer
  // edge alone allows steps of 0.4% of t0 (1e10 M_sun without freezing ended at z = -0.004).
  if (state_.t + dt.dt > opts_.run.t_end) dt.dt = opts_.run.t_end - state_.t;
  return dt;
}

// §2.3's order: the step of eqs (9)-(17), then what looks at the state it ends in.
hydro::Timestep Simulation::step() {
  if (block_) return block_step();
  summary_.zone_updates += static_cast<long>(state_.gas.zones());
  summary_.edge_updates += static_cast<long>(state_.gas.edges() > 0 ? state_.gas.edges() - 1 : 0);
  summary_.dark_updates += static_cast<long>(state_.dark.size());
  RunSummary::Parts& parts = summary_.wall_parts;
  sim::PhaseClock clock(parts.timestep);
  if (integrator_) integrator_->begin_step(state_.gas.u);  // u^n until the energy update
  const hydro::Timestep dt = choose_timestep();
  clock.enter(parts.dynamics);
  GasState& gas = state_.gas;
  if (scheme_.compatible) {
    compatible_motion(dt.dt);
  } else {
    hydro::kick(gas, 0.5 * (state_.dt_prev + dt.dt), scheme_.t_relax);  // eqs (9), (12)
    hydro::drift(gas, dt.dt);                                           // eq (10)
    hydro::update_zones_work(gas, scheme_, work_);  // eqs (11), (15) and the work of eq (14)
  }
  clock.enter(parts.energy);
  advance_energy(gas, work_, dt.dt);  // eq (14), or an integrator with cooling
  clock.enter(parts.dynamics);
  hydro::equation_of_state(scheme_.gamma, gas.rho, gas.u, gas.p);  // eq (4)
  if (has_dark_ && !scheme_.compatible) {
    // The dark kick and drift (eqs 16-17) on the same dt^n and dt^{n+1/2}, then the interior
    // masses of both components from one merge (gravity/shells.hpp).
    gravity::dark_step(state_, 0.5 * (state_.dt_prev + dt.dt), dt.dt, centre_,
                       scheme_.lambda);  // eq (12)
    if (!scheme_.gravity) std::fill(state_.dark.accel.begin(), state_.dark.accel.end(), 0.0);
  } else if (!has_dark_) {
    gravity::interior_mass_gas_only(state_);
  }
  // a^{n+1} for the next kick (compatible_step left a^{n+1/2}, which it does not reuse).
  if (!scheme_.compatible) hydro::edge_acceleration(gas, scheme_, gas.accel);
  state_.advance_clock(dt.dt);
  clock.enter(parts.shells);
  track_shells();
  apply_inner_wall();
  ++summary_.limiter_steps[static_cast<std::size_t>(dt.limiter)];
  return dt;
}

// The motion of the compatible update, gas and dark shells alike midpoint steps from velocities
// at t^n: the interior masses of t^{n+1/2} between the gas's two stages, from the dark shells'
// first half drift.
void Simulation::compatible_motion(double dt) {
  GasState& gas = state_.gas;
  const bool crossings = has_dark_ && scheme_.gravity;
  if (crossings) crossing_kicks_.find(state_, dt, centre_);
  hydro::compatible_predict(gas, scheme_, dt, work_, compatible_);
  if (has_dark_) {
    if (integrator_) {  // only an energy solve can fail the step, and its undo needs t^n
      copy_dark_shells(state_.dark, dark_before_);
      core_before_ = state_.core_mass;
    }
    gravity::dark_step(state_, 0.0, 0.5 * dt, centre_, scheme_.lambda);
    if (!scheme_.gravity) std::fill(state_.dark.accel.begin(), state_.dark.accel.end(), 0.0);
  }
  if (crossings) crossing_kicks_.correct(state_);
  hydro::compatible_correct(gas, scheme_, dt, work_, compatible_);
  if (has_dark_) {
    gravity::dark_step(state_, dt, 0.5 * dt, centre_, scheme_.lambda);
    if (!scheme_.gravity) std::fill(state_.dark.accel.begin(), state_.dark.accel.end(), 0.0);
  }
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
  integrator_->register_zone_arrays(zones_);
  cooling_->set_redshift(cooling_redshift(state_.t));
  const Freezing f = opts_.energy.freezing;
  // auto: on where the paper's cooling timestep binds (explicit), as in the paper.
  wall_rules_.freeze =
      f == Freezing::on || (f == Freezing::automatic && integrator_->needs_cooling_timestep());
  freeze_flags_ = boundary::FreezeFlags(dm0_.size());
}

void Simulation::apply_inner_wall() {
  if (wall_rules_.freeze) freeze_flags_.update(*wall_, events_, *integrator_, wall_rules_);
  boundary::apply_wall_rules(*wall_, wall_rules_, &freeze_flags_, events_);
}

double Simulation::cooling_redshift(double t) const {
  return cosmology_ ? cosmology_->redshift_of_time(t) : 0.0;
}

void Simulation::advance_energy(GasState& gas, const hydro::ZoneWork& work, double dt) {
  if (!integrator_) {
    for (std::size_t i = 0; i < gas.zones(); ++i) gas.u[i] += work.work[i];  // eq (14)
  } else {
    // The rates at the redshift of mid-step.
    const energy::EnergyStep step{state_.t,
                                  dt,
                                  cooling_redshift(state_.t + 0.5 * dt),
                                  gas.u,
                                  work.rho_old,
                                  gas.rho,
                                  work.work,
                                  gas.dm,
                                  {},
                                  {},
                                  {}};
    u_before_.assign(gas.u.begin(), gas.u.end());
    try {
      radiated_ += integrator_->advance(step);
    } catch (const NumericalError& e) {
      // The last snapshot shows the state at t^n that the message names, not a mix: rho^n and
      // u^n are kept, r^n and v^{n-1/2} restored; q stays the step's q^{n+1}.
      if (scheme_.compatible) {
        hydro::undo_compatible_step(gas, compatible_);
        if (has_dark_) {
          copy_dark_shells(dark_before_, state_.dark);
          state_.core_mass = core_before_;
          gravity::interior_masses(state_, scheme_.lambda);
        }
      } else {
        hydro::undo_kick_drift(gas, 0.5 * (state_.dt_prev + dt), dt, scheme_.t_relax);
      }
      gas.rho = work.rho_old;
      gas.u = u_before_;
      hydro::equation_of_state(scheme_.gamma, gas.rho, gas.u, gas.p);
      throw NumericalError(fmt::format("step {}: {}", state_.step + 1, e.what()));
    }
    zone_radiated_.resize(gas.zones());
    for (std::size_t i = 0; i < gas.zones(); ++i)
      zone_radiated_[i] = (u_before_[i] + work.work[i]) - gas.u[i];
  }
  // The shell events (which read zone_radiated_) see only the cooling; the hold's energy is
  // booked in E_rad as negative radiation.
  if (opts_.gas.preheat_temperature > 0.0)
    radiated_ -= energy::hold_unshocked(gas, preheat_energy(), events_.t_shock(), wall_->ids());
}

double Simulation::preheat_energy() const {
  return cgs::k_B * opts_.gas.preheat_temperature /
         ((opts_.gas.gamma - 1.0) * opts_.gas.mu * cgs::m_p * units_.specific_energy_cgs());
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

void Simulation::track_shells() {
  if (state_.gas.zones() == 0) return;
  temperatures_.forget(state_.gas.zones());
  events_.update(
      state_.gas, work_.viscous_work, [this](std::size_t i) { return temperatures_(i); },
      zone_radiated_, state_.t, wall_->ids());
}

void Simulation::check_invariants() const {
  check_gas_invariants(state_);
  if (has_dark_) check_dark_invariants(state_);
}

void Simulation::write_snapshot() {
  io::ComputedArrays computed;
  const std::vector<double>& T = temperatures_.compute_all(state_.gas.zones());
  if (!dm0_.empty())
    out_->write_shells(io::shell_fields(dm0_, state_.core_mass, events_, units_, computed));
  out_->write_snapshot(state_.t, redshift(),
                       io::snapshot_groups(state_, T, wall_->ids(), has_dark_, scheme_.compatible,
                                           units_, computed));
}

void Simulation::record_history(const hydro::Timestep& dt) {
  const io::HistoryPoint point{.state = state_,
                               .z = redshift(),
                               .dt = dt,
                               .energies = analysis::energies(state_, scheme_),
                               .radiated = radiated_,
                               .frozen = wall_->frozen_energy(),
                               .entropy = analysis::entropy(state_.gas, scheme_.gamma),
                               .shocked_mass = events_.shocked_mass(dm0_),
                               .cooled_mass = events_.cooled_mass(dm0_)};
  const double error = std::abs(point.total() - e0_.total()) / energy_scale_;
  summary_.energy_error = std::max(summary_.energy_error, error);
  out_->append_history(io::history_row(point));
}

// A new run owns its folder: an earlier run's checkpoint left there could be restarted into
// a mix of both runs, and its summary would describe this run if it were killed.
void Simulation::remove_earlier_run(const std::filesystem::path& out_dir) {
  for (const char* file : {"checkpoint.h5", "checkpoint.toml", "summary.json"}) {
    std::error_code ec;
    std::filesystem::remove(out_dir / file, ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("cannot remove '{}': {}", (out_dir / file).string(), ec.message()));
  }
}

// A run that would make no step is a mistake in its input (a t_end in other units than the
// problem's clock, which starts at its own t_i), not a finished run.
void Simulation::check_makes_a_step() const {
  if (!resumed_ && !(state_.t < opts_.run.t_end))
    throw InputError(fmt::format(
        "run.t_end = {:.10g} is not after the start of the run, t = {:.10g} (code time; {})",
        opts_.run.t_end, state_.t,
        state_.t > 0.0 ? "the problem's clock starts there" : "the clock starts at 0"));
}

RunSummary Simulation::run(const std::filesystem::path& out_dir) {
  const double every = opts_.output.snapshot_every;
  check_makes_a_step();
  if (!resumed_) remove_earlier_run(out_dir);
  out_ = std::make_unique<RunOutput>(
      resumed_ ? RunOutput::resume(out_dir, to_toml(opts_), ONION_VERSION, output_position_)
               : RunOutput(out_dir, to_toml(opts_), ONION_VERSION));
  io::declare_history(*out_, io::history_columns(units_, cosmology_ != nullptr));
  if (!resumed_) {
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
  auto checkpoint = [&] {
    wall_before_ += progress.wall_seconds() - last_checkpoint_wall;
    last_checkpoint_wall = progress.wall_seconds();
    save_checkpoint(out_dir);
    wall_limit_.checkpoint_took(progress.wall_seconds() - last_checkpoint_wall);
  };
  auto stop = [&](const std::string& why) {
    summary_.status = "interrupted";
    summary_.note = fmt::format("{} at step {}, t = {:.10g}", why, state_.step, state_.t);
  };
  try {
    while (more_steps()) {
      // Clock reads in the loop only for a run with a wall-clock limit.
      const double step_start = wall_limit_.set() ? progress.wall_seconds() : 0.0;
      if (state_.gas.zones() == 0 && state_.dark.size() == 0) {
        // Nothing bounds the timestep of an empty run, and nothing would change.
        summary_.note =
            fmt::format("all shells absorbed or removed at the wall by step {}, t = {:.10g}",
                        state_.step, state_.t);
        break;
      }
      const double t_before = state_.t;
      last = step();
      check_invariants();
      note_collapse(t_before);
      // The output clock runs only around output done: two clock reads a step cost more
      // than the history rows of a run with history_every > 1.
      const bool history_due = state_.step % opts_.output.history_every == 0;
      const bool snapshot_due = state_.t >= next_snapshot_ && more_steps();
      if (history_due || snapshot_due) {
        const sim::PhaseClock clock(summary_.wall_parts.output);
        if (history_due) record_history(last);
        if (snapshot_due) {
          write_snapshot();
          while (next_snapshot_ <= state_.t) next_snapshot_ += every;
        }
      }
      if (more_steps() && checkpoint_due()) {
        const sim::PhaseClock clock(summary_.wall_parts.output);
        checkpoint();
      }
      progress.update(state_.t, state_.step, last.dt, limiter_name(last.limiter), redshift());
      if (const int signal = sim::stop_signal(); signal != 0 && more_steps()) {
        // A checkpoint here lets --restart (and a resumed sweep) lose nothing of the run.
        if (opts_.output.checkpoint_every > 0.0 || opts_.output.checkpoint_every_steps > 0)
          checkpoint();
        stop("interrupted by " + sim::signal_name(signal));
        break;
      }
      if (wall_limit_.set()) {
        wall_limit_.step_took(progress.wall_seconds() - step_start);
        if (more_steps() && wall_limit_.reached(sim::WallLimit::Clock::now(),
                                                static_cast<long>(out_->snapshots_written()))) {
          checkpoint();  // the limit is there to be continued from
          stop("stopped before the wall-clock limit --wall-limit " + wall_limit_.text());
          break;
        }
      }
    }
  } catch (const NumericalError& e) {
    summary_.status = "failed";
    summary_.failure = e.what();
  }
  progress.finish();
  {
    const sim::PhaseClock clock(summary_.wall_parts.output);
    if (state_.step % opts_.output.history_every != 0) record_history(last);
    write_snapshot();
    out_->finish();
  }
  summary_.steps = state_.step;
  summary_.t = state_.t;
  if (cosmology_) summary_.virial_end = virial_now();
  summary_.wall_seconds = wall_before_ + progress.wall_seconds() - last_checkpoint_wall;
  const double gas_mass = total_mass(state_.gas);
  summary_.entropy_change =
      gas_mass > 0.0 ? (analysis::entropy(state_.gas, scheme_.gamma) - s0_) / gas_mass : 0.0;
  write_summary(out_dir);
  if (summary_.status == "failed") throw NumericalError(summary_.failure);
  return summary_;
}

void Simulation::write_summary(const std::filesystem::path& out_dir) const {
  const nlohmann::ordered_json summary =
      io::summary_json({.options = opts_,
                        .input_file = source_file_.empty() ? opts_.source_file : source_file_,
                        .summary = summary_,
                        .state = state_,
                        .units = units_,
                        .dm0 = dm0_,
                        .events = events_,
                        .zone_ids = wall_->ids(),
                        .frozen_energy = wall_->frozen_energy(),
                        .sunk_zones = wall_->sunk_zones(),
                        .radiated = radiated_,
                        .freezing = wall_rules_.freeze,
                        .integrator = integrator_ ? integrator_->name() : std::string_view(),
                        .solver_stats = integrator_ ? integrator_->stats() : energy::SolverStats{},
                        .z = redshift()});
  write_text_atomic(out_dir / "summary.json", json_text(summary));
}

}  // namespace onion
