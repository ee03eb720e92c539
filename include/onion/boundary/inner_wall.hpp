#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "onion/analysis/shell_events.hpp"
#include "onion/boundary/wall_zones.hpp"

// The rules at the rigid inner wall (§2.3: v = 0 at r = r_min), applied at the end of a step:
// a plain wall reflects and needs none; freezing (§2.4), accretion and the cushion interchange
// remove or reorder zones there (through WallZones).
namespace onion::energy {
class EnergyIntegrator;
}

namespace onion::boundary {

// [boundary] and [energy] keys of the wall's rules.
struct WallRules {
  bool freeze = false;          // §2.4's freezing ([energy] freezing, resolved)
  bool accrete = false;         // [boundary] accrete
  double accrete_width = 1e-3;  // [boundary] accrete_width: a zone thinner than this x r_min
  long cushion = 0;             // [boundary] cushion: the zones a cold sheet may sink through
  double c_f = 1e-2;            // [energy] c_f
  bool freeze_lapse = false;    // [energy] freeze_lapse
};

// The freezing flag of §2.4 for one zone, updated at the end of a step: set once t_cool <
// c_f t_dyn ("we continue to evolve the shell until it reaches r < 1.1 r_min"); the zone
// freezes when its outer edge is inside 1.1 r_min while it is set. t_cool is infinite where the
// gas does not cool (below 1e4 K, or heated). Gas the shell events call cooled is flagged by
// the caller before this is asked (it may have crossed t_cool < c_f t_dyn within a step).
//
// lapse = false (design.md's reading) keeps a set flag for good. lapse = true drops it from
// gas that is hot (at or above kCooledTemperature, 1.2e4 K) with t_cool > t_dyn: gas that met
// the condition before its shock and was then shocked far above the cooling peak is no longer
// in the regime freezing stands for ("shells in this regime collapse nearly isothermally at the
// free-fall rate"); it is flagged again if t_cool < c_f t_dyn holds again. Gas below 1.2e4 K
// keeps the flag, so cooled gas at the 1e4 K edge (t_cool infinite) still freezes.
[[nodiscard]] inline bool freeze_flag(bool flagged, double temperature, double t_cool, double t_dyn,
                                      double c_f, bool lapse) {
  if (!flagged) return t_cool < c_f * t_dyn;
  return !(lapse && temperature >= analysis::kCooledTemperature && t_cool > t_dyn);
}

// The freezing flags of every zone by its index at t = 0 (1: flagged).
class FreezeFlags {
 public:
  explicit FreezeFlags(std::size_t zones = 0) : flags_(zones, 0.0) {}
  [[nodiscard]] bool flagged(std::size_t id) const { return flags_[id] != 0.0; }
  // Updates the flags of the zones left at the end of a step, from the cooling time at the
  // state the step ended in (the integrator's rates) and the dynamical time at the outer edge.
  void update(WallZones& zones, const analysis::ShellEvents& events,
              energy::EnergyIntegrator& integrator, const WallRules& rules);
  // Per zone at t = 0, for checkpoints.
  std::vector<double>& values() { return flags_; }

 private:
  std::vector<double> flags_;
  std::vector<std::size_t> candidates_;  // update: the zones whose flag it decides
  std::vector<std::size_t> unrated_;     // and those of them the integrator gave no end rate
};

// Applies the rules at the end of a step: freezing of the flagged zones at the wall (with
// their shell event), then accretion, each followed by the cushion. Without freezing `flags`
// may be null.
void apply_wall_rules(WallZones& zones, const WallRules& rules, const FreezeFlags* flags,
                      analysis::ShellEvents& events);

// [boundary] cushion: moves the innermost zone that has cooled to the wall when the at most
// `rules.cushion` zones beneath it are all lighter; returns whether it moved one.
bool sink_through_cushion(WallZones& zones, const WallRules& rules);

}  // namespace onion::boundary
