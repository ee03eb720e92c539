#pragma once
#include <cstddef>
#include <functional>
#include <numeric>
#include <vector>

#include "onion/core/state.hpp"
#include "onion/core/zone_registry.hpp"
#include "onion/hydro/gas_scheme.hpp"

// The gas at the inner wall as the wall's rules (inner_wall.hpp) change it: a zone leaves into
// the core, or sinks below lighter zones; every registered per-zone array follows it, and the
// energy the change releases or takes is booked in E_frozen.
namespace onion::boundary {

// The temperature of each zone (K) at the end of the step, computed where it is asked: with
// cooling on, each is a solve for the equilibrium mu, and the rules and shell events ask few.
class ZoneTemperatures {
 public:
  explicit ZoneTemperatures(std::function<double(std::size_t)> temperature_of)
      : temperature_of_(std::move(temperature_of)) {}

  // A new state of `zones` zones: nothing is known yet.
  void forget(std::size_t zones);
  // Every zone's, for a snapshot.
  const std::vector<double>& compute_all(std::size_t zones);
  double operator()(std::size_t i);
  // The values, one per zone (NaN: not asked), for the zone registry.
  std::vector<double>& values() { return values_; }

 private:
  std::function<double(std::size_t)> temperature_of_;
  std::vector<double> values_;
  bool asked_ = true;  // false: every value is NaN (a step of an adiabatic run asks none)
};

class WallZones {
 public:
  // Registers the gas's zone arrays, the ids and the temperatures in `zones`, beside what
  // other owners register there; state, registry and temperatures must outlive this object.
  WallZones(State& state, ZoneRegistry& zones, ZoneTemperatures& temperatures,
            const hydro::SchemeParams& scheme, bool has_dark);
  WallZones(const WallZones&) = delete;
  WallZones& operator=(const WallZones&) = delete;

  [[nodiscard]] const GasState& gas() const { return state_.gas; }
  [[nodiscard]] double t() const { return state_.t; }
  double temperature(std::size_t i) { return temperatures_(i); }
  // Gas zone i is zone id(i) at t = 0.
  [[nodiscard]] std::size_t id(std::size_t i) const { return ids_[i]; }
  [[nodiscard]] const std::vector<std::size_t>& ids() const { return ids_; }

  // Moves the innermost zone's mass into the core; its outer edge becomes the wall at r_min.
  void remove_innermost();
  // Zone j moves to the wall below zones 0 .. j-1: each zone keeps its mass, density and u (so
  // its volume and pressure), and zones 0 .. j-1 move out by zone j's volume.
  void sink(std::size_t j);

  // Energy taken out of the gas by the changes (E_frozen), and the zones sunk.
  [[nodiscard]] double frozen_energy() const { return frozen_energy_; }
  [[nodiscard]] long sunk_zones() const { return sunk_zones_; }
  // Its fields in a checkpoint (sim/checkpoint_fields.hpp): the ids, E_frozen, the zones sunk.
  template <class Fields>
  void checkpoint(Fields& f) {
    if constexpr (Fields::reading) {
      if (!f.has_array("zone_id")) {  // from before the cushion: the zones left, from the wall out
        std::size_t removed = 0;
        f.value("zone_offset", removed);
        std::iota(ids_.begin(), ids_.end(), removed);
      } else {
        f.values("zone_id", ids_);
      }
    } else {
      f.values("zone_id", ids_);
    }
    f.value("frozen_energy", frozen_energy_);
    f.optional_value("sunk_zones", sunk_zones_);
  }

 private:
  // The edge and interior masses and accelerations after zones moved or left, and the energy
  // that changed booked in E_frozen.
  void book_rearrangement(double energy_before);
  [[nodiscard]] double total_energy() const;

  State& state_;
  ZoneRegistry& zones_;
  ZoneTemperatures& temperatures_;
  hydro::SchemeParams scheme_;
  bool has_dark_;
  std::vector<std::size_t> ids_;
  double frozen_energy_ = 0.0;
  long sunk_zones_ = 0;
};

}  // namespace onion::boundary
