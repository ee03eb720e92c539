#include "onion/sim/checkpoint_state.hpp"

#include <string>
#include <utility>

namespace onion {

namespace {

// Every double array of State with its name in the checkpoint; the one list behind pack and
// unpack, so they cannot disagree.
template <class S, class F>
void for_each_array(S& s, F&& f) {
  f("gas/r", s.gas.r);
  f("gas/v", s.gas.v);
  f("gas/m", s.gas.m);
  f("gas/dm_edge", s.gas.dm_edge);
  f("gas/accel", s.gas.accel);
  f("gas/dm", s.gas.dm);
  f("gas/rho", s.gas.rho);
  f("gas/u", s.gas.u);
  f("gas/p", s.gas.p);
  f("gas/q", s.gas.q);
  f("dark/r", s.dark.r);
  f("dark/v", s.dark.v);
  f("dark/m", s.dark.m);
  f("dark/m_int", s.dark.m_int);
  f("dark/accel", s.dark.accel);
}

// The array names as HDF5 dataset names (no '/', which would need groups).
std::string key(const char* name) {
  std::string k(name);
  for (char& c : k)
    if (c == '/') c = '.';
  return k;
}

}  // namespace

void pack_state(const State& state, Checkpoint& cp) {
  cp.scalars["t"] = state.t;
  cp.scalars["step"] = static_cast<double>(state.step);
  cp.scalars["dt_prev"] = state.dt_prev;
  cp.scalars["core_mass"] = state.core_mass;
  for_each_array(state, [&](const char* name, const std::vector<double>& a) { cp.arrays[key(name)] = a; });
  cp.arrays["dark.id"].assign(state.dark.id.begin(), state.dark.id.end());
}

State unpack_state(const Checkpoint& cp) {
  State state;
  state.t = cp.scalar("t");
  state.step = static_cast<long>(cp.scalar("step"));
  state.dt_prev = cp.scalar("dt_prev");
  state.core_mass = cp.scalar("core_mass");
  for_each_array(state, [&](const char* name, std::vector<double>& a) { a = cp.array(key(name)); });
  const std::vector<double>& id = cp.array("dark.id");
  state.dark.id.assign(id.size(), 0);
  for (std::size_t k = 0; k < id.size(); ++k) state.dark.id[k] = static_cast<std::uint32_t>(id[k]);
  return state;
}

}  // namespace onion
