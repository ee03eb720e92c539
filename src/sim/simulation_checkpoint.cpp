#include "onion/sim/simulation.hpp"

#include <string>
#include <utility>

#include "onion/io/checkpoint.hpp"
#include "onion/setup/config.hpp"
#include "onion/sim/checkpoint_fields.hpp"
#include "onion/sim/checkpoint_state.hpp"

// A run's checkpoint: State's fields (sim/checkpoint_state.cpp) and the loop's, listed once in
// checkpoint_fields for saving and restoring (sim/checkpoint_fields.hpp).
namespace onion {

namespace {
// The loop's own scalars in a checkpoint, beside those of State (sim/checkpoint_state.cpp).
std::string limiter_key(std::size_t k) {
  return "limiter_steps." + std::string(hydro::limiter_names[k]);
}
// The block timesteps' counts by level, as one array per count (none before they existed).
template <class Fields>
void level_fields(Fields& f, std::vector<RunSummary::Level>& levels) {
  std::vector<long> steps, zones, edges, dark;
  std::vector<double> zone_time, wall_seconds;
  if constexpr (Fields::reading) {
    if (!f.has_array("levels.steps")) return;
    f.values("levels.steps", steps);
    f.values("levels.zone_updates", zones);
    f.values("levels.edge_updates", edges);
    f.values("levels.zone_time", zone_time);
    f.values("levels.wall_seconds", wall_seconds);
    if (f.has_array("levels.dark_updates")) f.values("levels.dark_updates", dark);
    dark.resize(steps.size(), 0);  // none before dark shells took block steps
    levels.resize(steps.size());
    for (std::size_t k = 0; k < levels.size(); ++k)
      levels[k] = {steps.at(k),     zones.at(k),        edges.at(k),
                   zone_time.at(k), wall_seconds.at(k), dark.at(k)};
  } else {
    for (const RunSummary::Level& l : levels) {
      steps.push_back(l.steps);
      zones.push_back(l.zone_updates);
      edges.push_back(l.edge_updates);
      zone_time.push_back(l.zone_time);
      wall_seconds.push_back(l.wall_seconds);
      dark.push_back(l.dark_updates);
    }
    f.values("levels.steps", steps);
    f.values("levels.zone_updates", zones);
    f.values("levels.edge_updates", edges);
    f.values("levels.zone_time", zone_time);
    f.values("levels.wall_seconds", wall_seconds);
    f.values("levels.dark_updates", dark);
  }
}

}  // namespace

Simulation::Simulation(Options opts, const Checkpoint& cp)
    : Simulation(std::move(opts), unpack_state(cp)) {
  has_dark_ = cp.scalar("has_dark") != 0.0;  // the wall's bookkeeping needs it first
  wall_.emplace(state_, zones_, temperatures_, scheme_, has_dark_);
  events_.register_zone_arrays(zones_);
  make_energy_solver();
  sim::CheckpointReader fields(cp);
  checkpoint_fields(fields);
  source_file_ = cp.source_file;
  resumed_ = true;
}

// The loop's own part of a checkpoint, beside State's (sim/checkpoint_state.cpp): one list for
// saving and restoring (sim/checkpoint_fields.hpp).
template <class Fields>
void Simulation::checkpoint_fields(Fields& f) {
  f.value("has_dark", has_dark_);
  f.values("shells.dm0", dm0_);
  wall_->checkpoint(f);
  events_.checkpoint(f, wall_->ids());
  f.values("freeze_pending", freeze_flags_.values());
  if (integrator_) integrator_->checkpoint(f);
  f.value("radiated", radiated_);
  f.value("e0.kinetic", e0_.kinetic);
  f.value("e0.thermal", e0_.thermal);
  f.value("e0.potential", e0_.potential);
  f.value("e0.external", e0_.external);
  f.value("s0", s0_);
  f.value("energy_scale", energy_scale_);
  f.value("energy_error", summary_.energy_error);
  for (std::size_t k = 0; k < hydro::limiter_names.size(); ++k) {
    // Checkpoints from before the acceleration criterion have no count for it.
    if (k == static_cast<std::size_t>(hydro::Limiter::acceleration))
      f.optional_value(limiter_key(k), summary_.limiter_steps[k]);
    else
      f.value(limiter_key(k), summary_.limiter_steps[k]);
  }
  // Checkpoints from before the update counts have none.
  f.optional_value("zone_updates", summary_.zone_updates);
  f.optional_value("edge_updates", summary_.edge_updates);
  f.optional_value("dark_updates", summary_.dark_updates);
  RunSummary::Virial& v = summary_.virial_collapse;
  for (const auto& [key, value] : {std::pair{"virial_collapse.t", &v.t},
                                   {"virial_collapse.z", &v.z},
                                   {"virial_collapse.delta", &v.delta},
                                   {"virial_collapse.r", &v.r},
                                   {"virial_collapse.m", &v.m},
                                   {"virial_collapse.v_c", &v.v_c}})
    f.optional_value(key, *value);
  level_fields(f, summary_.levels);
  f.value("next_snapshot", next_snapshot_);
  f.value("last.dt", last_.dt);
  f.value("last.limiter", last_.limiter);
  f.value("last.index", last_.index);
  f.value("output.snapshots", output_position_.snapshots);
  f.values("output.segment_rows", output_position_.segment_rows);
  f.value("wall_seconds", wall_before_);  // a restarted run adds its own
}

void Simulation::save_checkpoint(const std::filesystem::path& out_dir) {
  Checkpoint cp;
  cp.config_toml = to_toml(opts_);
  cp.source_file = source_file_.empty() ? opts_.source_file : source_file_;
  pack_state(state_, cp);
  output_position_ = out_->checkpoint_position();
  sim::CheckpointWriter fields(cp);
  checkpoint_fields(fields);
  write_checkpoint(out_dir / "checkpoint.h5", cp);
}

}  // namespace onion
