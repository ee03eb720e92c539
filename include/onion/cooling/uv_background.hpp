#pragma once
#include <filesystem>
#include <vector>

#include "onion/cooling/photoionization.hpp"

// A spatially uniform ultraviolet background as a function of redshift (§2.2: "specified as a
// function of time by the user"): none (the paper's §4), a power law J_21 (nu / nu_L)^-alpha
// switched on at z_reion (or scaled by a table J_21(z)), a table of the six photoionization and
// photoheating rates against redshift in the layout of the TREECOOL files of Gadget and its
// descendants, or a spectrum table J_nu(z) integrated into those rates when it is read.
namespace onion::cooling {

// One row of a TREECOOL file: log10(1 + z), Gamma_HI, Gamma_HeI, Gamma_HeII (s^-1),
// heat_HI, heat_HeI, heat_HeII (erg s^-1).
struct TreecoolRow {
  double log1pz = 0.0;
  PhotoRates rates;
};

// Reads a TREECOOL file: seven numbers per row separated by whitespace, '#' starts a comment,
// blank lines are skipped; at least 2 rows, log10(1 + z) >= 0 and strictly increasing, rates
// finite and >= 0. Any violation throws InputError with one line naming the file, the line and
// the value, e.g. "TREECOOL:7: column 3 (Gamma_HeI) = -1e-14: must be >= 0".
std::vector<TreecoolRow> read_treecool(const std::filesystem::path& file);

// Reads a spectrum table J_nu(z) and integrates it against the cross-sections `set` into the
// six rates at each of its redshifts (spectrum_photo_rates), as rows for UVBackground::table,
// which then interpolates them in z as it does a TREECOOL file. Layout: '#' starts a comment,
// blank lines are skipped; the first row is the word z and the redshifts (at least 2, >= 0,
// increasing); every further row is nu / nu_L (nu_L the H Lyman limit, 13.6 eV; increasing,
// the first <= 1) and J_nu at each redshift in 1e-21 erg s^-1 cm^-2 Hz^-1 sr^-1 (finite,
// >= 0); at least 2 such rows. J_nu is a power law between rows and zero above the last.
// Violations throw InputError naming the file, the line, the column and the value.
std::vector<TreecoolRow> read_spectrum(const std::filesystem::path& file, CrossSections set);

// Reads a history J_21(z) for the power-law background: two numbers per row, z (>= 0,
// increasing) and J_21 (finite, >= 0), at least 2 rows; the rows for UVBackground::table hold
// the power law's rates scaled by J_21(z) (so J_21 is interpolated linearly in log10(1 + z)
// and log J_21, held at the first row below it and zero above the last).
std::vector<TreecoolRow> read_j21_history(const std::filesystem::path& file, double alpha,
                                          CrossSections set);

class UVBackground {
 public:
  enum class Kind { none, power_law, table };

  UVBackground() = default;  // none

  // J_nu = j21 1e-21 (nu / nu_L)^-alpha erg s^-1 cm^-2 Hz^-1 sr^-1 at z <= z_reion, zero above.
  static UVBackground power_law(double j21, double alpha, double z_reion, CrossSections set);
  // Rates interpolated linearly in log10(1 + z) (in log10 of each rate where both rows are
  // positive, linearly otherwise); below the first row the first row holds, above the last row
  // the background is zero (not yet switched on), as Gadget does.
  static UVBackground table(std::vector<TreecoolRow> rows);

  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] bool enabled() const { return kind_ != Kind::none; }
  [[nodiscard]] PhotoRates rates(double z) const;

  // Above this redshift the rates are zero (infinite for none: never on).
  [[nodiscard]] double z_off() const;
  // Whether the rates change with z below z_off (a table does; a power law does not).
  [[nodiscard]] bool varies_below_z_off() const { return kind_ == Kind::table; }
  [[nodiscard]] const std::vector<TreecoolRow>& rows() const { return rows_; }

 private:
  Kind kind_ = Kind::none;
  PhotoRates constant_;            // power law
  double z_reion_ = 0.0;           // power law
  std::vector<TreecoolRow> rows_;  // table
};

}  // namespace onion::cooling
