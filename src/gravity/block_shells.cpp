#include "onion/gravity/block_shells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace onion::gravity {

namespace {
// A dark shell's radius tau after its step's start from its start (r, v) and its last
// acceleration: r + v tau + a tau^2 / 2, folded back at the hard sphere r_c.
double predicted_radius(double r, double v, double a, double tau, double r_c) {
  const double p = r + (v + 0.5 * a * tau) * tau;
  return p < r_c ? 2.0 * r_c - p : p;
}
}  // namespace

void ShellOrder::begin(const State& state, double tick, double r_c) {
  const GasState& gas = state.gas;
  const DarkShells& dark = state.dark;
  edges_ = gas.edges();
  tick_ = tick;
  r_c_ = r_c;
  const std::size_t n = edges_ + dark.size();
  const auto first_dark = static_cast<std::ptrdiff_t>(edges_);
  auto join = [&](std::vector<double>& to, const std::vector<double>& of_edges,
                  const std::vector<double>& of_dark) {
    to.resize(n);
    std::copy(of_edges.begin(), of_edges.end(), to.begin());
    std::copy(of_dark.begin(), of_dark.end(), to.begin() + first_dark);
  };
  join(gives_, gas.dm_edge, dark.m);
  join(now_, gas.m, dark.m_int);
  path_.resize(n);
  for (std::size_t e = 0; e < edges_; ++e) path_[e] = {gas.r[e], gas.v[e], gas.accel[e], 0.0};
  for (std::size_t j = 0; j < dark.size(); ++j)
    path_[edges_ + j] = {dark.r[j], dark.v[j], dark.accel[j], 0.0};
  if (edges_ > 0) path_[0] = {gas.r[0], 0.0, 0.0, 0.0};  // the wall
  start_ = now_;
  jumps_.resize(n);
  for (std::vector<MassJump>& j : jumps_) j.clear();
  crossings_ = 0;
  // interior_masses' merge: at equal radii the gas edge is the inner one.
  order_.clear();
  std::size_t k = edges_;
  for (std::size_t e = 0; e < edges_; ++e) {
    for (; k < n && path_[k].r < path_[e].r; ++k) order_.push_back(static_cast<std::uint32_t>(k));
    order_.push_back(static_cast<std::uint32_t>(e));
  }
  for (; k < n; ++k) order_.push_back(static_cast<std::uint32_t>(k));
  where_.resize(n);
  for (std::size_t i = 0; i < n; ++i) where_[order_[i]] = i;
}

double ShellOrder::radius(std::size_t x, double at) const {
  const Path& p = path_[x];
  const double tau = (at - p.t0) * tick_;
  return x < edges_ ? p.r + (p.v + 0.5 * p.a * tau) * tau
                    : predicted_radius(p.r, p.v, p.a, tau, r_c_);
}

void ShellOrder::book(std::uint32_t inner, std::uint32_t outer, double at, double r_inner,
                      double r_outer) {
  // A gas edge gives a gas edge nothing: their part of each other's mass is the zones between,
  // by index.
  if (inner < edges_ && outer < edges_) return;
  const double since = std::max(path_[inner].t0, path_[outer].t0);
  const double before = radius(inner, since) - radius(outer, since);
  const double after = r_inner - r_outer;
  // Where the separation, straight in time from there, changes sign; at `since` if it had
  // already (the pair passed while neither's step ended).
  const double f = before > 0.0 && before > after ? std::min(before / (before - after), 1.0) : 0.0;
  const double when = since + f * (at - since);
  // Where the slower of the two is then: its radius lies on the faster one's path, which
  // passed it, and near its own, so both weigh the jump by where they were
  // (core/crossed_mass.hpp) rather than by time.
  const double where = std::abs(path_[inner].v) < std::abs(path_[outer].v) ? radius(inner, when)
                                                                           : radius(outer, when);
  now_[outer] += gives_[inner];
  jumps_[outer].push_back({when, where, gives_[inner]});
  now_[inner] -= gives_[outer];
  jumps_[inner].push_back({when, where, -gives_[outer]});
  ++crossings_;
}

