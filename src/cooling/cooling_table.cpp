#include "onion/cooling/cooling_table.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "fast_math.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/multiversion.hpp"

namespace onion::cooling {

namespace {

// Drops the entries of a cache keyed by redshift node farthest from `node` until `keep` are
// left (room for the one about to be added).
template <class Cache>
void keep_nearest(Cache& cache, int node, std::size_t keep) {
  while (cache.size() > keep) {
    auto far = std::max_element(cache.begin(), cache.end(), [node](const auto& p, const auto& q) {
      return std::abs(p.first - node) < std::abs(q.first - node);
    });
    cache.erase(far);
  }
}

// The lookup kernels with a background for this machine's instruction set (defined below).
CoolingTable::Lookup::Kernels kernels_for(bool pair);

constexpr double floor_value = 1e-300;  // added before each logarithm
constexpr double fd_step = 1e-4;        // central differences in ln T for the node derivatives

enum Channel : std::size_t {
  ln_T = 0,
  ln_cool = 1,
  ln_heat = 2,
  ln_xe = 3,
  ln_he3 = 4,
  n_channels = 5
};

std::array<double, 6> rate_array(const PhotoRates& r) {
  return {r.gamma_HI, r.gamma_HeI, r.gamma_HeII, r.heat_HI, r.heat_HeI, r.heat_HeII};
}

// The values (in ln) of the channels in one state.
std::array<double, n_channels> channels(const ThermalState& s) {
  const double n2 = s.n_H * s.n_H;
  return {std::log(s.T), std::log(s.rates.two_body() / n2 + floor_value),
          std::log(s.rates.heating() / n2 + floor_value), std::log(s.x.e + floor_value),
          std::log(s.rates.ex_HeI / (n2 * s.n_H) + floor_value)};
}

// Cubic Hermite interpolation on [0, 1] in t, from f0, f1 and the derivatives m0, m1 per unit
// x, h the node spacing in x: the value and its derivative d/dx, from the cubic in t
// f0 + t (b + t (c + t d)) with b = h m0, c = 3 (f1 - f0) - h (2 m0 + m1), d = 2 (f0 - f1) +
// h (m0 + m1).
struct ValueSlope {
  double v, d;
};
inline ValueSlope hermite(double t, double h, double inv_h, double f0, double m0, double f1,
                          double m1) {
  const double b = h * m0;
  const double c = 3.0 * (f1 - f0) - h * (2.0 * m0 + m1);
  const double d = 2.0 * (f0 - f1) + h * (m0 + m1);
  return {f0 + t * (b + t * (c + t * d)), (b + t * (2.0 * c + 3.0 * t * d)) * inv_h};
}

// The cubic in t on one cell, f0 + t (b + t (c + t d)), as 4 coefficients (see hermite).
inline std::array<double, 4> cubic(double h, double f0, double m0, double f1, double m1) {
  return {f0, h * m0, 3.0 * (f1 - f0) - h * (2.0 * m0 + m1), 2.0 * (f0 - f1) + h * (m0 + m1)};
}

}  // namespace

// A run of doubles starting on a 64-byte boundary, so that 8 of them are one cache line.
class AlignedDoubles {
 public:
  AlignedDoubles() = default;
  explicit AlignedDoubles(std::size_t n) : storage_(n + 7, 0.0) {
    const auto address = reinterpret_cast<std::uintptr_t>(storage_.data());
    offset_ = ((64 - address % 64) % 64) / sizeof(double);
  }
  AlignedDoubles(const AlignedDoubles&) = delete;
  AlignedDoubles& operator=(const AlignedDoubles&) = delete;
  AlignedDoubles(AlignedDoubles&&) noexcept = default;
  AlignedDoubles& operator=(AlignedDoubles&&) noexcept = default;
  ~AlignedDoubles() = default;
  [[nodiscard]] double* data() { return storage_.data() + offset_; }
  [[nodiscard]] const double* data() const { return storage_.data() + offset_; }
  [[nodiscard]] std::size_t size() const { return storage_.empty() ? 0 : storage_.size() - 7; }

 private:
  std::vector<double> storage_;  // moved, never copied: the offset stays valid
  std::size_t offset_ = 0;
};

// One slice: the channels at every node of one redshift's photoionization rates. Channel c
// holds, for node (iy, ix), its value at [2 (iy nx + ix)] and its derivative d/dx next to it,
// so that an interpolation reads two adjacent pairs per row; one row (ny = 1) without
// photoionization.
struct CoolingTable::Slice {
  std::size_t ny = 1, nx = 0;
  std::array<std::vector<double>, n_channels> vd;
  bool photoionized = false;
  // With more than one row: per cell (iy, ix < nx - 1) the cubic coefficients in t of ln_cool
  // then ln_heat, 8 doubles from cells() on (64-byte aligned: one cache line per cell).
  AlignedDoubles cell_coefficients;

