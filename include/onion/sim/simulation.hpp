#pragma once
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "onion/analysis/energies.hpp"
#include "onion/analysis/shell_events.hpp"
#include "onion/boundary/inner_wall.hpp"
#include "onion/boundary/wall_zones.hpp"
#include "onion/cooling/cooling_model.hpp"
#include "onion/core/cosmology.hpp"
#include "onion/core/state.hpp"
#include "onion/core/units.hpp"
#include "onion/core/zone_registry.hpp"
#include "onion/energy/integrator.hpp"
#include "onion/gravity/crossings.hpp"
#include "onion/gravity/shells.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/levels.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/input/options.hpp"
#include "onion/io/checkpoint.hpp"
#include "onion/io/run_output.hpp"
#include "onion/io/run_report.hpp"
#include "onion/sim/wall_limit.hpp"

namespace onion {

namespace sim {
struct BlockSteps;
}

// Owns the options, the state and the outputs of one run, and runs the step loop of
// design.md §2: timestep -> gas step (with the dark shells and the interior masses of both
// inside it) -> invariants -> diagnostics -> output on cadence. A run may have gas only, dark
// shells only ([initial] n_shells = 0) or both.
class Simulation {
 public:
  // Builds the initial state from `opts`; writes nothing until run().
  explicit Simulation(Options opts);
  // Continues the run saved in `checkpoint` (opts: its options, with at most the changes that
  // setup/config.hpp's changes_physics allows); run() then resumes its output folder.
  Simulation(Options opts, const Checkpoint& checkpoint);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Throws InputError if a fresh run would make no step (run.t_end not after its start).
  void check_makes_a_step() const;
  // Runs to [run] t_end (or max_steps), writing out_dir/run.h5 and out_dir/summary.json.
  // A numerical failure writes a last snapshot and the summary first, then is rethrown. A stop
  // signal (sim/stop_request.hpp) ends the run after its step the same way, with a checkpoint
  // if the run writes them, and returns the summary with status "interrupted". Checks
  // check_makes_a_step() first.
  RunSummary run(const std::filesystem::path& out_dir);
  // A wall-clock limit for run(): it ends the run as a stop signal does, always with a
  // checkpoint, once the limit is near (sim/wall_limit.hpp); the summary's note says so.
  void set_wall_limit(sim::WallLimit limit) { wall_limit_ = std::move(limit); }

  // One step of the loop, without output: for tests and benchmarks.
  hydro::Timestep step();

  [[nodiscard]] const State& state() const { return state_; }
  [[nodiscard]] const Options& options() const { return opts_; }
  [[nodiscard]] const analysis::ShellEvents& shell_events() const { return events_; }
  // The redshift of the current time in a run with a cosmological clock (the peak profile).
  [[nodiscard]] std::optional<double> redshift() const;
  // The virial sphere now (a run with a cosmological clock), and where the step from
  // `t_before` crossed the collapse time, the summary's record of it.
  [[nodiscard]] RunSummary::Virial virial_now() const;
  void note_collapse(double t_before);

