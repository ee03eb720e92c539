#pragma once
// What a run writes, built from plain data: the datasets of a snapshot and of /shells, the
// history's columns and rows (run.h5, design.md §3) and summary.json. sim::Simulation decides
// only when each is written.
#include <array>
#include <cstddef>
#include <deque>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "onion/analysis/energies.hpp"
#include "onion/analysis/shell_events.hpp"
#include "onion/core/state.hpp"
#include "onion/core/units.hpp"
#include "onion/energy/integrator.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/input/options.hpp"
#include "onion/io/run_output.hpp"

namespace onion {

// What a finished (or failed) run reports; also the content of summary.json.
struct RunSummary {
  std::string status = "ok";  // "ok", "failed" or "interrupted"
  std::string failure;        // the message of a numerical failure
  std::string note;           // why a run that did not fail ended early, if it did
  long steps = 0;
  double t = 0.0;
  double wall_seconds = 0.0;
  double energy_error = 0.0;    // max |E_tot - E_tot(0)| / (K + U + |W|)(0) over the history
  double entropy_change = 0.0;  // (S - S(0)) / M_gas at the end
  std::array<long, hydro::limiter_names.size()> limiter_steps{};
  // Steps of single zones, edges and dark shells (global timesteps: every one each step).
  long zone_updates = 0, edge_updates = 0, dark_updates = 0;
  // Block timesteps, by level k (steps of a block's length / 2^k): the ticks at which steps of
  // the level ended, its zone, edge and dark shell steps, the code time its zones' steps
  // spanned, and its wall seconds (each tick's shared among the steps that ended in it).
  struct Level {
    long steps = 0, zone_updates = 0, edge_updates = 0;
    double zone_time = 0.0, wall_seconds = 0.0;
    long dark_updates = 0;
  };
  std::vector<Level> levels;
  Level& level(int k) {
    const auto i = static_cast<std::size_t>(k);
    if (levels.size() <= i) levels.resize(i + 1);
    return levels[i];
  }
  // Wall seconds in each part of the step loop (since the last restart): eqs (18)-(22), the
  // gas and dark-matter step without the energy, the energy integrator, shell events and
  // freezing, outputs and checkpoints.
  struct Parts {
    double timestep = 0.0, dynamics = 0.0, energy = 0.0, shells = 0.0, output = 0.0;
  } wall_parts;
  // The virial sphere (analysis/virial.hpp) where the first step ends at or past the problem's
  // collapse time, and at the run's end: time, redshift, Delta_vir, r_vir, M_vir and V_c in code
  // units; t NaN: not reached, r NaN: no virial sphere there.
  struct Virial {
    double t = std::numeric_limits<double>::quiet_NaN(), z = t, delta = t, r = t, m = t, v_c = t;
  };
  Virial virial_collapse, virial_end;
};

namespace io {

// The arrays computed for an output (velocities brought to t^n, ids as doubles), kept alive
// here while the Fields that point into them are written.
class ComputedArrays {
 public:
  std::span<const double> keep(std::vector<double> values) {
    return arrays_.emplace_back(std::move(values));
  }

 private:
  std::deque<std::vector<double>> arrays_;  // a deque never moves what it holds
};

// A snapshot's groups: "gas" if the run has gas (T: each zone's temperature in K; zone_ids:
// each zone's index at t = 0), "dark" if it started with dark shells. Velocities are at t^n,
// as the energies' are (analysis/energies.hpp): brought there from t^{n-1/2} (the paper's
// update), or as they are where they already are (`synchronous`: the compatible update, on
// global or block steps).
[[nodiscard]] std::vector<FieldGroup> snapshot_groups(const State& state,
                                                      std::span<const double> temperatures,
                                                      std::span<const std::size_t> zone_ids,
                                                      bool has_dark, bool synchronous,
                                                      const Units& units, ComputedArrays& computed);

// /shells: every gas shell by its index at t = 0 (dm0 its mass), with the mass inside it at
// t = 0 (core_mass: what was inside the wall then) and the times of its events.
[[nodiscard]] std::vector<Field> shell_fields(std::span<const double> dm0, double core_mass,
                                              const analysis::ShellEvents& events,
                                              const Units& units, ComputedArrays& computed);

// One history column: its name, its units, and for a code column (the timestep limiter) the
// names of its codes.
struct HistoryColumn {
  std::string name;
  UnitOf unit;
  std::vector<std::string> codes;
};

// The history's columns in the order of a row; z only in a run with a cosmological clock.
[[nodiscard]] std::vector<HistoryColumn> history_columns(const Units& units, bool has_redshift);
void declare_history(RunOutput& out, const std::vector<HistoryColumn>& columns);

// What one history row reports, at the end of the step that took dt.
struct HistoryPoint {
  const State& state;
  std::optional<double> z;
  hydro::Timestep dt;
  analysis::Energies energies;
  double radiated = 0.0;  // E_rad
  double frozen = 0.0;    // E_frozen
  double entropy = 0.0;   // S
  double shocked_mass = 0.0, cooled_mass = 0.0;

  // Radiated and frozen energy have left the gas: they belong to the total that is conserved.
  [[nodiscard]] double total() const { return energies.total() + radiated + frozen; }
};

// The row, one value per column of history_columns (z where the point has one).
[[nodiscard]] std::vector<double> history_row(const HistoryPoint& point);

// What summary.json reports besides RunSummary: the inputs, the state at the end and the
// bookkeeping of the energy and the inner wall.
struct SummaryInputs {
  const Options& options;
  std::string_view input_file;
  const RunSummary& summary;
  const State& state;
  const Units& units;
  std::span<const double> dm0;  // gas zone masses by index at t = 0
  const analysis::ShellEvents& events;
  std::span<const std::size_t> zone_ids;  // of the zones left: gas zone i is zone_ids[i] at t = 0
  double frozen_energy = 0.0;
  long sunk_zones = 0;
  double radiated = 0.0;
  bool freezing = false;
  std::string_view integrator = {};       // the [energy] integrator; "" without cooling
  energy::SolverStats solver_stats = {};  // the integrator's, with cooling
  std::optional<double> z = {};
};

// summary.json, its keys in the order they are written.
[[nodiscard]] nlohmann::ordered_json summary_json(const SummaryInputs& in);

}  // namespace io
}  // namespace onion
