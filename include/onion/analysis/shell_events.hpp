#pragma once
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "onion/core/state.hpp"
#include "onion/core/zone_registry.hpp"

// When each gas shell (zone, by its index at t = 0) shocked, cooled and froze (§4.2, §5): the
// quantities the shocked mass M_s and the cooled mass M_c are read off.
//
// Shocked: the artificial viscosity (eq 15) is what turns infall into heat in a shock, so a
// zone counts as shocked once the viscous heating it has received, e_q = sum of
// -q^{n+1} (1/rho^{n+1} - 1/rho^n) over its steps, reaches kShockFraction of the largest
// specific kinetic energy of its infall so far, k_max = max over infall (mean edge velocity
// < 0) of v^2/2. A strong gamma = 5/3 shock leaves the gas u_2 = 2 v_1^2/(gamma+1)^2, 9/16 of
// the kinetic energy of the infall in the shock's frame, and in Bertschinger's solution the
// post-shock gas is nearly at rest, so e_q ends near k_max; adiabatic compression adds no e_q
// at all; the low-level shocks of dark-shell discreteness (§3.4) heat by a few per cent of
// k_max at the mass ratios §3.4
// allows. kShockFraction = 0.25 sits between, and the cooling collapse results are
// insensitive to it because real shocks overshoot it within a few steps. The expansion of the
// Hubble flow before turnaround does not count towards k_max.
//
// Cooled: after shocking, the zone is below kCooledTemperature, the edge of the primordial
// cooling curve (Fig 1), and has radiated at least half of the heat the shock gave it
// (kCooledFraction of e_q); or it was frozen (§2.4). Gas whose post-shock temperature stays
// below 1e4 K (the small masses of Fig 11) radiates next to nothing and never counts as
// cooled, unless compression later heats it and it radiates that (shell A of §4.2). A
// temperature criterion alone ("was above 2e4 K, then below 1.2e4 K") misses gas that cools
// within the step it shocks, as the stiff integrators let it.
//
// The stricter criterion of §5: cooled within one post-shock dynamical time,
// t_cool <= t_shock + (3 pi / (16 G rhobar))^(1/2), rhobar the mean density interior to the
// zone's outer edge at the step it shocked (G = 1).
namespace onion::analysis {

inline constexpr double kShockFraction = 0.25;
inline constexpr double kCooledTemperature = 1.2e4;  // K
inline constexpr double kCooledFraction = 0.5;

// The mean density inside gas edge `edge` (core and dark mass included), the rhobar of the
// post-shock dynamical time.
[[nodiscard]] double mean_interior_density(const GasState& gas, std::size_t edge);

class ShellEvents {
 public:
  ShellEvents() = default;
  explicit ShellEvents(std::size_t zones);

  // After a step from t^n to t (= t^{n+1}): `gas` at t^{n+1}, viscous_work the work q did on
  // each zone over the step (hydro::ZoneWork), T(i) the temperature of zone i at t^{n+1} (K; asked
  // only of zones that have shocked, not yet cooled, and radiated enough, as it costs a solve for
  // mu), radiated the specific energy each zone radiated over the step (empty: none), ids the index
  // at t = 0 of each gas zone (zones frozen before have left the arrays).
  void update(const GasState& gas, std::span<const double> viscous_work,
              const std::function<double(std::size_t)>& T, std::span<const double> radiated,
              double t, std::span<const std::size_t> ids);
  // update() for the listed zones alone, whose steps (block timesteps) have just ended at t:
  // viscous_work and radiated hold their step's values (indexed as the gas).
  void update_zones(const GasState& gas, std::span<const std::size_t> zones,
                    std::span<const double> viscous_work,
                    const std::function<double(std::size_t)>& T, std::span<const double> radiated,
                    double t, std::span<const std::size_t> ids);
  // A zone (index at t = 0) frozen at t, with rho_mean the mean density inside its outer edge.
  // Without a recorded shock it counts as shocked at t: it has collapsed onto the centre, and
  // was stopped there by gas whose pressure, not viscosity, took its infall (a cold sheet), or
  // radiated the heat at once; so M_c <= M_s, as the paper's M_c (gas that "collapses, shocks,
  // and cools", §4.2) requires.
  // `zone` is the index at t = 0 of the gas's zone `position`.
  void freeze(std::size_t position, std::size_t zone, double t, double rho_mean);