void ShellOrder::move(std::size_t x, double at) {
  const double rx = radius(x, at);
  const bool edge = x < edges_;
  std::size_t i = where_[x];
  const std::size_t n = order_.size();
  // x lies below y: smaller, or as large and a gas edge below a dark shell.
  double ry = 0.0;
  auto x_below = [&](std::uint32_t y) {
    ry = radius(y, at);
    return rx < ry || (rx == ry && edge && y >= edges_);
  };
  auto y_below = [&](std::uint32_t y) {
    ry = radius(y, at);
    return ry < rx || (ry == rx && y < edges_ && !edge);
  };
  const std::size_t from = i;
  while (i > 0 && x_below(order_[i - 1])) {
    const std::uint32_t y = order_[i - 1];
    book(static_cast<std::uint32_t>(x), y, at, rx, ry);
    order_[i] = y;
    where_[y] = i;
    --i;
  }
  if (i == from) {
    while (i + 1 < n && y_below(order_[i + 1])) {
      const std::uint32_t y = order_[i + 1];
      book(y, static_cast<std::uint32_t>(x), at, ry, rx);
      order_[i] = y;
      where_[y] = i;
      ++i;
    }
  }
  order_[i] = static_cast<std::uint32_t>(x);
  where_[x] = i;
}

bool ShellOrder::out_of_place(std::size_t i, double at) const {
  // Whether order_[i] and order_[i + 1] are the wrong way round at `at`.
  const std::uint32_t x = order_[i], y = order_[i + 1];
  const double rx = radius(x, at), ry = radius(y, at);
  return ry < rx || (ry == rx && y < edges_ && x >= edges_);
}

void ShellOrder::settle(std::size_t x, double at) {
  // x moves to its place, and so does every element next to where it left or arrived that
  // is out of place with its neighbours: pairs that passed while both were within their steps
  // are booked now, so that x meets all it passed. Each move undoes inversions at `at`, so the
  // cascade ends, having touched only the disorder around x.
  unsettled_.clear();
  unsettled_.push_back(static_cast<std::uint32_t>(x));
  const std::size_t n = order_.size();
  while (!unsettled_.empty()) {
    const std::uint32_t y = unsettled_.back();
    unsettled_.pop_back();
    const std::size_t from = where_[y];
    if (!((from > 0 && out_of_place(from - 1, at)) || (from + 1 < n && out_of_place(from, at))))
      continue;
    move(y, at);
    const std::size_t to = where_[y];
    for (const std::size_t i : {from, to}) {
      if (i > 0) unsettled_.push_back(order_[i - 1]);
      if (i + 1 < n) unsettled_.push_back(order_[i + 1]);
      if (i != to) unsettled_.push_back(order_[i]);
    }
  }
}

void ShellOrder::arrive(std::size_t x, double at) {
  settle(x, at);
}

void ShellOrder::end_step(std::size_t x, double at, double r, double v, double a) {
  path_[x] = {r, v, a, at};
  move(x, at);
}

CrossedMass ShellOrder::step_mass(std::size_t x, double t0, double length) const {
  return {.start = start_[x], .t0 = t0, .length = length, .jumps = jumps_[x]};
}

long ShellOrder::descents(double at) const {
  long n = 0;
  for (std::size_t i = 0; i + 1 < order_.size(); ++i) n += out_of_place(i, at) ? 1 : 0;
  return n;
}

double ShellOrder::start_step(std::size_t x) {
  start_[x] = now_[x];
  jumps_[x].clear();
  return now_[x];
}

void ShellOrder::deepen(int levels) {
  const double scale = std::ldexp(1.0, levels);
  tick_ /= scale;
  for (Path& p : path_) p.t0 *= scale;
  for (std::vector<MassJump>& list : jumps_)
    for (MassJump& j : list) j.at *= scale;
}