  [[nodiscard]] std::size_t nodes() const { return ny * nx; }
  [[nodiscard]] const double* row(std::size_t channel, std::size_t iy) const {
    return vd[channel].data() + 2 * iy * nx;
  }
  [[nodiscard]] const double* cells() const { return cell_coefficients.data(); }
};

// Slices (node, node + 1) interleaved per cell: 8 coefficients of the first, then the 8 of the
// second minus the first (two cache lines per cell).
struct CoolingTable::Pair {
  AlignedDoubles cells;
};

namespace {

// Where x falls on the u axis: interval ix in [0, nx - 2] and t in [0, 1], or outside.
struct XLocation {
  std::size_t ix;
  double t;
  int outside;    // -1 below the first node, +1 above the last, 0 inside
  double beyond;  // x - x_edge when outside
  double inv_dx;
};

inline XLocation locate_x(double x, double x0, double inv_dx, double dx, std::size_t nx) {
  const double s = (x - x0) * inv_dx;
  const double last = static_cast<double>(nx - 1);
  if (s >= 0.0 && s < last) [[likely]] {
    const auto i = static_cast<std::size_t>(s);  // s >= 0: truncation is floor
    return {i, s - static_cast<double>(i), 0, 0.0, inv_dx};
  }
  if (s < 0.0) return {0, 0.0, -1, x - x0, inv_dx};
  return {nx - 2, 1.0, +1, (s - last) * dx, inv_dx};
}

// One channel along one row (value, slope pairs) at x.
inline ValueSlope along_row(const double* row, const XLocation& at, double dx) {
  const double* n = row + 2 * at.ix;  // f0, m0, f1, m1
  if (at.outside == 0) [[likely]]
    return hermite(at.t, dx, at.inv_dx, n[0], n[1], n[2], n[3]);
  if (at.outside < 0) return {n[0] + n[1] * at.beyond, n[1]};
  return {n[2] + n[3] * at.beyond, n[3]};
}

// Rows and weights in y: 4-point Lagrange inside, linear from the edge rows outside.
struct YLocation {
  std::size_t first = 0;
  int count = 1;
  std::array<double, 4> w{1.0, 0.0, 0.0, 0.0};
};

inline YLocation locate_y(double y, double y0, double inv_dy, std::size_t ny) {
  YLocation at;
  if (ny == 1) return at;
  const double s = (y - y0) * inv_dy;
  const double last = static_cast<double>(ny - 1);
  if (s <= 0.0 || s >= last) {  // linear from the two edge rows
    const double e = s <= 0.0 ? s : s - (last - 1.0);
    at.first = s <= 0.0 ? 0 : ny - 2;
    at.count = 2;
    at.w = {1.0 - e, e, 0.0, 0.0};
    return at;
  }
  long i = static_cast<long>(s) - 1;  // s > 0: truncation is floor
  i = std::clamp(i, 0L, static_cast<long>(ny) - 4);
  const double r = s - static_cast<double>(i);
  at.first = static_cast<std::size_t>(i);
  at.count = 4;
  at.w = {-(r - 1.0) * (r - 2.0) * (r - 3.0) / 6.0, r * (r - 2.0) * (r - 3.0) / 2.0,
          -r * (r - 1.0) * (r - 3.0) / 2.0, r * (r - 1.0) * (r - 2.0) / 6.0};
  return at;
}

}  // namespace

CoolingTable::CoolingTable(PrimordialGas gas, TableGrid grid) : gas_(std::move(gas)), grid_(grid) {
  if (!(grid_.t_min > 0.0) || !(grid_.t_max > grid_.t_min))
    throw std::invalid_argument("cooling table: need 0 < t_min < t_max");
  if (!(grid_.points_per_dex >= 1.0) || !(grid_.nh_points_per_dex >= 1.0))
    throw std::invalid_argument("cooling table: need at least 1 point per decade");
  if (!(grid_.nh_min > 0.0) || !(grid_.nh_max > grid_.nh_min))
    throw std::invalid_argument("cooling table: need 0 < nh_min < nh_max");
  if (!(grid_.max_dln_rate > 0.0))
    throw std::invalid_argument("cooling table: need max_dln_rate > 0");
  const double g1 = gas_.physics().gamma - 1.0;
  x0_ = std::log(cgs::k_B * grid_.t_min / (g1 * gas_.mu_neutral() * cgs::m_p));
  const double x_last = std::log(cgs::k_B * grid_.t_max / (g1 * gas_.mu_ionized() * cgs::m_p));
  nx_ =
      static_cast<std::size_t>(std::ceil(grid_.points_per_dex * (x_last - x0_) / std::log(10.0))) +
      1;
  dx_ = (x_last - x0_) / static_cast<double>(nx_ - 1);
  inv_dx_ = 1.0 / dx_;
  n_H_per_rho_ = gas_.physics().composition.hydrogen_fraction / cgs::m_p;
  y0_ = std::log(grid_.nh_min);
  const double y_last = std::log(grid_.nh_max);
  ny_ = std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(
                                     grid_.nh_points_per_dex * (y_last - y0_) / std::log(10.0))) +
                                     1);
  dy_ = (y_last - y0_) / static_cast<double>(ny_ - 1);
  inv_dy_ = 1.0 / dy_;
  if (gas_.uv_background().kind() == UVBackground::Kind::table) {
    // Between rows i and i + 1, k equal steps in log10(1 + z) with |ln(b / a)| / k <= max_dln_rate
    // for every rate; a rate that is zero at one end (interpolated linearly, not in its log)
    // counts as a change of 1.
    const auto& rows = gas_.uv_background().rows();
    node_log1pz_.push_back(rows.front().log1pz);
    for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
      const auto ra = rate_array(rows[i].rates), rb = rate_array(rows[i + 1].rates);
      double change = 0.0;
      for (std::size_t c = 0; c < ra.size(); ++c) {
        if (ra[c] > 0.0 && rb[c] > 0.0)
          change = std::max(change, std::abs(std::log(rb[c] / ra[c])));
        else if (ra[c] > 0.0 || rb[c] > 0.0)
          change = std::max(change, 1.0);
      }
      const int k = std::max(1, static_cast<int>(std::ceil(change / grid_.max_dln_rate)));
      for (int j = 1; j <= k; ++j)
        node_log1pz_.push_back(j == k ? rows[i + 1].log1pz
                                      : rows[i].log1pz +
                                            (rows[i + 1].log1pz - rows[i].log1pz) * j / k);
    }
  }
  neutral_ = build_slice(PhotoRates{});
  ++slices_built_;
  nodes_built_ += neutral_->nodes();
  set_redshift(0.0);
}

CoolingTable::~CoolingTable() = default;
CoolingTable::CoolingTable(CoolingTable&&) noexcept = default;
CoolingTable& CoolingTable::operator=(CoolingTable&&) noexcept = default;