  // NaN where the event has not happened.
  [[nodiscard]] const std::vector<double>& t_shock() const { return t_shock_; }
  [[nodiscard]] const std::vector<double>& t_cool() const { return t_cool_; }
  [[nodiscard]] const std::vector<double>& t_frozen() const { return t_frozen_; }
  // Mean interior density at the shock (NaN before), and the time one post-shock dynamical
  // time later.
  [[nodiscard]] const std::vector<double>& rho_mean_shock() const { return rho_mean_shock_; }
  [[nodiscard]] double dynamical_deadline(std::size_t zone) const;

  // Masses shocked, cooled, and cooled within one post-shock dynamical time, given the zone
  // masses by index at t = 0.
  [[nodiscard]] double shocked_mass(std::span<const double> dm0) const;
  [[nodiscard]] double cooled_mass(std::span<const double> dm0) const;
  [[nodiscard]] double cooled_mass_within_dynamical_time(std::span<const double> dm0) const;
  [[nodiscard]] double frozen_mass(std::span<const double> dm0) const;

  // The events of every zone by its index at t = 0, with their names, for checkpoints (the
  // same list packs and unpacks).
  template <class F>
  void for_each_event_array(F&& f) {
    f("t_shock", t_shock_);
    f("t_cool", t_cool_);
    f("t_frozen", t_frozen_);
    f("rho_mean_shock", rho_mean_shock_);
  }
  // The sums behind the events, per zone as the gas holds them now (they move with their
  // zones: register_zone_arrays), for checkpoints.
  template <class F>
  void for_each_sum_array(F&& f) {
    f("heat_q", heat_q_);
    f("kin_max", kin_max_);
    f("radiated", radiated_);
    f("stage", stage_);
  }
  void register_zone_arrays(ZoneRegistry& zones);
  // Its fields in a checkpoint (sim/checkpoint_fields.hpp); ids: gas zone i is zone ids[i] at
  // t = 0, which places the sums of a checkpoint written before they moved with their zones.
  template <class Fields>
  void checkpoint(Fields& f, std::span<const std::size_t> ids) {
    for_each_event_array([&](const char* name, std::vector<double>& a) {
      f.values(std::string("shells.") + name, a);
    });
    if constexpr (Fields::reading) {
      if (!f.has_array("zones.stage")) {
        sums_from_ids(ids, f.array("shells.heat_q"), f.array("shells.kin_max"),
                      f.array("shells.radiated"));
        return;
      }
    }
    for_each_sum_array([&](const char* name, std::vector<double>& a) {
      f.values(std::string("zones.") + name, a);
    });
  }

 private:
  // The shock and cooling tests of zone i after its sums are up to date.
  void zone_events(const GasState& gas, std::size_t i, const std::function<double(std::size_t)>& T,
                   std::span<const double> radiated, double t, std::span<const std::size_t> ids);

  std::vector<double> t_shock_, t_cool_, t_frozen_, rho_mean_shock_;
  // Per zone as the gas holds it now: one pass over the zones reads them in order.
  std::vector<double> heat_q_;    // e_q, specific
  std::vector<double> kin_max_;   // k_max, specific
  std::vector<double> radiated_;  // specific energy radiated since the shock
  std::vector<double> stage_;     // kInfall, kShocked or kCooled (then no event is left to find)

  // The sums of a checkpoint that holds them by index at t = 0, placed by `ids`, and the stage
  // from the events.
  void sums_from_ids(std::span<const std::size_t> ids, std::span<const double> heat_q,
                     std::span<const double> kin_max, std::span<const double> radiated);
};

}  // namespace onion::analysis