 private:
  // What both public constructors share: the run's parameters from `opts`, and `state`.
  Simulation(Options opts, State state);
  [[nodiscard]] hydro::Timestep choose_timestep();
  void write_snapshot();
  void record_history(const hydro::Timestep& dt);
  void check_invariants() const;
  void write_summary(const std::filesystem::path& out_dir) const;
  static void remove_earlier_run(const std::filesystem::path& out_dir);
  // The gas's energy over a step: the work of eq (14) (the integrators add cooling here).
  void compatible_motion(double dt);
  void advance_energy(GasState& gas, const hydro::ZoneWork& work, double dt);
  void track_shells();
  // With [cooling] enabled: the cooling model and the [energy] integrator; else nothing.
  void make_energy_solver();
  // The redshift of the rates at time t: the run's clock, or z = 0 without one.
  [[nodiscard]] double cooling_redshift(double t) const;
  // The temperature of zone i (K): through the cooling model's equilibrium mu with cooling
  // on, through [gas] mu without.
  [[nodiscard]] double temperature_of(std::size_t i) const;
  // [gas] preheat_temperature as a specific energy, through [gas] mu.
  [[nodiscard]] double preheat_energy() const;
  // sim/simulation_block.cpp: [scheme] timesteps = "block".
  hydro::Timestep block_step();
  void block_tick();
  void start_next_steps();
  void book_tick_time(double seconds);
  int level_of(double limit, int hint);
  void start_levels();
  void next_zone_levels(std::size_t first);
  void next_edge_levels();
  void finish_zones(std::span<const std::size_t> ended);
  // sim/simulation_block_dark.cpp: dark shells on block timesteps.
  void start_dark_block();
  void arrive_dark_shells();
  void step_dark_shells();
  void start_dark_steps();
  void end_dark_block();
  // eq (21) of the listed zones into block_->cool_limit (explicit integrator only), and each
  // zone's own limit with it.
  void zone_cooling_limits(std::span<const std::size_t> zones, double redshift);
  [[nodiscard]] double zone_step_limit(std::size_t z) const;
  // The rules at the inner wall at the end of a step (boundary/inner_wall.hpp).
  void apply_inner_wall();
  // sim/simulation_checkpoint.cpp
  void save_checkpoint(const std::filesystem::path& out_dir);
  template <class Fields>
  void checkpoint_fields(Fields& f);

  Options opts_;
  Units units_;
  std::optional<double> t_collapse_;                // the problem's collapse time, where it has one
  std::unique_ptr<Cosmology> cosmology_;            // null unless the run has a cosmological clock
  std::unique_ptr<cooling::CoolingModel> cooling_;  // null without cooling
  cooling::CodeUnitScales scales_;                  // code units <-> cgs of its rates
  std::unique_ptr<energy::EnergyIntegrator> integrator_;  // null without cooling
  // Energy radiated since the start, code units (E_rad), less what the pre-heating put in.
  double radiated_ = 0.0;
  boundary::WallRules wall_rules_;
  boundary::FreezeFlags freeze_flags_;  // with freezing on
  hydro::SchemeParams scheme_;
  hydro::TimestepParams dt_params_;
  gravity::DarkCentre centre_;
  bool has_dark_ = false;  // the run started with dark shells (some may be absorbed later)
  State state_;
  ZoneRegistry zones_;  // every per-zone array that moves with its zone at the wall
  boundary::ZoneTemperatures temperatures_;  // of the step's end
  // The gas zones the wall's rules remove and reorder, with their ids at t = 0 and E_frozen.
  std::optional<boundary::WallZones> wall_;
  hydro::ZoneWork work_;                   // rho^n and the work of eq (14) of the last step
  hydro::CompatibleScratch compatible_;    // with [scheme] energy_update = "compatible"
  gravity::CrossingKicks crossing_kicks_;  // the same, with dark shells and gravity
  DarkShells dark_before_;                 // the dark shells at t^n of a compatible step (scratch)
  double core_before_ = 0.0;               // and the core's mass
  std::vector<double> u_before_;           // u^n of the step being taken (scratch)
  std::vector<double> zone_radiated_;      // specific energy each zone radiated in the last step
  analysis::ShellEvents events_;           // shock, cooling and freezing of every gas shell
  std::vector<double> dm0_;                // gas zone masses by index at t = 0
  analysis::Energies e0_;
  double s0_ = 0.0;
  double energy_scale_ = 1.0;
  RunSummary summary_;
  std::unique_ptr<RunOutput> out_;
  // Where the step loop stands besides the State: all of it goes into checkpoints.
  double next_snapshot_ = 0.0;
  hydro::Timestep last_{0.0, hydro::Limiter::maximum, 0};
  double wall_before_ = 0.0;  // wall seconds of the run before its last restart
  sim::WallLimit wall_limit_;
  bool resumed_ = false;
  RunOutput::Position output_position_;  // where the output stood at the last checkpoint
  std::string source_file_;
  std::unique_ptr<sim::BlockSteps> block_;  // with block timesteps: their scratch
};

}  // namespace onion
