#pragma once
#include <cstddef>
#include <map>
#include <memory>
#include <span>
#include <vector>

#include "onion/cooling/cooling_model.hpp"
#include "onion/cooling/primordial_gas.hpp"

// The cooling function tabulated once per run, for the step loop: evaluating the equilibrium
// directly costs microseconds, a table lookup some ten nanoseconds.
//
// Axes. The table is built in x = ln u (so that no T(u) inversion is needed when it is used)
// and, where a UV background makes the equilibrium depend on density, in y = ln n_H; without
// one the abundances depend on T alone and a single row serves every density. Channels, each
// stored with its derivative d/dx at fixed n_H (central differences of the direct evaluation):
//   ln T,  ln(Lambda_2 / n_H^2) (the two-body processes),  ln(Gamma / n_H^2) (photoheating),
//   ln(n_e / n_H) (for Compton and mu),  ln(Lambda_He / n_H^3) (the n_e^2 n_He+ excitation),
// each floored at 1e-300 before the logarithm (neutral gas below ~200 K has Lambda = 0).
//
// Interpolation: cubic Hermite in x from the node values and derivatives (C1: the derivative
// d/du that Newton iterations use is continuous), 4-point Lagrange in y, and in redshift (for
// a table background) linear in log10(1 + z) between slices at redshift nodes placed so that
// no rate changes by more than a factor exp(max_dln_rate) from one to the next, each built when
// the run first reaches it. Outside the table's range each channel continues
// linearly in x and y from its edge (T > t_max: bremsstrahlung; T < t_min: no cooling).
//
// Speed with a background. The net rate needs only the cooling and heating channels, so each
// photoionized slice also holds, per cell (iy, ix), the cubic coefficients in t of both (8
// doubles, one 64-byte cache line): a lookup reads 4 lines (the 4 rows of the y stencil),
// where the Hermite form of two separate channels read 8-12. Between two redshift slices the
// pair of the two slices is interleaved per cell as (a, b - a) once per pair of slices (at
// set_redshift, when the pair changes), so that the blend in z costs 8 lines and a few
// multiply-adds, not a second lookup. Every zone of a hydro step is at the same z, but folding
// the blend into one 2D slice per step would cost more than all of that step's lookups
// (3.5 MB per slice against a few thousand evaluations per step), hence the pair. These
// lookups take log2 u, log2 n_H and the exponentials from short polynomials (log2_poly,
// exp2_poly in src/cooling/fast_math.hpp, errors 1.6e-10 and 4e-11) in branch-free code, so
// that the batch net_rates vectorises across zones; a row's coefficients are combined in
// vectors within a zone, and a single call pairs u with n_H and Lambda with Gamma in the two
// lanes of one register. The kernels come in AVX2 and SSE2 builds, chosen at set_redshift, with
// the same bits. Measured (bench_cooling): a power-law slice 34 ns single, 10.5 ns batch;
// between two slices 46 ns and 14 ns, of which some 12 ns single and 3 ns batch are cache
// misses over the 7 MB pair. Without a background the lookup keeps fast_log and fast_exp (a
// few ulp of std::log and std::exp), and its results: 19 ns single, 7 ns batch.
// The accuracy against the direct evaluation is measured in tests/test_cooling_table.cpp and
// validation/cooling/table_accuracy.py.
namespace onion::cooling {

struct TableGrid {
  double t_min = 10.0;           // K: the lower end of the u axis (neutral gas at t_min)
  double t_max = 1e9;            // K: the upper end (ionized gas at t_max)
  double points_per_dex = 50.0;  // nodes per decade of u
  double nh_min = 1e-9;          // cm^-3: the density axis, with a UV background only
  double nh_max = 1e4;
  double nh_points_per_dex = 10.0;
  // Redshift slices, for a table UV background only: between two rows of the table, as many
  // slices (equally spaced in log10(1 + z)) as keep the change of the logarithm of every rate
  // from one slice to the next below this.
  double max_dln_rate = 0.1;
};

class CoolingTable final : public CoolingModel {
 public:
  // Slices are built lazily, at set_redshift; the constructor builds the one for z = 0.
  CoolingTable(PrimordialGas gas, TableGrid grid);
  ~CoolingTable() override;
  CoolingTable(CoolingTable&&) noexcept;
  CoolingTable& operator=(CoolingTable&&) noexcept;

