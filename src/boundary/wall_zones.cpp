#include "onion/boundary/wall_zones.hpp"

#include <cmath>
#include <limits>
#include <numeric>

#include "onion/analysis/energies.hpp"
#include "onion/core/constants.hpp"
#include "onion/gravity/interior_mass.hpp"
#include "onion/gravity/shells.hpp"

namespace onion::boundary {

namespace {
double cube(double x) {
  return x * x * x;
}
}  // namespace

void ZoneTemperatures::forget(std::size_t zones) {
  if (!asked_ && values_.size() == zones) return;  // all NaN already
  values_.assign(zones, std::numeric_limits<double>::quiet_NaN());
  asked_ = false;
}

const std::vector<double>& ZoneTemperatures::compute_all(std::size_t zones) {
  values_.resize(zones);
  for (std::size_t i = 0; i < zones; ++i) values_[i] = temperature_of_(i);
  asked_ = true;
  return values_;
}

double ZoneTemperatures::operator()(std::size_t i) {
  double& T = values_[i];
  if (std::isnan(T)) {
    T = temperature_of_(i);
    asked_ = true;
  }
  return T;
}

WallZones::WallZones(State& state, ZoneRegistry& zones, ZoneTemperatures& temperatures,
                     const hydro::SchemeParams& scheme, bool has_dark)
    : state_(state),
      zones_(zones),
      temperatures_(temperatures),
      scheme_(scheme),
      has_dark_(has_dark),
      ids_(state.gas.zones()) {
  std::iota(ids_.begin(), ids_.end(), std::size_t{0});
  GasState::for_each_zone_array(state_.gas,
                                [this](const char*, std::vector<double>& a) { zones_.add(a); });
  zones_.add(ids_);
  zones_.add(temperatures_.values());
}

double WallZones::total_energy() const {
  return analysis::energies(state_, scheme_).total();
}

void WallZones::remove_innermost() {
  GasState& gas = state_.gas;
  const double before = total_energy();
  const double r_min = gas.r.front();
  // The zone that moves down to the wall keeps the temperature of the step's end, as every
  // other zone does: the wall's accretion and the cushion ask it next.
  if (temperatures_.values().size() > 1) (void)temperatures_(1);
  state_.core_mass += gas.dm.front();
  GasState::for_each_edge_array(gas,
                                [](const char*, std::vector<double>& a) { a.erase(a.begin()); });
  zones_.erase_front(1);
  gas.r.front() = r_min;  // the outer edge moves to the wall and stops there
  gas.v.front() = 0.0;
  gas.rho.front() = gas.dm.front() / (4.0 * pi / 3.0 * (cube(gas.r[1]) - cube(r_min)));
  hydro::equation_of_state(scheme_.gamma, gas.rho, gas.u, gas.p);
  book_rearrangement(before);
}

void WallZones::sink(std::size_t j) {
  GasState& gas = state_.gas;
  const double before = total_energy();
  const double sheet = cube(gas.r[j + 1]) - cube(gas.r[j]);  // its volume over 4 pi / 3
  zones_.move_to_front(j);
  for (std::size_t k = j; k >= 1; --k)
    gas.r[k] = std::cbrt(cube(gas.r[k - 1]) + sheet);  // outside in
  book_rearrangement(before);
  ++sunk_zones_;
}

void WallZones::book_rearrangement(double energy_before) {
  GasState& gas = state_.gas;
  hydro::edge_masses(gas.dm, gas.dm_edge);
  if (has_dark_)
    gravity::interior_masses(state_, scheme_.lambda);
  else
    gravity::interior_mass_gas_only(state_);
  hydro::edge_acceleration(gas, scheme_, gas.accel);
  frozen_energy_ += energy_before - total_energy();
}

}  // namespace onion::boundary