std::shared_ptr<const CoolingTable::Slice> CoolingTable::build_slice(
    const PhotoRates& photo) const {
  auto slice = std::make_shared<Slice>();
  slice->photoionized = photo.gamma_HI > 0.0 || photo.gamma_HeI > 0.0 || photo.gamma_HeII > 0.0;
  slice->ny = slice->photoionized || photo.any() ? ny_ : 1;
  slice->nx = nx_;
  for (auto& channel : slice->vd) channel.resize(2 * slice->nodes());
  for (std::size_t iy = 0; iy < slice->ny; ++iy) {
    // Without photoionization the channels per n_H^2 do not depend on n_H; any n_H will do.
    const double n_H = slice->ny == 1 ? 1.0 : std::exp(y0_ + static_cast<double>(iy) * dy_);
    double lnT_prev = std::nan(""), slope_prev = 0.0;
    for (std::size_t ix = 0; ix < nx_; ++ix) {
      const double x = x0_ + static_cast<double>(ix) * dx_;
      const double u = std::exp(x);
      double lnT_lo = std::nan(""), lnT_hi = std::nan("");
      if (std::isfinite(lnT_prev)) {  // a narrow bracket about the prediction from the last node
        const double guess = lnT_prev + slope_prev * dx_;
        const double width = 0.25 * dx_ + 1e-3;
        lnT_lo = guess - width;
        lnT_hi = guess + width;
      }
      const double T = gas_.solve_temperature(n_H, u, photo, lnT_lo, lnT_hi);
      const double lnT = std::log(T);
      const ThermalState s = gas_.state(n_H, T, photo, std::nan(""));
      const ThermalState sp = gas_.state(n_H, std::exp(lnT + fd_step), photo, std::nan(""));
      const ThermalState sm = gas_.state(n_H, std::exp(lnT - fd_step), photo, std::nan(""));
      const auto q = channels(s), qp = channels(sp), qm = channels(sm);
      const double dxp = std::log(sp.u) - std::log(sm.u);  // x(lnT + h) - x(lnT - h)
      const std::size_t at = 2 * (iy * nx_ + ix);
      for (std::size_t c = 0; c < n_channels; ++c) {
        slice->vd[c][at] = c == ln_T ? lnT : q[c];
        slice->vd[c][at + 1] = (qp[c] - qm[c]) / dxp;
      }
      lnT_prev = lnT;
      slope_prev = slice->vd[ln_T][at + 1];
    }
  }
  if (slice->ny > 1) {
    const std::size_t cells = nx_ - 1;
    slice->cell_coefficients = AlignedDoubles(8 * slice->ny * cells);
    double* out = slice->cell_coefficients.data();
    for (std::size_t iy = 0; iy < slice->ny; ++iy) {
      for (std::size_t ix = 0; ix < cells; ++ix, out += 8) {
        for (const std::size_t c : {ln_cool, ln_heat}) {
          const double* n = slice->row(c, iy) + 2 * ix;  // f0, m0, f1, m1
          // In log2 (times log2 e), for exp2_poly; see Lookup.
          const auto k = cubic(dx_, n[0], n[1], n[2], n[3]);
          std::transform(k.begin(), k.end(), out + (c == ln_cool ? 0 : 4),
                         [](double v) { return v * std::numbers::log2e; });
        }
      }
    }
  }
  return slice;
}

