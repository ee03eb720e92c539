#include "onion/gravity/crossings.hpp"

#include <algorithm>
#include <limits>

namespace onion::gravity {

namespace {

constexpr std::uint32_t absent = std::numeric_limits<std::uint32_t>::max();

}  // namespace

void CrossingKicks::find(const State& state, double dt, const DarkCentre& centre) {
  const GasState& gas = state.gas;
  const DarkShells& dark = state.dark;
  const double r_c = centre.r_c;
  const double half = 0.5 * dt;
  dt_ = dt;
  centre_ = centre;
  pairs_.clear();
  early_bounces_.clear();
  // The order of t^n, as interior_masses merges it: a gas edge inside a dark shell at equal radii.
  const std::size_t edges = gas.edges();
  const std::size_t nd = dark.size();
  const std::size_t n = edges + nd;
  r0_.resize(n);
  r1_.resize(n);
  tag_.resize(n);
  double* __restrict r0 = r0_.data();
  double* __restrict r1 = r1_.data();
  std::uint32_t* __restrict tag = tag_.data();
  const double* rd = dark.r.data();
  const double* vd = dark.v.data();
  const std::uint32_t* id = dark.id.data();
  const double* rg = gas.r.data();
  const double* vg = gas.v.data();
  std::size_t b = 0;
  std::size_t k = 0;
  for (std::size_t i = 0; i <= edges; ++i) {
    const double edge = i < edges ? rg[i] : std::numeric_limits<double>::infinity();
    for (; k < nd && rd[k] < edge; ++k, ++b) {
      r0[b] = rd[k];
      r1[b] = rd[k] + vd[k] * dt;
      tag[b] = dark_bit | (r1[b] < r_c ? bent_bit : 0u) | id[k];
    }
    if (i == edges) break;
    r0[b] = rg[i];
    r1[b] = rg[i] + vg[i] * dt;
    tag[b++] = static_cast<std::uint32_t>(i);
  }
  if (!centre.absorbing)
    for (std::size_t j = 0; j < nd; ++j)
      if (rd[j] + vd[j] * half < r_c)  // as dark_kick_drift reflects
        early_bounces_.push_back({id[j], (rd[j] - r_c) / -vd[j]});

  // Insertion sort by the end of the straight paths, in place: every move passes one pair that
  // crosses (x, outside at t^n, ends inside y).
  for (std::size_t p = 1; p < n; ++p) {
    const double x1 = r1[p];
    if (!(r1[p - 1] > x1)) continue;
    const double x0 = r0[p];
    const std::uint32_t x = tag[p];
    std::size_t q = p;
    do {
      const double y0 = r0[q - 1];
      const double y1 = r1[q - 1];
      const std::uint32_t y = tag[q - 1];
      if (((x | y) & dark_bit) && !((x | y) & bent_bit))
        pairs_.push_back({x, y, (x0 - y0) / ((x0 - y0) - (x1 - y1))});
      r0[q] = y0;
      r1[q] = y1;
      tag[q] = y;
      --q;
    } while (q > 0 && r1[q - 1] > x1);
    r0[q] = x0;
    r1[q] = x1;
    tag[q] = x;
  }
}

void CrossingKicks::correct(State& state) {
  GasState& gas = state.gas;
  DarkShells& dark = state.dark;
  if (!pairs_.empty() || !early_bounces_.empty()) {
    // Ids are the shells' indices at t = 0: they only go (absorbed), so the table sized once
    // needs refilling only where they can.
    if (centre_.absorbing) std::fill(dark_index_.begin(), dark_index_.end(), absent);
    const std::uint32_t* ids = dark.id.data();
    const auto n = static_cast<std::uint32_t>(dark.size());
    std::uint32_t top = 0;
    for (std::uint32_t j = 0; j < n; ++j) top = std::max(top, ids[j]);
    if (n > 0 && top >= dark_index_.size()) dark_index_.resize(std::size_t{top} + 1, absent);
    std::uint32_t* index = dark_index_.data();
    for (std::uint32_t j = 0; j < n; ++j) index[ids[j]] = j;
  }
  const double dt = dt_;
  const double half = 0.5 * dt;
  if (!centre_.absorbing) {
    // Bounced before the sample (the kick then pulls inward what moves outward): the inward pull
    // of the time before the bounce, tau, sped the shell up towards r_c and was reflected with
    // it.
    for (const Bounce& bounce : early_bounces_) {
      const std::uint32_t j = dark_index_[bounce.id];
      if (j != absent) dark.accel[j] -= 2.0 * dark.accel[j] * bounce.tau / dt;
    }
    // To bounce after it, in the second half drift: the pull of the time after the bounce
    // decelerates the reflected shell. Applied in the kick, before the reflection turns it.
    const double r_c = centre_.r_c;
    const double* r = dark.r.data();
    const double* v = dark.v.data();
    const double* a = dark.accel.data();
    const std::size_t n = dark.size();
    std::size_t bouncing = 0;
    for (std::size_t j = 0; j < n; ++j) bouncing += r[j] + (v[j] + a[j] * dt) * half < r_c ? 1 : 0;
    for (std::size_t j = 0; bouncing > 0 && j < n; ++j) {
      const double v1 = dark.v[j] + dark.accel[j] * dt;
      if (!(dark.r[j] + v1 * half < r_c) || !(v1 < 0.0)) continue;
      const double tau = half + (dark.r[j] - r_c) / -v1;
      dark.accel[j] -= 2.0 * dark.accel[j] * (dt - tau) / dt;
    }
  }
  // Where a tagged shell is at mid-step, and what the other of a pair feels of it: its edge mass
  // (eq 13) or its mass.
  auto index = [&](std::uint32_t tag) {
    return (tag & dark_bit) ? dark_index_[tag & ref_mask] : tag;
  };
  auto radius = [&](std::uint32_t tag, std::uint32_t at) {
    return (tag & dark_bit) ? dark.r[at] : gas.r[at];
  };
  auto mass = [&](std::uint32_t tag, std::uint32_t at) {
    return (tag & dark_bit) ? dark.m[at] : gas.dm_edge[at];
  };
  auto add = [&](std::uint32_t tag, std::uint32_t at, double dm) {
    if (tag & dark_bit)
      dark.accel[at] -= dm / (dark.r[at] * dark.r[at]);
    else
      gas.m[at] += dm;
  };
  for (const Pair& pair : pairs_) {
    const std::uint32_t a = pair.outer;
    const std::uint32_t b = pair.inner;
    const std::uint32_t ia = index(a);
    const std::uint32_t ib = index(b);
    if (ia == absent || ib == absent) continue;  // absorbed at the centre in the first half
    // Whether the merge of mid-step counted b inside a, with its rules at equal radii.
    const double ra = radius(a, ia);
    const double rb = radius(b, ib);
    bool a_outside;
    if ((a & b) & dark_bit)
      a_outside = ib < ia;
    else if (a & dark_bit)
      a_outside = rb <= ra;
    else
      a_outside = rb < ra;
    const double counted = a_outside ? 1.0 : 0.0;
    // a lies outside b until the crossing, b outside a after it.
    add(a, ia, mass(b, ib) * (pair.f - counted));
    add(b, ib, mass(a, ia) * (counted - pair.f));
  }
}

}  // namespace onion::gravity
