#include "onion/boundary/inner_wall.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "onion/core/constants.hpp"
#include "onion/energy/integrator.hpp"

namespace onion::boundary {

namespace {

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

bool cold(WallZones& zones, std::size_t i) {
  return zones.temperature(i) < analysis::kCooledTemperature;
}

// §2.4: the innermost zone freezes while it is flagged and its outer edge is inside 1.1 r_min:
// its mass joins the core inside the wall, its outer edge becomes the wall at r_min, and the
// energy it takes away is booked in E_frozen.
void freeze_flagged(WallZones& zones, const FreezeFlags& flags, analysis::ShellEvents& events,
                    const WallRules& rules) {
  const GasState& gas = zones.gas();
  const double r_min = gas.r.front();
  do {
    while (gas.zones() > 1 && flags.flagged(zones.id(0)) && gas.r[1] < 1.1 * r_min) {
      events.freeze(0, zones.id(0), zones.t(), analysis::mean_interior_density(gas, 1));
      zones.remove_innermost();
    }
  } while (sink_through_cushion(zones, rules));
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
void accrete_cold(WallZones& zones, const WallRules& rules) {
  const GasState& gas = zones.gas();
  const double r_min = gas.r.front();
  do {
    while (gas.zones() > 1 && cold(zones, 0) && gas.r[1] - r_min < rules.accrete_width * r_min)
      zones.remove_innermost();
  } while (sink_through_cushion(zones, rules));
}

}  // namespace

// With [energy] freeze_lapse the flag is not final. A zone can meet t_cool < c_f t_dyn before
// its shock, when compression in the infall takes it to the peak of the cooling curve near
// 1e4 K (787 of the 865 zones frozen at 1e12 M_sun were flagged in their infall), and then be
// shocked to 1e8-1e9 K, with t_cool far above t_dyn. Kept, the flag freezes such gas hot once
// it is inside 1.1 r_min, and counts it as cooled: at 1e16-1e17 M_sun that is nearly all of M_c,
// which then grows with the number of shells (docs/cooled-mass.md, "Figs 11-12").
void FreezeFlags::update(WallZones& zones, const analysis::ShellEvents& events,
                         energy::EnergyIntegrator& integrator, const WallRules& rules) {
  const GasState& gas = zones.gas();
  const std::span<const double> end_rates = integrator.end_rates();
  const bool lapse = rules.freeze_lapse;
  candidates_.clear();
  unrated_.clear();
  for (std::size_t i = 0; i < gas.zones(); ++i) {
    double& flag = flags_[zones.id(i)];
    if ((flag != 0.0 && !lapse) || !(gas.u[i] > 0.0)) continue;
    // Gas that has cooled (analysis/shell_events.hpp) qualifies too: cooling to the 1e4 K edge
    // of the curve takes it through t_cool << t_dyn, but a step can cross that phase (a stiff
    // integrator cools a shocked zone within one step), and at the edge t_cool is infinite, so
    // a check at the ends of steps alone leaves such gas to pile up on the wall in a sheet
    // whose Courant step goes to zero (design.md).
    if (!std::isnan(events.t_cool()[zones.id(i)])) {
      flag = 1.0;
      continue;
    }
    candidates_.push_back(i);
    if (std::isnan(end_rates[i])) unrated_.push_back(i);
  }
  // eq (21) without c_c, from the rate at the state the step ended in: the integrator's, where
  // it evaluated it on the way (per mass), else from one batch through its memo (the next
  // step's eq (21) and eq (14) start from this state and find the rates there).
  const std::span<const double> rates = integrator.net_rates(gas.rho, gas.u, unrated_);
  for (const std::size_t i : candidates_) {
    double t_cool = std::numeric_limits<double>::infinity();  // where the gas heats
    if (const double rate = end_rates[i]; !std::isnan(rate)) {
      if (rate < 0.0) t_cool = gas.u[i] / -rate;
    } else if (rates[i] < 0.0) {
      t_cool = gas.rho[i] * gas.u[i] / -rates[i];
    }
    const double r = gas.r[i + 1];
    const double t_dyn =
        std::sqrt(pi * pi * r * r * r / (4.0 * gas.m[i + 1]));  // eq (19) without c_d
    double& flag = flags_[zones.id(i)];
    const bool flagged = flag != 0.0;  // then lapse is on, and the rule reads T
    flag =
        freeze_flag(flagged, flagged ? zones.temperature(i) : 0.0, t_cool, t_dyn, rules.c_f, lapse)
            ? 1.0
            : 0.0;
  }
}

void apply_wall_rules(WallZones& zones, const WallRules& rules, const FreezeFlags* flags,
                      analysis::ShellEvents& events) {
  if (rules.freeze) freeze_flagged(zones, *flags, events, rules);
  if (rules.accrete) accrete_cold(zones, rules);
}

// Gas can reach the wall hot (the first shells, heated further by the compressions at the
// wall) and stay hot at low density while the gas above it cools: a dense cold sheet then
// rests on a light hot cushion, which in three dimensions would be Rayleigh-Taylor unstable
// and let the cold gas through, but in one keeps it off the wall, so that it neither freezes
// nor accretes, and its Courant step (eq 20, a sheet 1e-7 of r_min thick) binds the run until
// the cushion cools: 96% of the 2.3 million steps of a 1e16 M_sun collapse. The interchange
// puts the cold zone at the wall below the cushion (WallZones::sink), and the energy released
// (the sheet's fall through the cushion) is booked in E_frozen with the freezing it leads to.
// Only a sheet thinner than accrete_width r_min sinks, so that the cushion moves by no more
// than that, and only one at rest on it (see resting), so that gas still falling in is left to
// the hydrodynamics. The sheet must be cold now (below 1.2e4 K), as the wall's accretion asks,
// not have met the shell event "cooled": a sheet zone whose infall the sheet's own pressure
// stopped records its shock late or never, and at N_g = 5000 and 1e17 M_sun such a zone on a
// lone hot innermost shell bound 5.1 million steps. The cushion may be flagged to freeze (it
// met t_cool < c_f t_dyn on its way in, before its shock heated it).
bool sink_through_cushion(WallZones& zones, const WallRules& rules) {
  const GasState& gas = zones.gas();
  if (gas.zones() < 2) return false;
  const std::size_t limit = std::min(static_cast<std::size_t>(rules.cushion), gas.zones() - 1);
  double densest_below = 0.0;  // of zones 0 .. j-1
  std::size_t j = 1;
  for (; j <= limit; ++j) {
    densest_below = std::max(densest_below, gas.rho[j - 1]);
    if (densest_below < gas.rho[j] &&
        gas.r[j + 1] - gas.r[j] < rules.accrete_width * gas.r.front() && cold(zones, j) &&
        resting(gas, j))
      break;
  }
  if (j > limit) return false;
  zones.sink(j);
  return true;
}

}  // namespace onion::boundary