void CoolingTable::select_pair(int node) {
  if (const auto it = pairs_.find(node); it != pairs_.end()) {
    pair_ = it->second;
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto pair = std::make_shared<Pair>();
  const std::size_t cells = ny_ * (nx_ - 1);
  pair->cells = AlignedDoubles(16 * cells);
  const double* a = a_->cells();
  const double* b = b_->cells();
  double* out = pair->cells.data();
  for (std::size_t i = 0; i < cells; ++i, a += 8, b += 8, out += 16) {
    for (std::size_t j = 0; j < 8; ++j) {
      out[j] = a[j];
      out[8 + j] = b[j] - a[j];
    }
  }
  build_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // A run moves monotonically in z, and a step may ask for two redshifts: keep two pairs.
  keep_nearest(pairs_, node, 1);
  pairs_.emplace(node, pair);
  pair_ = std::move(pair);
}

std::shared_ptr<const CoolingTable::Slice> CoolingTable::slice_for(int node) {
  if (const auto it = by_node_.find(node); it != by_node_.end()) return it->second;
  const auto t0 = std::chrono::steady_clock::now();
  const double l = node_log1pz_[static_cast<std::size_t>(node)];
  // At the top node itself, the last row's rates (rates() would round 10^l - 1 either way).
  const auto& rows = gas_.uv_background().rows();
  const PhotoRates photo = l >= rows.back().log1pz
                               ? rows.back().rates
                               : gas_.uv_background().rates(std::pow(10.0, l) - 1.0);
  auto slice = build_slice(photo);
  build_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++slices_built_;
  nodes_built_ += slice->nodes();
  // Keep the few slices about the current redshift; a run moves monotonically in z.
  keep_nearest(by_node_, node, 3);
  by_node_.emplace(node, slice);
  return slice;
}

void CoolingTable::set_redshift(double z) {
  select_slices(z);
  const bool extra = gas_.physics().compton || gas_.physics().he_excitation;
  pair_.reset();
  if (extra)
    mode_ = Mode::general;
  else if (!b_)
    mode_ = a_->ny == 1 ? Mode::one_row : Mode::two_d;
  else if (a_->ny > 1 && b_->ny > 1)  // both photoionized: blended in the logarithms
    mode_ = Mode::pair;
  else  // the background switching on: blended in the rates themselves
    mode_ = Mode::general;
  if (mode_ == Mode::pair) select_pair(a_node_);
  lookup_ = Lookup{};
  if (mode_ == Mode::two_d || mode_ == Mode::pair) {
    const bool pair = mode_ == Mode::pair;
    Lookup& l = lookup_;
    l.cells = pair ? pair_->cells.data() : a_->cells();
    l.cell_size = pair ? 16 : 8;
    l.stride = l.cell_size * static_cast<int>(nx_ - 1);
    l.last_cell = static_cast<int>(nx_) - 2;
    l.last_first = static_cast<int>(ny_) - 4;
    l.lx0 = x0_ * std::numbers::log2e;
    l.x_scale = std::numbers::ln2 * inv_dx_;
    l.last_x = static_cast<double>(nx_ - 1);
    l.dx = dx_;
    l.inv_dx = inv_dx_;
    l.ly0 = y0_ * std::numbers::log2e;
    l.y_scale = std::numbers::ln2 * inv_dy_;
    l.last_y = static_cast<double>(ny_ - 1);
    l.n_H_per_rho = n_H_per_rho_;
    l.w_z = w_;
    l.kernels = kernels_for(pair);
  }
}

void CoolingTable::select_slices(double z) {
  gas_.set_redshift(z);  // validates z; the direct model's rates, for reference
  z_ = z;
  t_cmb_ = gas_.physics().t_cmb0 * (1.0 + z);
  compton_coefficient_ =
      gas_.physics().compton ? compton_coefficient(z, gas_.physics().t_cmb0) : 0.0;
  const UVBackground& uvb = gas_.uv_background();
  b_.reset();
  w_ = 0.0;
  if (!uvb.enabled() || z > uvb.z_off()) {
    a_ = neutral_;
    return;
  }
  if (!uvb.varies_below_z_off()) {
    if (!constant_) {
      const auto t0 = std::chrono::steady_clock::now();
      constant_ = build_slice(uvb.rates(z));
      build_seconds_ +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++slices_built_;
      nodes_built_ += constant_->nodes();
    }
    a_ = constant_;
    return;
  }
  const double l = std::log10(1.0 + z);
  const auto upper = std::upper_bound(node_log1pz_.begin(), node_log1pz_.end(), l);
  if (upper == node_log1pz_.begin()) {  // below the first row: its rates hold
    a_ = slice_for(0);
    return;
  }
  const auto node = static_cast<int>(upper - node_log1pz_.begin()) - 1;
  a_ = slice_for(node);
  a_node_ = node;
  if (upper != node_log1pz_.end()) {
    const double la = node_log1pz_[static_cast<std::size_t>(node)], lb = *upper;
    w_ = std::clamp((l - la) / (lb - la), 0.0, 1.0);
    if (w_ > 0.0) b_ = slice_for(node + 1);
  }
}

namespace {

// The physical quantities at one point of one slice, with their derivatives d/dx at fixed n_H:
// two-body cooling and heating per n_H^2, the He excitation per n_H^3, n_e / n_H and T.
struct Physical {
  double cool = 0.0, d_cool = 0.0;
  double heat = 0.0, d_heat = 0.0;
  double he3 = 0.0, d_he3 = 0.0;
  double xe = 0.0, d_xe = 0.0;
  double T = 0.0, d_T = 0.0;

  void blend(const Physical& o, double w) {  // (1 - w) this + w o
    cool += w * (o.cool - cool), d_cool += w * (o.d_cool - d_cool);
    heat += w * (o.heat - heat), d_heat += w * (o.d_heat - d_heat);
    he3 += w * (o.he3 - he3), d_he3 += w * (o.d_he3 - d_he3);
    xe += w * (o.xe - xe), d_xe += w * (o.d_xe - d_xe);
    T += w * (o.T - T), d_T += w * (o.d_T - d_T);
  }
};

// exp of an interpolated logarithm, and the derivative of the exponential.
inline void from_log(const ValueSlope& l, double& value, double& slope) {
  value = detail::fast_exp(l.v);
  slope = value * l.d;
}

// The interpolated logarithms of the channels, with their derivatives d/dx.
struct LogPoint {
  ValueSlope cool{0.0, 0.0}, heat{0.0, 0.0}, he3{0.0, 0.0}, xe{0.0, 0.0}, T{0.0, 0.0};
  bool photoionized = false;

  void blend(const LogPoint& o, double w) {  // (1 - w) this + w o, on the logarithms
    for (auto [a, b] : {std::pair{&cool, &o.cool}, std::pair{&heat, &o.heat},
                        std::pair{&he3, &o.he3}, std::pair{&xe, &o.xe}, std::pair{&T, &o.T}}) {
      a->v += w * (b->v - a->v);
      a->d += w * (b->d - a->d);
    }
  }
};

template <bool need_heat, bool need_he3, bool need_compton>
LogPoint interpolate_logs(const CoolingTable::Slice& slice, const XLocation& xa,
                          const YLocation& ya, double dx) {
  LogPoint p;
  p.photoionized = slice.ny > 1;
  const std::size_t rows = slice.ny == 1 ? 1 : static_cast<std::size_t>(ya.count);
  for (std::size_t k = 0; k < rows; ++k) {
    const double w = slice.ny == 1 ? 1.0 : ya.w[k];
    const std::size_t iy = slice.ny == 1 ? 0 : ya.first + k;
    const auto add = [&](ValueSlope& sum, std::size_t channel) {
      const ValueSlope c = along_row(slice.row(channel, iy), xa, dx);
      sum.v += w * c.v;
      sum.d += w * c.d;
    };
    add(p.cool, ln_cool);
    if constexpr (need_heat) add(p.heat, ln_heat);
    if constexpr (need_he3) add(p.he3, ln_he3);
    if constexpr (need_compton) {
      add(p.xe, ln_xe);
      add(p.T, ln_T);
    }
  }
  return p;
}

template <bool need_heat, bool need_he3, bool need_compton>
Physical to_physical(const LogPoint& l) {
  Physical p;
  from_log(l.cool, p.cool, p.d_cool);
  if constexpr (need_heat)
    if (l.photoionized) from_log(l.heat, p.heat, p.d_heat);
  if constexpr (need_he3) from_log(l.he3, p.he3, p.d_he3);
  if constexpr (need_compton) {
    from_log(l.xe, p.xe, p.d_xe);
    from_log(l.T, p.T, p.d_T);
  }
  return p;
}

// At one (x, y), from one slice or two blended in redshift: the rates follow the background's
// own interpolation, in the logarithms, so the slices blend in the logarithms too; where one
// of them has no photoionization (the background switching on) they blend linearly.
template <bool need_heat, bool need_he3, bool need_compton>
Physical at_point(const CoolingTable::Slice& a, const CoolingTable::Slice* b, double w,
                  const XLocation& xa, const YLocation& ya, double dx) {
  LogPoint la = interpolate_logs<need_heat, need_he3, need_compton>(a, xa, ya, dx);
  if (b == nullptr) return to_physical<need_heat, need_he3, need_compton>(la);
  const LogPoint lb = interpolate_logs<need_heat, need_he3, need_compton>(*b, xa, ya, dx);
  if (la.photoionized == lb.photoionized) {
    la.blend(lb, w);
    return to_physical<need_heat, need_he3, need_compton>(la);
  }
  Physical pa = to_physical<need_heat, need_he3, need_compton>(la);
  pa.blend(to_physical<need_heat, need_he3, need_compton>(lb), w);
  return pa;
}

}  // namespace

// No background, no Compton, no He excitation: Lambda_2 alone, from one row.
inline NetRate CoolingTable::one_row_rate(double rho, double u) const {
  check_density_and_energy(rho, u);
  const double n_H = n_H_per_rho_ * rho;
  const XLocation xa = locate_x(detail::fast_log(u), x0_, inv_dx_, dx_, nx_);
  const ValueSlope c = along_row(a_->row(ln_cool, 0), xa, dx_);
  const double cool = n_H * n_H * detail::fast_exp(c.v);
  return {-cool, -cool * c.d / u};
}

namespace {

// The lookups with a background (lookup_rate, one zone, and its batch, staged_lookup) find
// their place with log2_poly and take the rates from exp2_poly (fast_math.hpp): each lookup is
// the same branch-free arithmetic, so that a batch runs it as loops over a block of zones
// that the compiler vectorises, and a single call gives the batch's bits. The positions are
// in units of log2: s = (log2 u - x0 / ln 2) (ln 2 / dx), and the cells' coefficients are
// stored as those of log2 of the rates (ln times log2 e).
using Lookup = CoolingTable::Lookup;

// Where one zone falls: its cell (t in [0, 1], and x - x_edge beyond the table, 0 inside,
// where each channel continues linearly from its edge node), the offset of that cell in the
// first of the 4 stencil rows, the rows' weights (4-point Lagrange inside; outside, the linear
// continuation from the two edge rows, the other two weighted 0), n_H^2 and ln 2 / u.
struct Where {
  double t, beyond;
  int offset;
  double w0, w1, w2, w3;
  double n2, scale;
};

// From log2 u and log2 n_H (lu, ln).
inline Where where(const Lookup& L, double n_H, double u, double lu, double ln) {
  const double sx = (lu - L.lx0) * L.x_scale;
  const double cx = std::min(std::max(sx, 0.0), L.last_x);
  // cx >= 0: truncation is floor; the last node falls in the last cell, at t = 1.
  const int ix = std::min(static_cast<int>(cx), L.last_cell);
  const double sy = (ln - L.ly0) * L.y_scale;
  // The first of the 4 rows about sy, within the table (truncation toward 0 is floor where it
  // matters: below 1 the clamp gives 0).
  const int iy = std::min(std::max(static_cast<int>(sy) - 1, 0), L.last_first);
  const double r = sy - static_cast<double>(iy);
  const double r1 = r - 1.0, r2 = r - 2.0, r3 = r - 3.0;
  const double r01 = r * r1, r23 = r2 * r3;
  constexpr double sixth = 1.0 / 6.0;
  const bool below = sy <= 0.0, above = sy >= L.last_y, inside = !below & !above;
  const double e = sy - (L.last_y - 1.0);
  Where w;
  w.t = cx - static_cast<double>(ix);
  w.beyond = (sx - cx) * L.dx;
  w.offset = iy * L.stride + ix * L.cell_size;
  w.w0 = inside ? -sixth * r1 * r23 : (below ? 1.0 - sy : 0.0);
  w.w1 = inside ? 0.5 * r * r23 : (below ? sy : 0.0);
  w.w2 = inside ? -0.5 * r01 * r3 : (below ? 0.0 : 1.0 - e);
  w.w3 = inside ? sixth * r01 * r2 : (below ? 0.0 : e);
  w.n2 = n_H * n_H;
  w.scale = std::numbers::ln2 / u;
  return w;
}

inline Where where(const Lookup& L, double rho, double u) {
  const double n_H = L.n_H_per_rho * rho;
  return where(L, n_H, u, detail::log2_poly(u), detail::log2_poly(n_H));
}

// The 4 rows of the stencil, weighted, summed in pairs (the latency of two additions, not
// four): k[j] = sum_r w_r c[r stride + j], and for a pair also w_z w_r c[r stride + 8 + j].
// In GCC vectors of W doubles (W = 2 fills an SSE2 register, 4 an AVX2 one): written as a
// loop over j gcc left it scalar, 64 multiplies per zone for a pair and 70% of the batch's
// time (perf), and a row's 8 coefficients are contiguous. Element by element the same
// operations in the same order at either width: the same bits.
template <bool pair, std::size_t W>
[[gnu::always_inline]] inline void combine_rows(const Lookup& L, const Where& at, double* k) {
  typedef double vec __attribute__((vector_size(W * sizeof(double))));
  const auto stride = static_cast<std::size_t>(L.stride);
  const double* c0 = L.cells + at.offset;
  const double* c1 = c0 + stride;
  const double* c2 = c1 + stride;
  const double* c3 = c2 + stride;
  // Loaded by memcpy (unaligned, alias-safe): a helper returning a vec would change the ABI
  // of the SSE2 code (-Wpsabi).
  vec r0, r1, r2, r3;
  for (std::size_t j = 0; j < 8; j += W) {
    std::memcpy(&r0, c0 + j, sizeof r0);
    std::memcpy(&r1, c1 + j, sizeof r1);
    std::memcpy(&r2, c2 + j, sizeof r2);
    std::memcpy(&r3, c3 + j, sizeof r3);
    vec lo = at.w0 * r0 + at.w1 * r1;
    vec hi = at.w2 * r2 + at.w3 * r3;
    if constexpr (pair) {
      std::memcpy(&r0, c0 + 8 + j, sizeof r0);
      std::memcpy(&r1, c1 + 8 + j, sizeof r1);
      std::memcpy(&r2, c2 + 8 + j, sizeof r2);
      std::memcpy(&r3, c3 + 8 + j, sizeof r3);
      lo += L.w_z * (at.w0 * r0 + at.w1 * r1);
      hi += L.w_z * (at.w2 * r2 + at.w3 * r3);
    }
    const vec sum = lo + hi;
    std::memcpy(k + j, &sum, sizeof sum);
  }
}

// From the cubic coefficients in t of log2 Lambda_2 (c0..c3) and log2 Gamma (h0..h3) on the
// cell, the net rate n_H^2 (Gamma - Lambda) and its d/du (the slopes per unit ln u, times
// ln 2 / u).
inline NetRate net_from_cubics(double c0, double c1, double c2, double c3, double h0, double h1,
                               double h2, double h3, double t, double beyond, double inv_dx,
                               double n2, double scale) {
  const double dc = (c1 + t * (2.0 * c2 + 3.0 * t * c3)) * inv_dx;
  const double dh = (h1 + t * (2.0 * h2 + 3.0 * t * h3)) * inv_dx;
  const double lc = c0 + t * (c1 + t * (c2 + t * c3)) + dc * beyond;
  const double lh = h0 + t * (h1 + t * (h2 + t * h3)) + dh * beyond;
  const double cool = n2 * detail::exp2_poly(lc), heat = n2 * detail::exp2_poly(lh);
  return {heat - cool, (heat * dh - cool * dc) * scale};
}

// One zone, rho and u already checked: net_from_cubics and where's logarithms with the two
// channels, and u and n_H, side by side in the lanes of a Pair2 (the batch keeps the scalar
// forms, which it vectorises across zones instead). The same operations lane by lane: the
// same bits as the batch.
template <bool pair, std::size_t W>
[[gnu::always_inline]] inline NetRate lookup_rate(const Lookup& L, double rho, double u) {
  using detail::Pair2;
  const double n_H = L.n_H_per_rho * rho;
  const Pair2 logs = detail::log2_poly(Pair2{u, n_H});
  const Where at = where(L, n_H, u, logs[0], logs[1]);
  std::array<double, 8> k;
  combine_rows<pair, W>(L, at, k.data());
  const Pair2 c0{k[0], k[4]}, c1{k[1], k[5]}, c2{k[2], k[6]}, c3{k[3], k[7]};
  const double t = at.t;
  const Pair2 d = (c1 + t * (2.0 * c2 + 3.0 * t * c3)) * L.inv_dx;
  const Pair2 l = c0 + t * (c1 + t * (c2 + t * c3)) + d * at.beyond;
  const Pair2 rates = at.n2 * detail::exp2_poly(l);
  const double cool = rates[0], heat = rates[1];
  return {heat - cool, (heat * d[1] - cool * d[0]) * at.scale};
}

// The batch: the same arithmetic in the same order as lookup_rate (the same bits), in three
// loops over blocks of zones: the places (two logarithms, the cell, the weights), the
// combination of the rows (gathered from the cells zone by zone, vectorised within a zone),
// the cubics and the exponentials. The first and last vectorise across zones; a single
// lookup is one long dependent chain, the loops' zones are independent. Compiled for SSE2
// and AVX2 (kernels_for below; the one row's batch through core/multiversion.hpp).
//
// The batch kernels never throw: an exception leaving a gcc 12 target_clones function calls
// std::terminate (seen here; its dispatcher counts as nothrow), so a kernel stops at the first
// block holding an input it does not take (not finite and > 0; for the one row, a subnormal u)
// and returns where; net_rates does that block by single calls (which throw) and resumes.
constexpr std::size_t block = 32;

// Whether every rho and u of a block is finite, rho > 0 and u >= u_min > 0: one pass, a
// reduction gcc vectorises.
inline bool block_ok(const double* __restrict r, const double* __restrict e, std::size_t m,
                     double u_min) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  int bad = 0;
  for (std::size_t j = 0; j < m; ++j)
    bad |= static_cast<int>(!(r[j] > 0.0) | !(r[j] < inf) | !(e[j] >= u_min) | !(e[j] < inf));
  return bad == 0;
}

template <bool pair, std::size_t W>
[[gnu::always_inline]] inline std::size_t staged_lookup(const Lookup& lookup,
                                                        const double* __restrict rho,
                                                        const double* __restrict u,
                                                        NetRate* __restrict out, std::size_t n) {
  const Lookup L = lookup;  // a local copy: the stores below cannot alias it
  std::array<double, block> t, beyond, w0, w1, w2, w3, n2, scale;
  std::array<int, block> offset;
  std::array<std::array<double, block>, 8> k;
  for (std::size_t i0 = 0; i0 < n; i0 += block) {
    const std::size_t m = std::min(block, n - i0);
    const double* __restrict r = rho + i0;
    const double* __restrict e = u + i0;
    if (!block_ok(r, e, m, std::numeric_limits<double>::denorm_min())) [[unlikely]]
      return i0;
    for (std::size_t j = 0; j < m; ++j) {
      const Where at = where(L, r[j], e[j]);
      t[j] = at.t;
      beyond[j] = at.beyond;
      offset[j] = at.offset;
      w0[j] = at.w0;
      w1[j] = at.w1;
      w2[j] = at.w2;
      w3[j] = at.w3;
      n2[j] = at.n2;
      scale[j] = at.scale;
    }
    for (std::size_t j = 0; j < m; ++j) {
      Where at;
      at.offset = offset[j];
      at.w0 = w0[j];
      at.w1 = w1[j];
      at.w2 = w2[j];
      at.w3 = w3[j];
      std::array<double, 8> kj;
      combine_rows<pair, W>(L, at, kj.data());
      for (std::size_t c = 0; c < 8; ++c) k[c][j] = kj[c];
    }
    for (std::size_t j = 0; j < m; ++j)
      out[i0 + j] = net_from_cubics(k[0][j], k[1][j], k[2][j], k[3][j], k[4][j], k[5][j], k[6][j],
                                    k[7][j], t[j], beyond[j], L.inv_dx, n2[j], scale[j]);
  }
  return n;
}

// The kernels, single and batch, at both widths; kernels_for picks a set once per table
// (tables are built once per run, their lookups are the hot path). AVX2 without FMA, as in
// core/multiversion.hpp: no multiply-add is contracted, both round alike, and a run gives the
// same bits on every machine.
NetRate one_slice_base(const Lookup& L, double rho, double u) {
  return lookup_rate<false, 2>(L, rho, u);
}
NetRate pair_base(const Lookup& L, double rho, double u) {
  return lookup_rate<true, 2>(L, rho, u);
}
std::size_t staged_one_slice_base(const Lookup& L, const double* __restrict rho,
                                  const double* __restrict u, NetRate* __restrict out,
                                  std::size_t n) {
  return staged_lookup<false, 2>(L, rho, u, out, n);
}
std::size_t staged_pair_base(const Lookup& L, const double* __restrict rho,
                             const double* __restrict u, NetRate* __restrict out, std::size_t n) {
  return staged_lookup<true, 2>(L, rho, u, out, n);
}
#if defined(ONION_MULTIVERSION_X86)
ONION_TARGET_AVX2 NetRate one_slice_avx2(const Lookup& L, double rho, double u) {
  return lookup_rate<false, 4>(L, rho, u);
}
ONION_TARGET_AVX2 NetRate pair_avx2(const Lookup& L, double rho, double u) {
  return lookup_rate<true, 4>(L, rho, u);
}
ONION_TARGET_AVX2 std::size_t staged_one_slice_avx2(const Lookup& L, const double* __restrict rho,
                                                    const double* __restrict u,
                                                    NetRate* __restrict out, std::size_t n) {
  return staged_lookup<false, 4>(L, rho, u, out, n);
}
ONION_TARGET_AVX2 std::size_t staged_pair_avx2(const Lookup& L, const double* __restrict rho,
                                               const double* __restrict u, NetRate* __restrict out,
                                               std::size_t n) {
  return staged_lookup<true, 4>(L, rho, u, out, n);
}
#endif

Lookup::Kernels kernels_for(bool pair) {
#if defined(ONION_MULTIVERSION_X86)
  if (__builtin_cpu_supports("avx2"))
    return pair ? Lookup::Kernels{pair_avx2, staged_pair_avx2}
                : Lookup::Kernels{one_slice_avx2, staged_one_slice_avx2};
#endif
  return pair ? Lookup::Kernels{pair_base, staged_pair_base}
              : Lookup::Kernels{one_slice_base, staged_one_slice_base};
}

}  // namespace