  void set_redshift(double z) override;
  [[nodiscard]] double redshift() const override { return z_; }
  [[nodiscard]] bool depends_on_redshift() const override { return gas_.depends_on_redshift(); }
  [[nodiscard]] NetRate net_rate(double rho, double u) const override;
  // The same for many zones at once: out[i] = net_rate(rho[i], u[i]) bit for bit, with the
  // choice of interpolation made once for the batch; with a background, in vectorised stages
  // over blocks of zones (staged_lookup in cooling_table.cpp), which costs about a third of
  // single calls per zone (measured, bench_cooling).
  void net_rates(std::span<const double> rho, std::span<const double> u,
                 std::span<NetRate> out) const override;
  [[nodiscard]] double temperature(double rho, double u) const override;
  [[nodiscard]] ThermalSummary evaluate(double rho, double u) const override;
  [[nodiscard]] std::string_view name() const override { return "table"; }

  [[nodiscard]] const PrimordialGas& gas() const { return gas_; }
  [[nodiscard]] const TableGrid& grid() const { return grid_; }

  // Bookkeeping: how many slices were built, their nodes and the seconds it took.
  [[nodiscard]] std::size_t slices_built() const { return slices_built_; }
  [[nodiscard]] std::size_t nodes_built() const { return nodes_built_; }
  [[nodiscard]] double build_seconds() const { return build_seconds_; }
  // The u axis: first node, spacing and number of nodes (x = ln u).
  [[nodiscard]] double x0() const { return x0_; }
  [[nodiscard]] double dx() const { return dx_; }
  [[nodiscard]] std::size_t nx() const { return nx_; }

  struct Slice;
  // What the lookups with a background need, gathered at set_redshift (cooling_table.cpp).
  struct Lookup {
    const double* cells = nullptr;      // the first cell of the first row
    int stride = 0, cell_size = 0;      // doubles per row of cells, per cell
    int last_cell = 0, last_first = 0;  // nx - 2, ny - 4: the last cell, the last stencil's row
    double lx0 = 0.0, x_scale = 0.0;    // the cell coordinate (log2 u - lx0) x_scale
    double last_x = 0.0, dx = 0.0, inv_dx = 0.0;  // nx - 1; the spacing in x = ln u
    double ly0 = 0.0, y_scale = 0.0;              // the row coordinate (log2 n_H - ly0) y_scale
    double last_y = 0.0;                          // ny - 1
    double n_H_per_rho = 0.0, w_z = 0.0;          // w_z: the weight of the second slice of a pair
    // One zone (rho and u checked), and a batch (returning where it stopped: see net_rates),
    // for the instruction set of this machine.
    struct Kernels {
      NetRate (*single)(const Lookup&, double rho, double u) = nullptr;
      std::size_t (*batch)(const Lookup&, const double* rho, const double* u, NetRate* out,
                           std::size_t n) = nullptr;
    };
    Kernels kernels;
  };

 private:
  void select_slices(double z);
  NetRate one_row_rate(double rho, double u) const;
  NetRate general_rate(double rho, double u) const;
  void select_pair(int node);
  std::shared_ptr<const Slice> slice_for(int node);
  std::shared_ptr<const Slice> build_slice(const PhotoRates& photo) const;
  std::vector<double> node_log1pz_;  // redshift nodes of a table background, log10(1 + z)

  PrimordialGas gas_;
  TableGrid grid_;
  double x0_ = 0.0, dx_ = 0.0, inv_dx_ = 0.0;
  std::size_t nx_ = 0;
  double y0_ = 0.0, dy_ = 0.0, inv_dy_ = 0.0;
  std::size_t ny_ = 0;
  double n_H_per_rho_ = 0.0;
  double z_ = 0.0;
  // What net_rate needs at this redshift: one row (no background, nothing else), one 2D slice
  // (a background, nothing else), two photoionized slices blended in z (nothing else), or
  // everything (the background switching on between two slices, Compton, He excitation).
  enum class Mode { one_row, two_d, pair, general };
  Mode mode_ = Mode::general;
  double compton_coefficient_ = 0.0;  // 4 sigma_T a T_CMB^4 k_B / (m_e c) at z, erg s^-1 K^-1
  double t_cmb_ = 0.0;
  // The active slices and the weight of the second (0 when only one applies).
  std::shared_ptr<const Slice> a_, b_;
  double w_ = 0.0;
  int a_node_ = -1;  // a table background: the redshift node of a_ (b_ is the next)
  std::shared_ptr<const Slice> neutral_;                 // no photoionization
  std::shared_ptr<const Slice> constant_;                // a power-law background below z_reion
  std::map<int, std::shared_ptr<const Slice>> by_node_;  // a table background
  // The interleaved cell coefficients of slices (node, node + 1), the last two pairs used.
  struct Pair;
  std::shared_ptr<const Pair> pair_;
  Lookup lookup_;
  std::map<int, std::shared_ptr<const Pair>> pairs_;
  std::size_t slices_built_ = 0, nodes_built_ = 0;
  double build_seconds_ = 0.0;
};

}  // namespace onion::cooling
