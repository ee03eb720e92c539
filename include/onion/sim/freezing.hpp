#pragma once
#include "onion/analysis/shell_events.hpp"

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
namespace onion::sim {

[[nodiscard]] inline bool freeze_flag(bool flagged, double temperature, double t_cool, double t_dyn, double c_f,
                                      bool lapse) {
  if (!flagged) return t_cool < c_f * t_dyn;
  return !(lapse && temperature >= analysis::kCooledTemperature && t_cool > t_dyn);
}

}  // namespace onion::sim