namespace {

// Without a background, the batch: one_row_rate's arithmetic (the same bits, hence fast_log
// and fast_exp) without its branches, in three loops over a block as staged_lookup: the
// logarithms and the exponentials vectorise (their tables read lane by lane), the cell's cubic
// and both continuations beyond the table, of which one is kept, stay scalar. A block holding
// a subnormal u (which fast_log sends to std::log) or a bad input goes through one_row_rate
// instead (see block_ok).
struct OneRow {
  const double* row;  // value, slope pairs of ln Lambda_2 / n_H^2
  double x0, inv_dx, dx, last;
  int last_cell;
  double n_H_per_rho;
};

[[gnu::always_inline]] inline ValueSlope one_row_place(const OneRow& L, double x) {
  const double s = (x - L.x0) * L.inv_dx;
  const bool below = s < 0.0, inside = !below & (s < L.last);
  const int i = inside ? static_cast<int>(s) : (below ? 0 : L.last_cell);
  const double* n = L.row + 2 * i;  // f0, m0, f1, m1
  const ValueSlope h = hermite(s - static_cast<double>(i), L.dx, L.inv_dx, n[0], n[1], n[2], n[3]);
  return {inside ? h.v : (below ? n[0] + n[1] * (x - L.x0) : n[2] + n[3] * ((s - L.last) * L.dx)),
          inside ? h.d : (below ? n[1] : n[3])};
}

ONION_MULTIVERSION
std::size_t one_row_batch(const OneRow& lookup, const double* __restrict rho,
                          const double* __restrict u, NetRate* __restrict out, std::size_t n) {
  const OneRow L = lookup;
  std::array<double, block> x, v, d;
  for (std::size_t i0 = 0; i0 < n; i0 += block) {
    const std::size_t m = std::min(block, n - i0);
    const double* __restrict r = rho + i0;
    const double* __restrict e = u + i0;
    if (!block_ok(r, e, m, std::numeric_limits<double>::min())) [[unlikely]]
      return i0;
    for (std::size_t j = 0; j < m; ++j) x[j] = detail::fast_log_normal(e[j]);
    for (std::size_t j = 0; j < m; ++j) {
      const ValueSlope c = one_row_place(L, x[j]);
      v[j] = c.v;
      d[j] = c.d;
    }
    for (std::size_t j = 0; j < m; ++j) {
      const double n_H = L.n_H_per_rho * r[j];
      const double cool = n_H * n_H * detail::fast_exp(v[j]);
      out[i0 + j] = {-cool, -cool * d[j] / e[j]};
    }
  }
  return n;
}

}  // namespace