namespace {

// Gravity of the interior mass m as the difference quotient -m / (r0 r1) over a straight path
// of `dt` from (r0, v0), r1 = r0 + vbar dt. With m fixed, r1 = c - m dt^2 / (2 r0 r1), c = r0 +
// v0 dt, is the larger root of r1^2 - c r1 + m dt^2 / (2 r0) = 0: no iteration (a fixed point
// from the midpoint's -m / r^2 contracts by only about (dt / t_dyn)^2 a pass, and took most of a
// step's time). Where shells crossed, m depends on r1 (core/crossed_mass.hpp): a fixed point from
// that root. The cosmological constant's lambda (r0 + r1) / 2, the difference quotient of its
// potential -lambda r^2 / 2, keeps the equation a quadratic: (1 - lambda dt^2 / 4) r1^2 - (c +
// lambda dt^2 r0 / 4) r1 + m dt^2 / (2 r0) = 0.
template <class Mass>
DarkStepEnd straight_step(double r0, double v0, double dt, Mass&& m_of, bool fixed_mass,
                          double lambda) {
  const double c = r0 + v0 * dt;
  auto root = [&](double m) {
    if (lambda != 0.0) {
      const double a2 = 1.0 - 0.25 * lambda * dt * dt, b = c + 0.25 * lambda * dt * dt * r0;
      const double d = b * b - 2.0 * a2 * m * dt * dt / r0;
      return b > 0.0 && d > 0.0 ? 0.5 * (b + std::sqrt(d)) / a2 : c;
    }
    const double d = c * c - 2.0 * m * dt * dt / r0;
    return c > 0.0 && d > 0.0 ? 0.5 * (c + std::sqrt(d)) : c;  // else: through the centre
  };
  auto accel = [&](double r1) {
    const double a = -m_of(r1) / (r0 * r1);
    return lambda != 0.0 ? a + lambda * (0.5 * (r0 + r1)) : a;
  };
  double r1 = root(m_of(c));
  double a = accel(r1);
  for (int pass = 0; !fixed_mass && pass < 8; ++pass) {
    const double v1 = v0 + a * dt;
    r1 = r0 + 0.5 * (v0 + v1) * dt;
    const double next = accel(r1);
    const bool converged =
        std::abs(next - a) <= 4.0 * std::numeric_limits<double>::epsilon() * std::abs(next);
    a = next;
    if (converged) break;
  }
  const double v1 = v0 + a * dt;
  return {r0 + 0.5 * (v0 + v1) * dt, v1, a};
}

}  // namespace

DarkStepEnd dark_block_step(double r0, double v0, double dt, const CrossedMass& mass, double r_c,
                            bool gravity, double lambda) {
  if (!gravity) {  // gravity::dark_kick_drift with no kick: a straight drift, folded at r_c
    const double r1 = r0 + v0 * dt;
    return r1 < r_c ? DarkStepEnd{2.0 * r_c - r1, -v0, 0.0} : DarkStepEnd{r1, v0, 0.0};
  }
  const CrossedMass::OverPath path = mass.over_path(r0, r0 + v0 * dt);
  const DarkStepEnd straight = straight_step(
      r0, v0, dt, [&](double r1) { return path.at(r1); }, path.fixed_mass(), lambda);
  if (!(straight.r < r_c)) return straight;
  // The path reaches r_c within the step: the step is two straight paths, in to r_c and out
  // again, the speed kept at the bounce, each leg's kinetic energy the potential energy it
  // loses with the jumps where they happened (core/crossed_mass.hpp), so that a bounce
  // conserves energy as a straight step does (the midpoint's kick would sample the inward pull
  // on one side of the bounce only, an error of order dt per bounce). The jumps before the
  // bounce are on the first leg (its time first estimated from all of them), the others on the
  // second; the time of the bounce from the first leg's mean velocity.
  const DarkStepEnd folded{2.0 * r_c - straight.r, -straight.v, straight.a};
  const double t_end = mass.t0 + mass.length;
  double m_bounce = 0.0;
  auto speed_in = [&](double t_bounce) {
    double m = mass.start, work = mass.start * (1.0 / r_c - 1.0 / r0);
    if (lambda != 0.0) work += 0.5 * lambda * (r_c * r_c - r0 * r0);
    for (const MassJump& j : mass.jumps)
      if (j.at < t_bounce) {
        m += j.dm;
        work += j.dm * (1.0 / r_c - 1.0 / std::clamp(j.r, r_c, r0));
      }
    m_bounce = m;
    return -std::sqrt(std::max(v0 * v0 + 2.0 * work, 0.0));
  };
  auto time_in = [&](double v_in) { return (r_c - r0) / (0.5 * (v0 + v_in)); };
  double tau = time_in(speed_in(t_end));
  if (!(tau >= 0.0 && tau <= dt)) return folded;
  const double t_bounce = mass.t0 + mass.length * (tau / dt);
  const double v_in = speed_in(t_bounce);
  tau = time_in(v_in);
  if (!(tau >= 0.0 && tau <= dt)) return folded;
  const CrossedMass after{
      .start = m_bounce, .t0 = t_bounce, .length = t_end - t_bounce, .jumps = mass.jumps};
  const CrossedMass::OverPath out_path = after.over_path(r_c, r_c - v_in * (dt - tau), t_bounce);
  const DarkStepEnd out = straight_step(
      r_c, -v_in, dt - tau, [&](double r1) { return out_path.at(r1); }, out_path.fixed_mass(),
      lambda);
  return out.r < r_c ? folded : out;  // a second bounce within the step: not resolved
}

}  // namespace onion::gravity
