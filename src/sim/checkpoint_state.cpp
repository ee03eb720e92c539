#include "onion/sim/checkpoint_state.hpp"

#include <string>
#include <utility>

namespace onion {

namespace {

// Every double array of State with its name in the checkpoint; the one list behind pack and
// unpack, so they cannot disagree.
template <class S, class F>
void for_each_array(S& s, F&& f) {
  const auto gas = [&f](const char* name, auto& a) { f("gas." + std::string(name), a); };
  GasState::for_each_edge_array(s.gas, gas);
  GasState::for_each_zone_array(s.gas, gas);
  f("dark.r", s.dark.r);
  f("dark.v", s.dark.v);
  f("dark.m", s.dark.m);
  f("dark.m_int", s.dark.m_int);
  f("dark.accel", s.dark.accel);
}

}  // namespace

void pack_state(const State& state, Checkpoint& cp) {
  cp.scalars["t"] = state.t;
  cp.scalars["step"] = static_cast<double>(state.step);
  cp.scalars["dt_prev"] = state.dt_prev;
  cp.scalars["core_mass"] = state.core_mass;
  for_each_array(
      state, [&](const std::string& name, const std::vector<double>& a) { cp.arrays[name] = a; });
  cp.arrays["dark.id"].assign(state.dark.id.begin(), state.dark.id.end());
}

State unpack_state(const Checkpoint& cp) {
  State state;
  state.t = cp.scalar("t");
  state.step = static_cast<long>(cp.scalar("step"));
  state.dt_prev = cp.scalar("dt_prev");
  state.core_mass = cp.scalar("core_mass");
  for_each_array(state,
                 [&](const std::string& name, std::vector<double>& a) { a = cp.array(name); });
  const std::vector<double>& id = cp.array("dark.id");
  state.dark.id.assign(id.size(), 0);
  for (std::size_t k = 0; k < id.size(); ++k) state.dark.id[k] = static_cast<std::uint32_t>(id[k]);
  return state;
}

}  // namespace onion