// With a background (one slice, or two photoionized slices blended in z at weight w_, from
// the interleaved pair whose second 8 coefficients per cell are (b - a)): Lambda_2 and Gamma
// in (x, y), from the cell coefficients of the 4 rows of the y stencil combined first (8
// multiply-adds per row, one cache line), then one cubic per channel, through the kernel
// set_redshift chose.
NetRate CoolingTable::net_rate(double rho, double u) const {
  if (mode_ == Mode::one_row) return one_row_rate(rho, u);
  if (mode_ == Mode::general) return general_rate(rho, u);
  check_density_and_energy(rho, u);
  return lookup_.kernels.single(lookup_, rho, u);
}

void CoolingTable::net_rates(std::span<const double> rho, std::span<const double> u,
                             std::span<NetRate> out) const {
  if (rho.size() != u.size() || out.size() != u.size())
    throw std::invalid_argument("CoolingTable::net_rates: rho, u and out differ in length");
  const std::size_t n = u.size();
  if (mode_ == Mode::general) {
    for (std::size_t i = 0; i < n; ++i) out[i] = general_rate(rho[i], u[i]);
    return;
  }
  OneRow row{};
  if (mode_ == Mode::one_row)
    row = {a_->row(ln_cool, 0),       x0_,         inv_dx_, dx_, static_cast<double>(nx_ - 1),
           static_cast<int>(nx_) - 2, n_H_per_rho_};
  for (std::size_t i = 0; i < n;) {
    const double* r = rho.data() + i;
    const double* e = u.data() + i;
    NetRate* o = out.data() + i;
    i += mode_ == Mode::one_row ? one_row_batch(row, r, e, o, n - i)
                                : lookup_.kernels.batch(lookup_, r, e, o, n - i);
    // The block the kernel left (see block_ok), by single calls: they throw on a bad input.
    for (const std::size_t end = std::min(n, i + block); i < end; ++i)
      out[i] = net_rate(rho[i], u[i]);
  }
}

NetRate CoolingTable::general_rate(double rho, double u) const {
  check_density_and_energy(rho, u);
  const double n_H = n_H_per_rho_ * rho;
  const double n2 = n_H * n_H;
  const XLocation xa = locate_x(detail::fast_log(u), x0_, inv_dx_, dx_, nx_);
  const bool two_d = a_->ny > 1 || (b_ && b_->ny > 1);
  const YLocation ya = two_d ? locate_y(detail::fast_log(n_H), y0_, inv_dy_, ny_) : YLocation{};
  const bool he3 = gas_.physics().he_excitation;
  const bool compton = gas_.physics().compton;
  const Slice* b = b_.get();
  const Physical p = he3 || compton ? at_point<true, true, true>(*a_, b, w_, xa, ya, dx_)
                     : two_d        ? at_point<true, false, false>(*a_, b, w_, xa, ya, dx_)
                                    : at_point<false, false, false>(*a_, b, w_, xa, ya, dx_);
  double rate = n2 * (p.heat - p.cool);
  double d_rate = n2 * (p.d_heat - p.d_cool);
  if (he3) {
    rate -= n2 * n_H * p.he3;
    d_rate -= n2 * n_H * p.d_he3;
  }
  if (compton) {
    const double c = compton_coefficient_ * n_H;  // per electron per n_H, per kelvin
    rate -= c * p.xe * (p.T - t_cmb_);
    d_rate -= c * (p.d_xe * (p.T - t_cmb_) + p.xe * p.d_T);
  }
  return {rate, d_rate / u};
}

double CoolingTable::temperature(double rho, double u) const {
  check_density_and_energy(rho, u);
  const double n_H = gas_.hydrogen_density(rho);
  const XLocation xa = locate_x(detail::fast_log(u), x0_, inv_dx_, dx_, nx_);
  const bool two_d = a_->ny > 1 || (b_ && b_->ny > 1);
  const YLocation ya = two_d ? locate_y(detail::fast_log(n_H), y0_, inv_dy_, ny_) : YLocation{};
  if (!b_) {  // one slice: ln T alone
    double lnT = 0.0;
    for (int k = 0; k < (two_d ? ya.count : 1); ++k) {
      const auto kk = static_cast<std::size_t>(k);
      lnT +=
          (two_d ? ya.w[kk] : 1.0) * along_row(a_->row(ln_T, two_d ? ya.first + kk : 0), xa, dx_).v;
    }
    return detail::fast_exp(lnT);
  }
  return at_point<false, false, true>(*a_, b_.get(), w_, xa, ya, dx_).T;
}

ThermalSummary CoolingTable::evaluate(double rho, double u) const {
  check_density_and_energy(rho, u);
  const double n_H = gas_.hydrogen_density(rho);
  const XLocation xa = locate_x(detail::fast_log(u), x0_, inv_dx_, dx_, nx_);
  const bool two_d = a_->ny > 1 || (b_ && b_->ny > 1);
  const YLocation ya = two_d ? locate_y(detail::fast_log(n_H), y0_, inv_dy_, ny_) : YLocation{};
  const Physical p = at_point<true, true, true>(*a_, b_.get(), w_, xa, ya, dx_);
  ThermalSummary out;
  out.T = p.T;
  out.x_e = std::max(0.0, p.xe - floor_value);
  const Composition& comp = gas_.physics().composition;
  out.mu = 1.0 / (comp.hydrogen_fraction * (1.0 + comp.helium_per_hydrogen() + out.x_e));
  const double n2 = n_H * n_H;
  out.heating = n2 * p.heat;
  out.cooling = n2 * p.cool;
  if (gas_.physics().he_excitation) out.cooling += n2 * n_H * p.he3;
  if (gas_.physics().compton)
    out.cooling += compton_coefficient_ * n_H * out.x_e * (out.T - t_cmb_);
  out.net = net_rate(rho, u);
  return out;
}

}  // namespace onion::cooling
